#pragma once
// One entry of a key table (a configuration key: type, default, range, unit, meaning) and the
// helpers tables are written with; the tables: model/parameters.h (the simulation's keys),
// analysis/gain_check.h (a gains file's), humanoid/ (the humanoid's).
#include <string>
#include <vector>

namespace oilc {

struct ParameterSpec {
  /// kInterval: two numbers [lo, hi] (YAML `[lo, hi]`, --set `lo,hi`), lo <= hi, inside [min, max].
  /// kPath: a file name, any text ("" = none). kText: a name (e.g. a link of a URDF), not empty.
  enum class Type { kReal, kInteger, kBoolean, kChoice, kInterval, kPath, kText };
  std::string key;
  Type type;
  std::string default_value;
  double min = 0.0; /**< inclusive range of kReal / kInteger */
  double max = 0.0;
  std::vector<std::string> choices; /**< kChoice */
  std::string unit;
  std::string description;
  bool whole = false;     /**< kInterval: both ends whole numbers */
  bool above_min = false; /**< kReal: min itself is excluded, (min, max] */

  /// "[lo, hi] unit" ("(lo, hi] unit" above_min), "true | false" or "a | b | c".
  std::string allowed() const;
};

/// Entries of a parameter table (the one way tables are written; the default's text is the
/// number to 12 significant digits).
namespace parameter_specs {
ParameterSpec real(std::string key, double def, double lo, double hi, std::string unit,
                   std::string description);
ParameterSpec integer(std::string key, long def, long lo, long hi, std::string description);
ParameterSpec boolean(std::string key, bool def, std::string description);
/// The first choice is the default.
ParameterSpec choice(std::string key, std::vector<std::string> choices, std::string description);
/// A file name; not given: none (or the meaning the description says).
ParameterSpec path(std::string key, std::string description);
ParameterSpec text(std::string key, std::string def, std::string description);
/// A real default as a table writes it.
std::string default_text(double value);
}  // namespace parameter_specs

}  // namespace oilc

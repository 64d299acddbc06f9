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

/// An old name of a key, accepted for a release: the simulation's configuration files named the
/// walk `walk.*`, the learner `ilc.*` and the DCM gain `controller.kxi`, where the gains files
/// (and Python and the gain-selection workflow) say `walking.*`, `learning.*` and `model.kxi`; the
/// gains files' vocabulary is the one, and the gains files' `learning.turn_angle` moved to
/// `walking.turn_angle`, the walk's heading change (docs/configuration.md, "Old key names").
struct KeyAlias {
  const char* alias;
  const char* key;
};
/// Every old name and its key, in documentation order (the one table of them).
const std::vector<KeyAlias>& key_aliases();
/// The key of `specs` that `typed` names: `typed` itself when it is a key of `specs` or no alias,
/// else the key it is the old name of (when that key is in `specs`).
std::string canonical_key(const std::string& typed, const std::vector<ParameterSpec>& specs);
/// The note printed (once) when an old name is used: it names the key as typed and its new name.
std::string alias_note(const std::string& typed, const std::string& key);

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

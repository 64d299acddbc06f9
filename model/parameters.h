#pragma once
// The simulation's configuration keys: one table with the thesis default, range, unit and
// meaning of each (docs/configuration.md is generated from it by `oilc keys --markdown`).
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/parameter_spec.h"

namespace oilc {

/// Every key `oilc simulate` accepts, in documentation order.
const std::vector<ParameterSpec>& simulation_parameters();
/// The key of `specs` an unknown `key` was probably meant to be (a few edits away, or the one key
/// it begins), or "" when none is near: the suggestion of an unknown-key error.
std::string nearest_key(const std::string& key, const std::vector<ParameterSpec>& specs);
/// The entry of `key` in simulation_parameters() (its range is the one home of that range).
const ParameterSpec& simulation_parameter(const std::string& key);

/// Values for the keys of a parameter table; every value is validated when it is set.
class ParameterSet {
 public:
  explicit ParameterSet(const std::vector<ParameterSpec>& specs = simulation_parameters());

  /// Sets one key from text. InputError for an unknown key, a malformed or out-of-range value.
  void set(const std::string& key, const std::string& value);
  /// "KEY=VALUE" as given to --set.
  void set_assignment(const std::string& assignment);
  /// Reads a YAML file of nested maps (walk: {t_ss: 0.7}) or dotted keys (walk.t_ss: 0.7).
  /// Errors about the file itself (unreadable, a directory, malformed, more than one document,
  /// not a map, empty where `empty_ok` is false) name `option`, the flag that gave the path;
  /// errors about a key name the key. A key given twice (also as a nested and a dotted key,
  /// `walk: {t_ss: 1}` and `walk.t_ss: 2`) and a key that is not a plain name are refused.
  void load_yaml(const std::string& path, const std::string& option = "--config", bool empty_ok = true);

  double real(const std::string& key) const;
  long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  /// The key holds its table's default (not given, or given as the default's text).
  bool is_default(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  /// An interval key's [lo, hi]; empty when the key was not given (its default is "").
  std::optional<std::pair<double, double>> interval(const std::string& key) const;

  const std::vector<ParameterSpec>& specs() const { return specs_; }

 private:
  const ParameterSpec& spec(const std::string& key) const;
  std::vector<ParameterSpec> specs_;
  std::map<std::string, std::string> values_;
};

/// Parses a finite real number; InputError naming `key` otherwise.
double parse_real(const std::string& key, const std::string& text);
long parse_integer(const std::string& key, const std::string& text);

}  // namespace oilc

#pragma once
// The simulation's configuration keys: one table with the thesis default, range, unit and
// meaning of each (docs/configuration.md is generated from it by `oilc keys --markdown`).
#include <iosfwd>
#include <map>
#include <optional>
#include <set>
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

  /// Sets one key from text. InputError for an unknown key, a malformed or out-of-range value,
  /// naming the key as typed. An old name of a key (key_aliases()) sets that key.
  void set(const std::string& key, const std::string& value);
  /// The key of the table that `typed` names: itself, or the key it is an old name of; for an old
  /// name the note alias_note() goes to the note stream, once per old name for this set.
  /// InputError naming `typed` for an unknown key (with the nearest key suggested).
  const std::string& resolve(const std::string& typed) const;
  /// Where the notes on old key names go: std::cerr unless set (nullptr: nowhere).
  void notes_to(std::ostream* out) { notes_ = out; }
  /// "KEY=VALUE" as given to --set.
  void set_assignment(const std::string& assignment);
  /// Reads `text`, the YAML of the file `path` (io/input_file.h: load_yaml_file reads the file), of
  /// nested maps (walking: {t_ss: 0.7}) or dotted keys (walking.t_ss: 0.7).
  /// Errors about the file itself (malformed, more than one document, not a map, empty where
  /// `empty_ok` is false) name `option`, the flag that gave the path;
  /// errors about a key name the key. A key given twice (also as a nested and a dotted key,
  /// `walking: {t_ss: 1}` and `walking.t_ss: 2`) and a key that is not a plain name are refused, as
  /// is a key given also under an old name (walk.t_ss) with a different value.
  void read_yaml(const std::string& text, const std::string& path, const std::string& option = "--config",
                 bool empty_ok = true);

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
  std::ostream* notes_;
  mutable std::set<std::string> noted_; /**< the old names already noted */
};

/// InputError when two (key, value) assignments of one source (a file, a dict) name the same key of
/// `specs`, one by its old name (key_aliases()), with different values: the message names both as
/// written and `source`. The same value under both names is one setting.
void refuse_alias_conflicts(const std::vector<std::pair<std::string, std::string>>& assignments,
                            const std::vector<ParameterSpec>& specs, const std::string& source);

/// Parses a finite real number; InputError naming `key` otherwise.
double parse_real(const std::string& key, const std::string& text);
long parse_integer(const std::string& key, const std::string& text);

}  // namespace oilc

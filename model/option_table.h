#pragma once
// A command's options as one table of ParameterSpec rows (model/parameter_spec.h): the key is the
// option's name in snake_case ("max_evaluations"), the command-line flag is --max-evaluations and
// the Python keyword max_evaluations. A row gives the flag's help and range check and the
// library's check of the same value (which the Python module reaches through the library), so
// that a range or a help text is written once.
#include <map>
#include <string>
#include <vector>

#include "model/errors.h"
#include "model/parameter_spec.h"

namespace oilc {

/// Who reads a message that names another option: the command line or the Python module.
enum class FrontEnd { kCommandLine, kPython };

/// The option `key` as `front_end` spells it: "--max-evaluations" or "max_evaluations".
std::string option_name(FrontEnd front_end, const std::string& key);
/// A choice's value as `front_end` writes it: "pareto" or "'pareto'".
std::string option_value(FrontEnd front_end, const std::string& value);
/// The option `key` set to `value`: "--objective pareto" or "objective='pareto'".
std::string option_setting(FrontEnd front_end, const std::string& key, const std::string& value);

/// Runs `work`; an InputError naming a key in `renamed` (a gains-file key that an option set,
/// key -> the option as the user typed it) is rethrown naming the option.
template <class F>
auto with_option_names(const std::map<std::string, std::string>& renamed, F&& work) {
  try {
    return work();
  } catch (const InputError& e) {
    const auto it = renamed.find(e.parameter());
    if (it == renamed.end()) throw;
    throw InputError(it->second, e.reason());
  }
}

/// The row of `key`; std::logic_error when the table has none (a table and its caller disagree).
const ParameterSpec& option_row(const std::vector<ParameterSpec>& table, const std::string& key);
/// InputError naming `name` (the row's key when empty) unless `value` is finite and in
/// [min, max] (with the unit).
void require_option_value(const ParameterSpec& row, double value, const std::string& name = "");
/// The help text of a row: its description and, for a number, its range ("... ([0, 1] m)").
std::string option_help(const ParameterSpec& row);

}  // namespace oilc

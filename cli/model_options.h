#pragma once
// Command-line options that describe an iteration model (shared by eig, fixed-point, sweeps).
#include <CLI/CLI.hpp>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "analysis/model_settings.h"
#include "analysis/spectrum_routes.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/option_table.h"
#include "model/parameters.h"

namespace oilc::cli {

/// The model flags' values (the library's settings, with its defaults).
struct ModelOptions : ModelSettings {
  IterationModel model() const { return to_iteration_model(*this); }
};

/// Registers the model options; `with_gains` false leaves out --kf/--kl, `with_scalars` false
/// --waypoints/--t-iter/--b/--kxi (a sweep takes lists for them).
void add_model_options(CLI::App& app, ModelOptions& o, bool with_gains = true, bool with_scalars = true);
/// The plant options alone (--mass-error, ..., --sample-time), for commands with a gains file.
/// `over_gains_file`: the flags override a gains file's keys (check, tune), so --help shows "the
/// gains file's value" as their default rather than the built-in one.
void add_plant_options(CLI::App& app, ModelOptions& o, bool over_gains_file = false);
void add_method_option(CLI::App& app, std::string& method);
SpectrumMethod parse_method(const std::string& method);
/// The one check of every numeric option's text: refuses an empty value (CLI11 would read it
/// as 0), text that is not a number, for reals NaN, infinity and overflow (which would
/// otherwise leak into the model), for integers a fraction or a value beyond int. The message
/// names the flag as typed (CLI11 prefixes the option name).
CLI::Validator finite_number(bool integer);
/// Refuses an empty text (a path, list or choice that is "" would read as "not given").
CLI::Validator non_empty_text();
/// Adds finite_number() to every real and integer option of `app` and its sub-commands, and
/// non_empty_text() to every text option; run once after every command has registered its
/// options.
void require_finite_numbers(CLI::App& app);
/// The row `key` of an option table (model/option_table.h) as the option --KEY bound to
/// `target`: the row's help (with its range), the default --help shows (the target's value), and
/// for a choice the allowed names. The range itself is checked where the library reads the value.
CLI::Option* add_table_option(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                              double& target);
CLI::Option* add_table_option(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                              int& target);
CLI::Option* add_table_option(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                              std::string& target);
/// The keys of the rows of `table` given on the command line.
std::set<std::string> given_options(const CLI::App& app, const std::vector<ParameterSpec>& table);
/// An option whose absence is told apart from every value (no NaN sentinel).
CLI::Option* add_optional_real(CLI::App& app, const std::string& name, std::optional<double>& target,
                               const std::string& description);
/// The plant flags of add_plant_options given on the command line, written over the gains
/// file's keys in `p` (--mass-error over model.mass_error, --sample-time over
/// control.sample_time, ...); returns the map key -> flag of the keys it set, for as_typed.
std::map<std::string, std::string> apply_plant_flags(const CLI::App& app, ParameterSet& p);
/// A gains file read for a command: its keys (gain_file_parameters), with the plant flags of the
/// command line written over them by apply_plant_flags, and the map key -> flag of those.
struct GainsFile {
  ParameterSet keys;
  std::map<std::string, std::string> renamed; /**< for with_flag_names */
};
/// Reads the gains file at `path` (errors name `--gains`); an empty file names no gains and is
/// refused.
GainsFile load_gains_file(const CLI::App& app, const std::string& path);
/// `e` with its parameter spelled as the user typed it: a key in `renamed` becomes its flag
/// (a value that came from a flag), and a library's own name of a quantity ("t-iter", "t_iter",
/// "waypoints") that is an option of `command` becomes that option ("--t-iter").
InputError as_typed(const InputError& e, const CLI::App* command,
                    const std::map<std::string, std::string>& renamed = {});
/// Runs `work`, rethrowing its InputError through as_typed(e, nullptr, renamed).
template <class F>
auto with_flag_names(const std::map<std::string, std::string>& renamed, F&& work) {
  try {
    return work();
  } catch (const InputError& e) {
    throw as_typed(e, nullptr, renamed);
  }
}
/// Each KEY=VALUE of `assignments` set into `p`; a malformed one is refused naming `option`.
void set_assignments(ParameterSet& p, const std::vector<std::string>& assignments, const std::string& option);
/// --force: run work estimated beyond the time, memory or output limits (sweeps/work_cost.h).
void add_force_option(CLI::App& app, bool& force);
/// Where a command prints its work estimate: stderr, or nowhere under --quiet.
std::ostream& estimate_log(bool quiet);
/// "FROM:TO" as two reals; InputError naming `name` otherwise.
std::pair<double, double> parse_range(const std::string& name, const std::string& text);

}  // namespace oilc::cli

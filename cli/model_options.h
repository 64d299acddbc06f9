#pragma once
// Command-line options that describe an iteration model (shared by eig, fixed-point, sweeps).
#include <CLI/CLI.hpp>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "analysis/iteration_model.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/parameters.h"

namespace oilc::cli {

struct ModelOptions {
  int waypoints = defaults::kWaypointsPerIteration;
  double t_iter = defaults::kIterationDuration;
  double kf = 1.0;
  double kl = 1.0;
  double b = defaults::kTimeConstant;
  double kxi = defaults::kDcmGain;
  std::string mode = "measured";
  std::string terminal = "analysis";
  std::optional<double> kf_ds;        // not given: = kf
  std::optional<double> kl_sagittal;  // not given: = kl
  double turn_angle_deg = 0.0;
  double ds_share = 0.25;
  bool planar = false;
  int q_filter = 0;  // Q-filter half-width [waypoints] (ilc.q_filter)
  // The robot where it is not the learner's model (docs/robustness.md).
  double mass_error = 0.0;
  double height_error = 0.0;   // [m]
  double actuation_lag = 0.0;  // [s]
  int delay_samples = 0;
  std::string measurement = "ideal";
  double lowpass_cutoff = 5.0;  // [Hz]
  double sample_time = 0.0;     // [s]

  IterationModel model() const;
};

/// Registers the model options; `with_gains` false leaves out --kf/--kl, `with_scalars` false
/// --waypoints/--t-iter/--b/--kxi (a sweep takes lists for them).
void add_model_options(CLI::App& app, ModelOptions& o, bool with_gains = true, bool with_scalars = true);
/// The plant options alone (--mass-error, ..., --sample-time), for commands with a gains file.
void add_plant_options(CLI::App& app, ModelOptions& o);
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
/// An option whose absence is told apart from every value (no NaN sentinel).
CLI::Option* add_optional_real(CLI::App& app, const std::string& name, std::optional<double>& target,
                               const std::string& description);
/// The plant flags of add_plant_options given on the command line, written over the gains
/// file's keys in `p` (--mass-error over model.mass_error, --sample-time over
/// control.sample_time, ...); returns the map key -> flag of the keys it set, for as_typed.
std::map<std::string, std::string> apply_plant_flags(const CLI::App& app, ParameterSet& p);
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
/// --force: run work estimated beyond the time, memory or output limits (sweeps/progress.h).
void add_force_option(CLI::App& app, bool& force);
/// Before one spectrum of `m`: refuses it by `parameter` when its estimate is over the limits
/// (unless `force`). With `norms` the transient-peak search counts the powers it will take
/// from rho (the search stops once the powers fell by 1e-6: ln 1e-6 / ln rho + 10, at most
/// `max_power`): the worst case of max_power
/// powers would refuse most large matrices whose powers decay in a few steps. rho is computed
/// for this only when the worst case is over the limits and the eigenvalues take under a tenth
/// of the time limit.
void require_spectrum_feasible(const IterationModel& m, SpectrumMethod method, bool norms, int max_power,
                               const std::string& parameter, bool force, const std::string& label,
                               const std::string& hint = "");
/// "FROM:TO" as two reals; InputError naming `name` otherwise.
std::pair<double, double> parse_range(const std::string& name, const std::string& text);

}  // namespace oilc::cli

#pragma once
// Command-line options that describe an iteration model (shared by eig, fixed-point, sweeps).
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "analysis/iteration_model.h"
#include "model/defaults.h"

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
  // The robot where it is not the learner's model (docs/robustness.md).
  double mass_error = 0.0;
  double height_error = 0.0;     // [m]
  double actuation_lag = 0.0;    // [s]
  int delay_samples = 0;
  std::string measurement = "ideal";
  double lowpass_cutoff = 5.0;   // [Hz]
  double sample_time = 0.0;      // [s]

  IterationModel model() const;
};

/// Registers the model options; `with_gains` false leaves out --kf/--kl (swept elsewhere).
void add_model_options(CLI::App& app, ModelOptions& o, bool with_gains = true);
/// The plant options alone (--mass-error, ..., --sample-time), for commands with a gains file.
void add_plant_options(CLI::App& app, ModelOptions& o);
void add_method_option(CLI::App& app, std::string& method);
SpectrumMethod parse_method(const std::string& method);
/// The one check of every numeric option's text: refuses an empty value (CLI11 would read it
/// as 0) and, for reals, NaN and infinity (which would otherwise leak into the model). The
/// message names the flag as typed (CLI11 prefixes the option name).
CLI::Validator finite_number();
/// Adds finite_number() to every real and integer option of `app` and its sub-commands; run
/// once after every command has registered its options.
void require_finite_numbers(CLI::App& app);
/// An option whose absence is told apart from every value (no NaN sentinel).
CLI::Option* add_optional_real(CLI::App& app, const std::string& name, std::optional<double>& target,
                               const std::string& description);
/// "FROM:TO" as two reals; InputError naming `name` otherwise.
std::pair<double, double> parse_range(const std::string& name, const std::string& text);

}  // namespace oilc::cli

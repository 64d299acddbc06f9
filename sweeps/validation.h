#pragma once
// `oilc validate` (docs/validation.md): the toolkit's prediction of a robot's learning rate, made
// from a short log, checked against the rate the robot shows over a long walk.
//  1. the plant (the point mass, or any other through a PlantRunner: the humanoid) walks the
//     gains file's timing with its gains for `iterations` iterations, recording the learned offsets
//     and the controller's log (t, v_c, xi, x);
//  2. measured: the per-iteration rate of the learned offsets (analysis/learning_rate.h);
//  3. nominal: the spectral radius of the thesis's lifted model for the file's gains and timing,
//     the plant taken to be the learner's model;
//  4. fitted: the plant stage of `oilc fit` (force scale, lag, delay, a VRP disturbance) on the
//     first `log_iterations` iterations of the log -- with a force-sensor log the force scale is
//     split into the contact force the sensors see and a mass error (measured_force_scale) --,
//     and the spectral radius of the mismatch model of that plant with the walk's VRP measurement, in
//     continuous time (a fitted delay enters as a lag of the same length: the two agree to first order) and
//     sampled at the log's period. The sampled loop's largest eigenvalues belong to offsets that alternate
//     from waypoint to waypoint, whose learning the sample before each waypoint slows (the learner reads an
//     error that is still partly the previous waypoint's); a walk's smooth offsets converge at the rate of
//     the continuous model (docs/validation.md). So the continuous radius predicts the measured rate, the
//     sampled one bounds every mode;
//  5. robust: the worst spectral radius of the sampled loop over the fit's uncertainty box
//     (estimate +- `sigmas` standard deviations, as `oilc fit --uncertainty-out` writes it).
// Rates and radii are given per axis (sagittal, lateral: the file's k_l per axis) and overall.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/learning_rate.h"
#include "analysis/log_fit.h"
#include "analysis/robustness.h"
#include "model/parameters.h"
#include "model/simulator.h"

namespace oilc {

/// The gains file's walking timing, model, gains, measurement and control period (the same keys
/// in both tables, and control.sample_time as sim.dt when it is > 0), set into `simulation` (a table of
/// simulation_parameters() or of a plant that extends it); the file's plant errors too when
/// `with_plant_errors` (the point mass: the file's errors are the truth), else they must be 0 (InputError
/// naming the key: the plant has its own).
void apply_gains_to_simulation(const ParameterSet& gains, ParameterSet& simulation, bool with_plant_errors);
/// Refuses (InputError naming `--set`) a --set KEY=VALUE of a key the gains file sets (use
/// --gains-set) or validate itself sets (learning.learner, learning.enabled, walking.iterations, sim.dt): the
/// walk and the predictions must see the same gains.
void refuse_gains_keys(const std::vector<std::string>& assignments);
/// The fewest iterations validate walks: the floor test needs five differences after the
/// transient ones (analysis/learning_rate.h).
inline constexpr int kMinValidationIterations = 10;

struct ValidationSpec {
  int iterations = 12;    /**< the long walk (walking.iterations) */
  int log_iterations = 3; /**< iterations of the log the fit reads, from the start of the walk */
  double sigmas = 3.0;    /**< width of the fit's uncertainty box [standard deviations] */
  int max_delay = 10;     /**< delays the fit tries [control samples] */
  RobustOptions robust;
  /// Passed to the walk (SimulationOptions::progress); empty: none.
  std::function<void(long done, long total)> progress;
};

/// A spectral radius per axis and the larger.
struct AxisRadii {
  double sagittal = 0.0, lateral = 0.0;
  double overall() const { return std::max(sagittal, lateral); }
};

struct ValidationResult {
  /// Empty when the robot fell before 4 iterations were complete (run.fall says when and why).
  std::optional<MeasuredRate> measured;
  AxisRadii nominal;
  AxisRadii fitted;         /**< continuous time: the rate of smooth offsets */
  AxisRadii fitted_sampled; /**< the sampled loop: every mode */
  PlantFit fit;
  /// With a force-sensor log: the force scale its sensors see (kappa = h / (1 + mass_error)).
  std::optional<MeasuredForceScale> force_scale;
  PlantMismatch fitted_plant; /**< the errors the fit gives (sampled at the log's period) */
  UncertaintyBox box;         /**< the fit's uncertainty box */
  WorstCase robust;           /**< over the box (the planar model) */
  SimulationResult run;       /**< the long walk (no trajectory kept) */
  double log_end = 0.0;       /**< the fit read t <= log_end [s] */
};

/// InputError naming the option for counts out of range.
void validate(const ValidationSpec& spec);

/// Runs the validation of the gains file `gains` on `plant`, whose configuration is `config`
/// (the file's timing and gains already applied, see apply_gains_to_simulation; the walk's
/// length is the spec's). The walk must not turn (InputError naming walking.turn_angle). If the
/// robot falls, the nominal radii are still given and run.fall says when and why.
ValidationResult run_validation(const ParameterSet& gains, const SimulationConfig& config,
                                const PlantRunner& plant, const ValidationSpec& spec);

}  // namespace oilc

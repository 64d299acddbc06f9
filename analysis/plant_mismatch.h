#pragma once
// A plant that is not the learner's model: the errors of the point-mass simulation (mass,
// CoM height, actuation lag, a pure delay), the learner's VRP measurement, and the sampling
// of the control loop. docs/robustness.md says what each means physically.
//
// The learner and the DCM controller keep the model's b, k_xi and mass; the realised contact
// force per unit model mass is h f / b^2 with f = x - v_c (2.5) and h = (dz + height_error) / dz,
// passed through the lag and the delay; the CoM accelerates by 1 / (1 + mass_error) of it.
// Altogether x_dd = kappa f / b^2 with the force scale
//   kappa = (1 + height_error / dz) / (1 + mass_error),  dz = b^2 g.
#include <string>
#include <utility>

#include "model/defaults.h"
#include "model/plant.h"

namespace oilc {

/// The shortest lag the continuous-time model resolves [s]: below it the matrix exponential of
/// the stiff lag loses accuracy, and the learning cannot tell such a lag from none (a 1 us lag
/// changes rho by about 5e-5 at n = 12, T_iter = 0.6 s). Shorter positive lags are refused.
inline constexpr double kShortestContinuousLag = 1e-6;

struct PlantMismatch {
  double mass_error = 0.0;    /**< true mass / model mass - 1 [-] */
  double height_error = 0.0;  /**< CoM height estimate minus true height [m] */
  double actuation_lag = 0.0; /**< first-order lag of the contact force [s]; 0 = none */
  int delay_samples = 0;      /**< pure delay of the contact force [samples of sample_time] */
  MeasurementKind measurement = MeasurementKind::kIdeal; /**< the learner's VRP measurement */
  double lowpass_cutoff = defaults::kLowpassCutoff;      /**< cutoff of the dcm-model low-pass filters [Hz] */
  double sample_time = 0.0;                              /**< control period dt_s [s]; 0 = continuous time */

  /// Whether the plant is the learner's model in continuous time: the nominal lifted model
  /// of Section 3.2 applies unchanged.
  bool is_nominal() const;
};

/// Where the robot may lie: a box of plant errors about a nominal plant (docs/robustness.md).
/// Each range is [lo, hi]; a range with lo = hi is not uncertain.
struct UncertaintyBox {
  std::pair<double, double> mass_error{0.0, 0.0};    /**< [-] */
  std::pair<double, double> height_error{0.0, 0.0};  /**< [m] */
  std::pair<double, double> actuation_lag{0.0, 0.0}; /**< [s] */
  std::pair<int, int> delay_samples{0, 0};           /**< [control samples] */

  /// No range has width: the box is one point.
  bool is_point() const;
};

/// h = (dz + height_error) / dz, the scale of the realised horizontal force, dz = b^2 g.
double height_scale(const PlantMismatch& p, double b, double gravity);

/// The parameter names and ranges are the simulator's keys (model.mass_error, ...), named as
/// the command-line flags (--mass-error, ...). A sampled plant needs T / sample_time whole; a
/// delay needs sample_time > 0. InputError otherwise.
void validate(const PlantMismatch& p, double waypoint_duration);

}  // namespace oilc

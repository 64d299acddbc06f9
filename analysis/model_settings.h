#pragma once
// The iteration model as a user states it: the values of the CLI's model flags and of the Python
// module's keywords, with the same defaults, turned into an IterationModel in one place.
#include <optional>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "model/choice_names.h"
#include "model/defaults.h"

namespace oilc {

struct ModelSettings {
  int waypoints = defaults::kWaypointsPerIteration;  /**< n = T_iter / dt_ILC */
  double t_iter = defaults::kIterationDuration;      /**< [s] */
  double kf = IterationModel{}.kf_ss;                /**< k_f (in SS when kf_ds is given) */
  double kl = IterationModel{}.kl_lateral;           /**< k_l (lateral when kl_sagittal is given) */
  double b = defaults::kTimeConstant;                /**< [s] */
  double kxi = defaults::kDcmGain;                   /**< [1/s] */
  std::string mode = error_signal_names()[0];        /**< measured or commanded */
  std::string terminal = terminal_anchor_names()[0]; /**< analysis or printed */
  std::optional<double> kf_ds;                       /**< not given: = kf */
  std::optional<double> kl_sagittal;                 /**< not given: = kl */
  double turn_angle_deg = 0.0;                       /**< Delta alpha per iteration [deg] */
  double ds_share = defaults::kDsShare;              /**< T_DS / (T_SS + T_DS) */
  bool planar = false;
  int q_filter = 0; /**< Q-filter half-width w [waypoints] (learning.q_filter; 0: off) */
  // The robot where it is not the learner's model (docs/robustness.md).
  double mass_error = 0.0;
  double height_error = 0.0;  /**< [m] */
  double actuation_lag = 0.0; /**< [s] */
  int delay_samples = 0;
  std::string measurement = measurement_names()[0];       /**< ideal, force-sensor or dcm-model */
  double lowpass_cutoff = PlantMismatch{}.lowpass_cutoff; /**< [Hz] */
  double sample_time = 0.0;                               /**< [s]; 0: continuous time */
};

/// The model the settings state. InputError naming `turn_angle` (its range in degrees), `mode`,
/// `terminal` or `measurement` for a value out of range or not a choice; the rest is checked by
/// validate().
IterationModel to_iteration_model(const ModelSettings& s);

}  // namespace oilc

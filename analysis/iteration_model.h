#pragma once
// One description of "the learning loop a user has" (walking timing, model, gains) and the
// iteration matrix that belongs to it. Its spectrum by the right route:
// analysis/spectrum_routes.h.
#include <optional>
#include <string>
#include <vector>

#include "analysis/lifted_model.h"
#include "analysis/plant_mismatch.h"
#include "model/defaults.h"

namespace oilc {

struct IterationModel {
  int n = defaults::kWaypointsPerIteration;     /**< waypoints per iteration, T_iter / dt_ILC */
  double t_iter = defaults::kIterationDuration; /**< iteration duration 2 (T_SS + T_DS) [s] */
  double ds_share = defaults::kDsShare;         /**< T_DS / (T_SS + T_DS) (thesis: 0.3 / 1.2) */
  double b = defaults::kTimeConstant;           /**< [s] */
  double kxi = defaults::kDcmGain;              /**< [1/s] */
  double kf_ss = defaults::kForgettingFactor;   /**< forgetting factor in SS */
  double kf_ds = defaults::kForgettingFactor;   /**< forgetting factor in DS */
  double kl_sagittal = defaults::kLearningGain; /**< learning gain, sagittal */
  double kl_lateral = defaults::kLearningGain;  /**< learning gain, lateral */
  double turn_angle = 0.0;                      /**< Delta alpha per iteration [rad] */
  ErrorSignal mode = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  bool planar = false; /**< both axes (also implied by per-axis gains or turning) */
  /// Q-filter half-width w [waypoints] (learning.q_filter, --q-filter; docs/lifted-model.md): 0 off.
  /// The state gains w history offsets per axis; no polynomial route applies.
  int q_filter = 0;
  PlantMismatch plant; /**< the robot where it is not the learner's model */

  double waypoint_duration() const { return t_iter / n; }
  bool constant_gains() const { return kf_ss == kf_ds; }
  bool needs_plane() const { return planar || kl_sagittal != kl_lateral || turn_angle != 0.0; }
};

/// One axis, constant gains: the model of Sections 3.2.1-3.2.3 (b, k_xi at the thesis values).
IterationModel constant_gain_model(int n, double t_iter, double kf, double kl);

/// InputError naming the parameter for a non-positive duration, n < 1, non-finite gains.
void validate(const IterationModel& m);

/// Whether waypoint j of the iteration lies in single support (the SS/DS pattern of the step
/// plan, Section 3.1.1: SS, DS, SS, DS).
std::vector<bool> single_support_pattern(int n, double t_iter, double ds_share);

/// One-axis spec of the lateral (or, with `sagittal`, the sagittal) learning loop.
LiftedSpec lifted_spec(const IterationModel& m, bool sagittal = false);
PlanarLiftedSpec planar_spec(const IterationModel& m);

/// The iteration matrix: (n+1+w) x (n+1+w), or 2(n+1+w) square for the plane (w: the
/// Q-filter's half-width, 0 by default); with a plant that is not nominal, the mismatched
/// matrix of dimension axes (P + n + w), P the plant's states.
Eigen::MatrixXd build_iteration_matrix(const IterationModel& m);
/// Its dimension, without building it.
long iteration_matrix_dimension(const IterationModel& m);

}  // namespace oilc

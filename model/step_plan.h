#pragma once
// Step plan of DCM walking (thesis Section 2.1.2, iteration definition of Section 3.1.1).
//
// Phases, in order:
//   1. start transfer from standing to the continuity waypoint of [EMO17] (Figure 2.2b),
//   2. DS transfer onto the left foot,
//   3. K iterations of [SS left, DS left->right, SS right, DS right->left] (Section 3.1.1),
//   4. a closing SS on the left foot (the right foot is set beside it) and a DS transfer to the
//      midpoint between the feet,
//   5. a standing hold (not a transition phase).
// Iteration i starts at the beginning of its SS on the left foot and has its own frame G_i,
// rotated by i * turn_angle about z (R_Delta of (3.1)).
#include <Eigen/Core>
#include <vector>

#include "model/defaults.h"
#include "model/trajectory.h"

namespace oilc {

/// Tolerance of the plan's phase boundaries [s]: far above the rounding of a start time summed
/// over an hour of walking (about 1e-10 s), far below any sample time (>= 1e-5 s).
inline constexpr double kPhaseTimeTolerance = 1e-7;

enum class PhaseKind { kStartTransfer, kDoubleSupport, kSingleSupport, kStand };

struct WalkParameters {
  double single_support = defaults::kSingleSupport;   /**< T_SS [s] */
  double double_support = defaults::kDoubleSupport;   /**< T_DS [s] */
  double step_length = defaults::kStepLength;         /**< sagittal advance per step [m] */
  double step_lateral = 0.0;                          /**< lateral advance per step, + = left [m] */
  double foot_separation = defaults::kFootSeparation; /**< lateral distance of the feet centres [m] */
  double turn_angle = 0.0;                            /**< Delta alpha, heading change per iteration [rad] */
  int iterations = 10;                                /**< K walking iterations */
  PolynomialOrder order = PolynomialOrder::kLinear;   /**< f_phi of (2.7) */
  double start_transfer = defaults::kStartTransfer;   /**< duration of phase 1 [s] */
  double stand_hold = defaults::kStandHold;           /**< standing after the last transfer [s] */
  double b = defaults::kTimeConstant;                 /**< DCM time constant [s] */
  double gravity = defaults::kGravity;                /**< [m/s^2] */
};

struct Phase {
  PhaseKind kind = PhaseKind::kStand;
  double t_start = 0.0;                              /**< [s] */
  double duration = 0.0;                             /**< [s] */
  Eigen::Vector3d v_start = Eigen::Vector3d::Zero(); /**< VRP at phase start [m] */
  Eigen::Vector3d v_end = Eigen::Vector3d::Zero();   /**< VRP at phase end [m] */
  Eigen::Vector3d xi_end = Eigen::Vector3d::Zero(); /**< DCM waypoint at phase end [m] (backward recursion) */
  Eigen::Vector3d xi_start = Eigen::Vector3d::Zero(); /**< DCM waypoint at phase start [m] */
  Eigen::Vector3d x_start = Eigen::Vector3d::Zero();  /**< CoM at phase start [m] (forward from standing) */
  int transition_index = 0;                           /**< phi, 1-based; 0 for the standing hold */
  int iteration = -1;   /**< iteration this phase belongs to (-1 before iteration 0) */
  int side = 0;         /**< SS: stance foot (+1 left, -1 right); DS: foot the VRP moves
                             onto (0 for the transfer to the midpoint) */
  double heading = 0.0; /**< heading of the frame G_iteration [rad] */
};

/// Desired VRP, DCM and CoM of the plan at one instant.
struct PlanSample {
  Eigen::Vector3d vrp;
  Eigen::Vector3d dcm;
  Eigen::Vector3d com;
};

/// One waypoint of the learner's list, sampled from the plan every dt_ILC from the start of
/// iteration 0 (Algorithm 1, line 4).
struct WaypointSample {
  Eigen::Vector3d vrp; /**< v_d at the waypoint [m] */
  Eigen::Vector3d dcm; /**< DCM of the sampled, linearly interpolated v_d [m] */
  bool single_support; /**< waypoint lies in an SS phase (k_f of SS) */
  bool can_learn;      /**< phi_c + 4 <= n_phi (Algorithm 1, line 11) */
  double heading;      /**< heading of the waypoint's iteration frame [rad] */
};

class StepPlan {
 public:
  /// Builds the plan. Throws InputError on durations that are not positive.
  explicit StepPlan(const WalkParameters& params);

  /// Desired VRP, DCM and (unless with_com is false, then zero) CoM at time t [s].
  PlanSample evaluate(double t, bool with_com = true) const;
  /// The same with the phase already looked up (`phase` must be phase_at(t)); without
  /// `with_dcm` the DCM is left zero as well.
  PlanSample evaluate(double t, const Phase& phase, bool with_com, bool with_dcm = true) const;
  /// A time within kPhaseTimeTolerance before a phase's start counts as that phase: phase
  /// starts are sums of durations and sample times multiples of dt, and over a long walk the
  /// two roundings drift apart by more than an ulp.
  const Phase& phase_at(double t) const;
  /// The same, given the index of the phase that holds t (as found by a caller stepping
  /// forward through time); checked in debug builds.
  const Phase& phase_at(double t, size_t index) const;
  const std::vector<Phase>& phases() const { return phases_; }
  const WalkParameters& parameters() const { return params_; }

  double oilc_start() const { return oilc_start_; }                /**< start of iteration 0 [s] */
  double iteration_duration() const;                               /**< T_iter [s] */
  double walk_end() const { return walk_end_; }                    /**< end of the last transfer [s] */
  double end_time() const { return end_time_; }                    /**< end of the standing hold [s] */
  int transition_phase_count() const { return transition_count_; } /**< n_phi */
  double vrp_height() const { return vrp_height_; }                /**< dz_vrp = b^2 g [m] */
  /// The additional VRP waypoint of [EMO17] that makes the DCM start at rest.
  const Eigen::Vector3d& continuity_waypoint() const { return continuity_waypoint_; }

  /// Waypoints every dt_ilc from oilc_start() until `count` samples; their DCM is the closed
  /// form (2.8) through the sampled VRP with first-order interpolation (Algorithm 1, 24-26).
  std::vector<WaypointSample> waypoint_samples(double dt_ilc, long count) const;

 private:
  // The constructor's steps, in order.
  void lay_out_phases();            /**< the phases and their VRP waypoints */
  void place_dcm_waypoints();       /**< DCM backward from the terminal standing DCM (2.8) */
  void place_continuity_waypoint(); /**< the [EMO17] waypoint: the DCM starts at rest */
  void place_com();                 /**< CoM forward from standing (2.10) */
  void add_phase(PhaseKind kind, double duration, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                 int iteration, double heading, bool transition, int side);

  WalkParameters params_;
  std::vector<Phase> phases_;
  double oilc_start_ = 0.0;
  double walk_end_ = 0.0;
  double end_time_ = 0.0;
  int transition_count_ = 0;
  double vrp_height_ = 0.0;
  Eigen::Vector3d continuity_waypoint_ = Eigen::Vector3d::Zero();
};

}  // namespace oilc

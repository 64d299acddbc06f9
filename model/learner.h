#pragma once
// Online learners of the VRP reference.
//
// VrpOilcLearner is Algorithm 1 of the thesis (Section 3.1.2) with the semantics of the
// analysis (docs/model.md): at waypoint instant k it learns waypoint k+n of the next iteration (3.2) or
// (3.13), stores it in a list of n+1 waypoints and recomputes the learned DCM through all known
// waypoints (lines 23-26), the newest learned one included, anchored at the original reference
// beyond it. The printed terminal of line 20 (anchor at the original DCM of the newest
// waypoint's instant) is an option.
//
// PreviousIterationLearner is the failed design (3.16)-(3.19) of Section 3.1.5.
//
// Both are usable inside a real-time loop: every buffer is allocated in the constructor and
// update() allocates nothing.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "model/defaults.h"
#include "model/geometry.h"
#include "model/step_plan.h"

namespace oilc {

enum class ErrorSignal { kMeasured, kCommanded };  /**< (3.2) or (3.13) */
enum class TerminalAnchor { kAnalysis, kPrinted }; /**< docs/model.md */

struct LearnerGains {
  double kf_single_support = defaults::kForgettingFactor; /**< forgetting factor k_f in SS [-] */
  double kf_double_support =
      defaults::kForgettingFactor;              /**< forgetting factor k_f in DS [-] (Section 4.1.1) */
  double kl_sagittal = defaults::kLearningGain; /**< learning gain k_l,sa [-] */
  double kl_lateral = defaults::kLearningGain;  /**< learning gain k_l,la [-] */
};

struct LearnerSettings {
  int waypoints = defaults::kWaypointsPerIteration; /**< n = T_iter / dt_ILC */
  int ticks_per_waypoint = 10;                      /**< dt_ILC / dt_s */
  double dt_ilc = defaults::kIlcInterval;           /**< [s] */
  double dt_s = defaults::kSampleTime;              /**< [s] */
  double b = defaults::kTimeConstant;               /**< [s] */
  double turn_angle = 0.0;                          /**< Delta alpha of R_Delta (3.1) [rad] */
  LearnerGains gains;
  ErrorSignal signal = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  /// Half-width w of the Q-filter (docs/model.md): k_f multiplies the binomial average of the
  /// 2w+1 offsets u[k-w..k+w] instead of u[k]; 0: off (Algorithm 1 as printed). 0 <= w < n.
  int q_filter = 0;
};

/// The taps q_{-w..w} of the Q-filter of half-width w: the normalised binomial window
/// q_j = C(2w, w+j) / 4^w (sum 1, symmetric, frequency response cos^{2w}(theta/2)); {1} for w = 0.
std::vector<double> q_filter_weights(int half_width);

/// The learner's output for one control tick: v_l and xi_l (3-D; z is never learned).
struct LearnedReference {
  Eigen::Vector3d vrp;
  Eigen::Vector3d dcm;
};

/// Errors of the last completed control sample (t - dt_s), in the plane:
/// v_d - v_m (Definition 3.1.1) and v_d - v_c (Definition 3.1.4).
struct ErrorSample {
  Eigen::Vector2d measured = Eigen::Vector2d::Zero();
  Eigen::Vector2d commanded = Eigen::Vector2d::Zero();
};

class Learner {
 public:
  virtual ~Learner() = default;
  /// Reference for control tick `tick` (counted from the start of iteration 0), given the
  /// plan's desired values at that tick and the errors of the previous tick.
  virtual LearnedReference update(long tick, const PlanSample& desired, const ErrorSample& last) = 0;
};

class VrpOilcLearner final : public Learner {
 public:
  /// `samples` must reach at least n + 2 waypoints past the last waypoint instant simulated.
  VrpOilcLearner(const LearnerSettings& settings, std::vector<WaypointSample> samples);

  LearnedReference update(long tick, const PlanSample& desired, const ErrorSample& last) override;

  /// The reference at a waypoint tick computed with the list as it is, before that waypoint is
  /// learned (the "pre-update" reference r_k of the analysis).
  LearnedReference preview(long tick) const;

  /// Learn at waypoint 0 as well (Algorithm 1 does not: nothing has been measured yet). Used
  /// to identify the iteration matrix from the closed loop.
  void set_learn_at_first_waypoint(bool on) { learn_first_ = on; }
  /// Sets list entry m (waypoint m of iteration 0) to v_d(m) + u. Call before the first update.
  /// With a Q-filter of half-width w, m = -w..-1 sets the offsets the filter reads before the
  /// start (the previous pass's last w waypoints, zero otherwise).
  void set_initial_deviation(int m, const Eigen::Vector2d& u);
  /// Learned minus original VRP of waypoint `index`, which must still be in the list.
  Eigen::Vector2d deviation(long index) const;
  /// The Q-filter's history: the offset of waypoint `index`, one of the last w waypoint instants
  /// processed (processed - w < index <= processed, or index < 0 before the first update).
  Eigen::Vector2d history_deviation(long index) const;
  int q_filter() const { return w_; }
  int waypoints() const { return n_; }

 private:
  void process_waypoint(long k, const ErrorSample& last);
  Eigen::Vector3d& slot(long index) { return list_[static_cast<size_t>(index % capacity_)]; }
  const Eigen::Vector3d& slot(long index) const { return list_[static_cast<size_t>(index % capacity_)]; }
  void store(long index, const Eigen::Vector3d& v);
  LearnedReference interpolate(long k, int in_waypoint, const Eigen::Vector3d& xi_next) const;
  Eigen::Vector3d learned_dcm(long first, long last) const;

  LearnerSettings s_;
  std::vector<WaypointSample> samples_;
  int n_;
  long capacity_;
  // Waypoint list V_l with n+1 entries (k..k+n), stored twice so that the window is contiguous.
  std::vector<Eigen::Vector3d> list_;
  // Segment terms alpha V_j + beta V_{j+1} per axis, stored twice like the list.
  std::array<std::vector<double>, 3> segment_;
  std::vector<double> gamma_powers_;   // gamma^0 .. gamma^{n+1}
  std::vector<double> f_, a_, b_, g_;  // interpolation and (2.8) coefficients over dt_ILC
  double alpha_, beta_, gamma_;        // (3.21) at t = 0
  double height_ = 0.0;                // VRP height when it is the same at every waypoint
  bool constant_height_ = false;
  Eigen::Vector3d xi_next_ = Eigen::Vector3d::Zero();  // learned DCM at waypoint k+1
  long processed_ = -1;
  bool learn_first_ = false;
  bool stopped_ = false;
  int w_ = 0;                          // Q-filter half-width
  std::vector<double> q_;              // its taps q_{-w..w}
  std::vector<Eigen::Vector2d> hist_;  // offsets of the last w waypoint instants, index mod w
};

class PreviousIterationLearner final : public Learner {
 public:
  /// `plan` must outlive the learner.
  PreviousIterationLearner(const LearnerSettings& settings, const StepPlan& plan);
  LearnedReference update(long tick, const PlanSample& desired, const ErrorSample& last) override;

 private:
  LearnerSettings s_;
  const StepPlan& plan_;
  long ticks_per_iteration_;
  std::vector<Eigen::Vector2d> previous_offset_;  // v_l - v_d of the previous iteration
  std::vector<Eigen::Vector2d> previous_error_;   // v_d - v_m (or v_d - v_c) of it
};

/// The learning gain of the local frame G (heading psi) expressed in the plane's axes.
Eigen::Matrix2d learning_gain_matrix(const LearnerGains& gains, double heading);

}  // namespace oilc

#pragma once
// The lifted model of VRP-OILC when the plant is not the learner's model (docs/robustness.md).
//
// Over one waypoint interval the learner's reference is fixed by three numbers per axis: the
// VRP deviations u_k, u_{k+1} at its ends and the learned DCM r_{k+1} at its end (the closed
// form (2.7)/(2.8) between them). The plant's deviation state Y (CoM position and velocity, the
// lag, the delay line, the measurement filters, and for a sampled loop the error sample the
// learner reads next) therefore evolves linearly as
//   Y_{k+1} = Phi Y_k + Gamma (u_k, u_{k+1}, r_{k+1}),
// and the learner reads the error e_k = C Y_k + d_u u_k + d_r r_k at the waypoint instant (the
// left limit, with the reference r_k before the update). In continuous time Phi and Gamma come
// from one matrix exponential of the plant and a reference generator; sampled, from the control
// loop run sample by sample as the simulator runs it (force held over each sample, the error of
// the previous sample learned from). With a nominal plant the CoM decouples and the DCM error
// obeys (3.32): the model of Section 3.2 with one extra stable mode, e^{-T/b} per interval.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "analysis/lifted_model.h"
#include "analysis/plant_mismatch.h"

namespace oilc {

/// A VRP read at the waypoint instant: C Y + d_u u_k + d_r r_k + d_d d (d: a constant VRP
/// disturbance, -b^2 F / m for an external force F on the model mass m).
struct PlantOutput {
  Eigen::RowVectorXd C;
  double d_u = 0.0;
  double d_r = 0.0;
  double d_d = 0.0;
};

/// One waypoint interval of the plant, per axis (the plant is the same on both axes).
struct PlantBlock {
  std::vector<std::string> states; /**< names of the entries of Y, in order */
  Eigen::MatrixXd Phi;             /**< P x P */
  Eigen::MatrixXd Gamma;           /**< P x 3: responses to u_k, u_{k+1}, r_{k+1} */
  Eigen::VectorXd Gamma_d;         /**< P: response to a constant VRP disturbance d */
  Eigen::RowVectorXd C;            /**< the learner's error signal read from Y */
  double d_u = 0.0;                /**< its feed-through of u_k */
  double d_r = 0.0;                /**< its feed-through of r_k */
  double d_d = 0.0;                /**< its feed-through of d */
  PlantOutput measured;            /**< v_m - v_d as the learner's measurement reads it */
  PlantOutput commanded;           /**< v_c - v_d */
  int size() const { return static_cast<int>(states.size()); }
};

/// The plant block of interval w for the error signal `mode` (measured: the VRP of
/// `plant.measurement`; commanded: v_c). Continuous for sample_time 0, else sampled.
/// @pre validate(plant, w.T).
PlantBlock plant_block(const PlantMismatch& plant, const WaypointInterval& w, ErrorSignal mode);

/// Applies step maps of the mismatched loop to many lifted states at once (columns). Rows hold
/// the plant states (state-major: entry j of Y for each of the `axes` axes) and then the
/// offsets u_0..u_{n-1} (stored circularly).
class MismatchPropagator {
 public:
  /// With `disturbance` (one entry per axis, [m]) a last column carries the affine response to
  /// that constant VRP disturbance.
  /// With `q_filter` w > 0 the learner's Q-filter (docs/lifted-model.md): the rows end with the
  /// history u_{-w}..u_{-1}.
  MismatchPropagator(int n, int axes, const PlantBlock& plant, const ReferenceWeights& rw,
                     const Eigen::VectorXd& disturbance = Eigen::VectorXd(), int q_filter = 0);
  /// One waypoint: learn (3.23)/(3.41) from e_k, then the plant over the interval.
  void step(const StepGains& g);
  /// The propagated states in logical order (Y, u_0, ..., u_{n-1}, u_{-w}, ..., u_{-1}).
  Eigen::MatrixXd states() const;

 private:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // Offset u_{k+m}, -w <= m < n, lives in ring slot (offset + m + w) mod (n + w).
  Eigen::Index u_row(int m) const { return a_ * (P_ + (offset_ + m + q_) % ring_); }
  Eigen::Index physical_row(Eigen::Index logical) const;

  int n_, a_, P_, q_, ring_;
  std::vector<double> taps_;
  PlantBlock plant_;
  ReferenceWeights rw_;
  Eigen::VectorXd d_;  // empty: homogeneous only
  RowMatrix S_;
  int offset_ = 0;
};

/// The mismatched step map of waypoint `waypoint` (one axis), (P + n) x (P + n).
Eigen::MatrixXd mismatch_step_map(const LiftedSpec& spec, const PlantMismatch& plant, int waypoint = 0);

/// The dcm-model measurement's white sensor noise through one waypoint interval of the sampled
/// loop: the response of the plant states Y at its end (P rows) to a unit noise on the measured
/// CoM position (column 2q) and velocity (column 2q + 1) at control sample q, which enters before
/// the low-pass filters as in the simulator. InputError unless sampled with the dcm-model
/// measurement.
Eigen::MatrixXd sensor_noise_response(const PlantMismatch& plant, const WaypointInterval& w);

/// Dimension of the lifted state: axes * (plant states + n + q_filter).
long mismatch_dimension(const PlantMismatch& plant, const WaypointInterval& w, int n, int axes,
                        int q_filter = 0);

/// The mismatched iteration matrix (one axis, or the plane in the frame of the iteration), the
/// product of the n step maps; state (Y, u_0..u_{n-1}).
Eigen::MatrixXd mismatch_iteration_matrix(const LiftedSpec& spec, const PlantMismatch& plant);
Eigen::MatrixXd mismatch_planar_iteration_matrix(const PlanarLiftedSpec& spec, const PlantMismatch& plant);

/// The affine iteration map of the mismatched loop under a constant lateral VRP disturbance d
/// [m] (one axis): s_{i+1} = A s_i + c.
AffineIterationMap mismatch_affine_iteration_map(const LiftedSpec& spec, const PlantMismatch& plant,
                                                 double d);

/// Where the mismatched learning converges under d: s* = (I - A)^{-1} c and the offsets of the
/// measured and commanded VRP at the first waypoint instant (before its update; the sample
/// before it for a sampled loop). NumericalError when I - A is singular.
struct MismatchFixedPoint {
  Eigen::VectorXd state;
  double measured = 0.0;  /**< v_m - v_d [m] */
  double commanded = 0.0; /**< v_c - v_d [m] */
};
MismatchFixedPoint mismatch_fixed_point(const LiftedSpec& spec, const PlantMismatch& plant, double d);

/// One sample of the sampled loop, applied to plant states Y (P x columns, one axis) under the
/// reference values v_r, xi_r and the VRP disturbance d of that sample (rows over the same
/// columns): what the simulator does in one control period. Exposed so that tests can start
/// the lifted model in the simulator's state.
void sampled_plant_sample(const PlantMismatch& plant, const WaypointInterval& w, Eigen::MatrixXd& Y,
                          const Eigen::RowVectorXd& v_r, const Eigen::RowVectorXd& xi_r,
                          const Eigen::RowVectorXd& d);

}  // namespace oilc

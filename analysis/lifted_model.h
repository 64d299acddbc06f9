#pragma once
// The lifted model of VRP-OILC (thesis Section 3.2, docs/lifted-model.md), built numerically.
//
// Deviations from the original reference: u_j = v_l(j) - v_d(j) at waypoint j and
// x = xi - xi_d (measured DCM). State at waypoint instant k: s_k = (x_k, u_k, ..., u_{k+n-1}).
// One step (waypoint k to k+1), with the learned DCM reference r = sum_m w_m u_{k+m}:
//   c_k     = u_k + zeta (x_k - r_k)                              (3.22)
//   m_k     = c_k + d_k                                           (3.25)
//   u_{k+n} = k_f u_k - k_l m_k   (or - k_l c_k, commanded)        (3.23), (3.41)
//   r*_k    = r_k + w_n u_{k+n}                                   (3.29)
//   x_{k+1} = r_{k+1} + E (x_k - r*_k) - D_k / b,  E = e^{-k_xi T} (3.32)
// The iteration map (state (xi^1, v_l^1..v_l^n), (3.34), (3.61)) is the product of n step maps.
// With a Q-filter of half-width w (learning.q_filter) the learning step reads k_f (Q u)_k =
// k_f sum_{j=-w..w} q_j u_{k+j} and the state ends with the history (u_{k-w}, ..., u_{k-1}):
// s_k = (x_k, u_k, ..., u_{k+n-1}, u_{k-w}, ..., u_{k-1}), dimension 1 + n + w per axis.
#include <Eigen/Core>
#include <vector>

#include "model/defaults.h"
#include "model/learner.h"

namespace oilc {

/// Everything about one waypoint interval of duration T that the step map needs.
struct WaypointInterval {
  double T;     /**< waypoint duration [s] */
  double b;     /**< DCM time constant [s] */
  double kxi;   /**< DCM gain [1/s] */
  double alpha; /**< (3.21) */
  double beta;  /**< (3.21) */
  double gamma; /**< (3.21), e^{-T/b} */
  double E;     /**< e^{-k_xi T}, DCM error decay over one interval (3.32) */
  double zeta;  /**< 1 + k_xi b (3.27) */

  /// Weight of waypoint k+m in the learned DCM at waypoint k: w_0 = alpha,
  /// w_m = (beta + gamma alpha) gamma^{m-1}: unrolled (2.8) recursion.
  double weight(int m) const;
  /// D_k / b of (3.32) for a VRP disturbance d constant over the interval [m]: d (1-E)/(k_xi b).
  double disturbance_drift(double d) const;
};

/// @pre T > 0, b > 0, kxi > 0 (InputError naming the parameter otherwise).
WaypointInterval waypoint_interval(double T, double b, double kxi);

struct WaypointGains {
  double kf = 1.0; /**< forgetting factor at this waypoint [-] */
  double kl = 1.0; /**< learning gain at this waypoint [-] */
};

/// One axis (the straight-walking model of Section 3.2).
struct LiftedSpec {
  int n = 1; /**< waypoints per iteration */
  /// The waypoint duration T = T_iter / n [s] (the thesis's T, not T_iter); the default is the
  /// one-waypoint model of Section 3.2.1 at the thesis's T_iter.
  double T = defaults::kIterationDuration;
  double b = defaults::kTimeConstant; /**< [s] */
  double kxi = defaults::kDcmGain;    /**< [1/s] */
  ErrorSignal mode = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  /// Q-filter half-width w (docs/lifted-model.md), 0 <= w < n: k_f multiplies (Q u)_k =
  /// sum_j q_j u_{k+j} (q_filter_weights), and the state gains the history u_{-w}..u_{-1}.
  int q_filter = 0;
  /// One entry (constant gains) or n entries (waypoint j of the iteration uses gains[j]).
  std::vector<WaypointGains> gains = std::vector<WaypointGains>(
      1);  // (1): no initializer_list, which GCC 12 flags as maybe-uninitialized once inlined
};

/// Planar model: per-axis learning gains in the iteration frame and R_Delta (3.1), (3.40).
/// State: (x_x, x_y, u_0x, u_0y, ..., u_{n-1,x}, u_{n-1,y}) in the frame of the iteration.
struct PlanarLiftedSpec {
  int n = 1;
  double T = defaults::kIterationDuration; /**< the waypoint duration T_iter / n [s], as in LiftedSpec */
  double b = defaults::kTimeConstant;
  double kxi = defaults::kDcmGain;
  double turn_angle = 0.0; /**< Delta alpha per iteration [rad] */
  ErrorSignal mode = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  int q_filter = 0;                     /**< as in LiftedSpec; the history rows are planar too */
  std::vector<double> kf{1.0};          /**< 1 or n entries */
  std::vector<double> kl_sagittal{1.0}; /**< 1 or n entries */
  std::vector<double> kl_lateral{1.0};  /**< 1 or n entries */
};

/// Gains of one step in the plane of the model: u_new = R (k_f u_0 - K e) (3.23), (3.41), with
/// the a x a learning gain K and the rotation R_Delta (identity for one axis).
struct StepGains {
  double kf;
  Eigen::MatrixXd K;
  Eigen::MatrixXd R;
};

/// The gains of step k (waypoint k mod n of the iteration), validated (InputError naming the
/// gain; 1 or n entries per gain).
StepGains step_gains(const LiftedSpec& spec, int k);
StepGains step_gains(const PlanarLiftedSpec& spec, int k);

/// A planar map computed in the frame of iteration i (world = G_0) re-expressed in G_{i+1},
/// R_Delta further on: every two-row block (x, y) is rotated by R(turn_angle)^T, so that the
/// same matrix serves every iteration.
Eigen::MatrixXd in_next_iteration_frame(Eigen::MatrixXd A, double turn_angle);

struct AffineIterationMap {
  Eigen::MatrixXd A; /**< homogeneous part */
  Eigen::VectorXd c; /**< response to the constant disturbance */
};

/// The 2 x 2 matrix of (3.34) from a1..a4 of (3.27) and (3.33), as the thesis writes them.
Eigen::Matrix2d one_waypoint_matrix_closed_form(double T, double b, double kxi, double kf, double kl);

/// Dimension of the lifted state per axis: 1 + n + q_filter.
long lifted_dimension(const LiftedSpec& spec);
/// InputError naming learning.q_filter unless 0 <= w < n.
void validate_q_filter(int q_filter, int n);

/// The step map M of one waypoint (docs/lifted-model.md), (n+1) x (n+1).
Eigen::MatrixXd step_map(const LiftedSpec& spec, int waypoint);

/// The iteration matrix A, product of the n step maps of one iteration, (n+1) x (n+1).
Eigen::MatrixXd iteration_matrix(const LiftedSpec& spec);

/// A and the response c to a VRP disturbance d [m] constant over the whole iteration
/// (the affine parts of (3.34), (3.61)): s_{i+1} = A s_i + c.
AffineIterationMap iteration_affine_map(const LiftedSpec& spec, double d);

/// The commanded offsets c_k = v_c - v_d (3.22) at the waypoints k = 0 .. n-1 of one iteration
/// from the state (x, u_0, ..., u_{n-1}) under the constant VRP disturbance d [m], by the same
/// step maps as iteration_affine_map; the measured offsets are c_k + d (3.25).
std::vector<double> commanded_offsets_along(const LiftedSpec& spec, const Eigen::VectorXd& state, double d);

/// The planar iteration matrix in the frame of the iteration, 2(n+1) x 2(n+1).
Eigen::MatrixXd planar_iteration_matrix(const PlanarLiftedSpec& spec);

/// Weights of the learned DCM before (n entries) and after (n+1 entries) learning at a
/// waypoint; the printed terminal of Algorithm 1 changes the last ones (docs/model.md).
struct ReferenceWeights {
  std::vector<double> before;
  std::vector<double> after;
};
ReferenceWeights reference_weights(const WaypointInterval& w, int n, TerminalAnchor terminal);

/// Memory [bytes] a dense (n+1) x (n+1) iteration matrix and its eigen-decomposition need,
/// and the largest size the dense route accepts (ResourceLimitError beyond, with the estimate).
double dense_route_memory_bytes(long dimension);
void require_dense_route_fits(long dimension);

}  // namespace oilc

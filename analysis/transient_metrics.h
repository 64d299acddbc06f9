#pragma once
// Transient figures of merit with units that do not depend on dt_ILC (docs/lifted-model.md,
// "Transient metrics"). ||A||_2 of the lifted state mixes the DCM error with n waypoint offsets
// and grows like sqrt(n) when dt_ILC is refined; the quantities here are induced max-norm gains
// of physical signals and converge as dt_ILC -> 0.
//
// All are for the lateral learning loop of the model (its plant errors included), started from
// a VRP offset profile u^0 = v_l - v_d with the robot on its reference (plant at rest):
//  - offset amplification: max_{i >= 1} max_{|u^0|_inf = 1} |u^i|_inf  [m per m], the largest
//    factor by which the learned VRP deviation of any waypoint can exceed the initial profile's
//    largest deviation (what the support polygon constrains);
//  - DCM-error response: max over every later waypoint instant of |xi - xi_d| per unit
//    |u^0|_inf  [m per m];
//  - iterations to 10x: the first iteration i from which |u^j|_inf <= 0.1 |u^0|_inf for every
//    j >= i (checked up to the horizon), for the worst initial profile.
// The norms split A^i_uu into its identity part (a multiplication of the profile, |d_j^i|) and
// the coupling (a kernel, summed in absolute value): d_j = k_f,j - k_l without the Q-filter;
// with it (w > 0) d_j = -k_l, the filtered forgetting term being a kernel of the fixed physical
// width dt_ILC sqrt(w/2). The filter's history rows u_{-w}..u_{-1} start at zero (the learner's
// history before its first update) and are not part of the profile read: they repeat offsets of
// the list.
#include <optional>

#include "analysis/iteration_model.h"

namespace oilc {

struct TransientMetricOptions {
  int max_iterations = 200; /**< learning iterations looked at, at most */
  /// Stop once |u^i|_inf and the DCM response have both fallen below this fraction of 1.
  double settle = 1e-3;
  /// Start with the DCM on the learned reference (xi - xi_d = r_0, the learned DCM of the
  /// profile) instead of on the original one (xi = xi_d).
  bool start_on_learned_reference = false;
};

struct TransientMetrics {
  double offset_amplification = 0.0;    /**< max_i ||A^i_uu||_inf [m/m] */
  int offset_peak_iteration = 0;        /**< the i where it occurs */
  double dcm_response = 0.0;            /**< [m/m] */
  std::optional<int> iterations_to_10x; /**< absent when 0.1 is not reached within the horizon */
  int iterations_examined = 0;
};

/// InputError for turning (the metrics are per axis) or max_iterations < 1; NumericalError for
/// non-finite results.
TransientMetrics transient_metrics(const IterationModel& m, const TransientMetricOptions& options = {});

/// The spectral radius to first order in K = k_l zeta E w_n (constant gains, nominal plant, one
/// axis): each root lambda_0 of lambda^n = q, q = k_f - k_l, moves to mu = q (1 + K / (lambda_0 - E))
/// (docs/lifted-model.md, "How far rho sits from |k_f - k_l|"). InputError for q = 0.
double first_order_spectral_radius(int n, double t_iter, double b, double kxi, double kf, double kl);

/// Its limit dt_ILC -> 0: mu_j = q (1 + k_l zeta e^{-T_iter/b} / (b k_xi + (b / T_iter)(ln|q| + i theta_j))),
/// theta_j = arg q + 2 pi j, and the largest |mu_j|.
double continuum_spectral_radius(double t_iter, double b, double kxi, double kf, double kl);

/// The small parameter of the shift: max_j |k_l zeta e^{-T_iter/b} / (b k_xi + (b / T_iter)(ln|q| + i
/// theta_j))|, the relative distance |rho / |q| - 1| to first order.
double rho_shift_parameter(double t_iter, double b, double kxi, double kf, double kl);

}  // namespace oilc

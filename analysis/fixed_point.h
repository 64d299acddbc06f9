#pragma once
// Where the learning converges under a constant VRP disturbance d = v_m - v_c (3.25), by
// four routes that share no formula beyond (3.21):
//   1. the thesis's closed forms (3.65)-(3.73), one waypoint, walking in place;
//   2. the lifted affine fixed point s* = (I - A)^{-1} c of the dense iteration map;
//   3. the periodic steady state as a sparse system over all n waypoints, solved by
//      SuiteSparse UMFPACK (any n, per-waypoint gains);
//   4. the closed-loop point-mass simulation run to convergence (identification.h).
#include <Eigen/Core>
#include <vector>

#include "analysis/lifted_model.h"

namespace oilc {

/// Converged deviations from the desired VRP at a waypoint instant [m]:
/// v_m - v_d (the measured VRP) and v_c - v_d (the commanded VRP), before the update there.
struct VrpOffsets {
  double measured = 0.0;
  double commanded = 0.0;
};

/// (3.65)-(3.73) with v_d = xi_d = 0 (deviations): the thesis's phi, kappa, psi, varpi, eta,
/// e (the "rho with a tail" of (3.72), read as in docs/thesis-claims.md) and F, then (3.72) for v_m and
/// (3.73) for v_c. In the measured mode v_c follows from v_m - d; in the commanded mode v_m = v_c + d.
/// InputError when eta = 1 (no fixed point).
VrpOffsets closed_form_fixed_point(double T, double b, double kxi, double kf, double kl, ErrorSignal mode,
                                   double d);

struct FixedPoint {
  Eigen::VectorXd state;                /**< s* = (x, u_0, ..., u_{n-1}) at the iteration start */
  std::vector<VrpOffsets> per_waypoint; /**< offsets at every waypoint instant of the iteration */
};

/// The offsets at every waypoint instant of one pass through the iteration from the state s
/// (x, u_0, ..., u_{n-1}) under the constant disturbance d [m].
std::vector<VrpOffsets> offsets_along(const LiftedSpec& spec, const Eigen::VectorXd& s, double d);

/// s* = (I - A)^{-1} c (dense LU), then the offsets by one pass through the iteration.
FixedPoint lifted_fixed_point(const LiftedSpec& spec, double d);

/// The periodic orbit x_{k+n} = x_k, u_{k+n} = u_k as one sparse system in (x_k, u_k, G_k),
/// G_k = u_k + gamma G_{k+1} carrying the geometric tail of the learned DCM, solved with
/// UMFPACK. Analysis terminal only (InputError for the printed one).
FixedPoint sparse_periodic_fixed_point(const LiftedSpec& spec, double d);

/// The VRP disturbance of a constant external force: d = v_m - v_c = -b^2 F / m [m] (docs/model.md).
double disturbance_of_force(double force, double b, double mass);

}  // namespace oilc

#pragma once
#include <Eigen/Core>

namespace oilc {

/// DCM tracking controller (2.14), with the learned references of VRP-OILC (3.3):
///   v_c = v_ref + (1 + k_xi b) (xi - xi_ref).
/// With v_ref = v_d, xi_ref = xi_d it is (2.14); with v_l, xi_l it is (3.3).
struct DcmController {
  double b;   /**< DCM time constant [s] */
  double kxi; /**< DCM gain k_xi [1/s] */

  double zeta() const { return 1.0 + kxi * b; } /**< zeta = 1 + k_xi b [-] */

  Eigen::Vector3d commanded_vrp(const Eigen::Vector3d& v_ref, const Eigen::Vector3d& xi_ref,
                                const Eigen::Vector3d& xi) const {
    return v_ref + zeta() * (xi - xi_ref);
  }
  /// Commanded total force on the CoM from the commanded VRP (2.5): F = m/b^2 (x - v_c) [N].
  Eigen::Vector3d commanded_force(double mass, const Eigen::Vector3d& com, const Eigen::Vector3d& v_c) const {
    return mass / (b * b) * (com - v_c);
  }
};

}  // namespace oilc

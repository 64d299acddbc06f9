#pragma once
// Non-negative least squares, the contact-force solver of the whole-body controller
// (humanoid/whole_body_controller.h): Lawson and Hanson's active-set method ("Solving Least
// Squares Problems", 1974, ch. 23) on the normal equations, as Bro and de Jong (1997) arrange it.
#include <Eigen/Core>

namespace oilc::humanoid {

/// The minimiser of 1/2 x^T H x - c^T x subject to x >= 0, for H symmetric positive definite
/// (the normal equations H = A^T A, c = A^T b of min |A x - b|). The method is finite: it adds one
/// variable to the passive set per outer step and stops when the Kuhn-Tucker conditions hold to a
/// relative 1e-12; `outer_steps` (if given) counts the steps. At most 3 m outer steps are taken
/// (m = the number of variables), far more than the method needs; `converged` says whether the
/// conditions held at the end.
Eigen::VectorXd non_negative_least_squares(const Eigen::MatrixXd& h, const Eigen::VectorXd& c,
                                           int* outer_steps = nullptr, bool* converged = nullptr);

}  // namespace oilc::humanoid

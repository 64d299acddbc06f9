#pragma once
// Closed-form VRP, DCM and CoM trajectories of one transition phase, thesis (2.7)-(2.11),
// after [EMO17] and [MEOAS18].

namespace oilc {

/// Order of the interpolation polynomial f_phi of (2.7): 1, 3 or 5.
enum class PolynomialOrder { kLinear = 1, kCubic = 3, kQuintic = 5 };

/// p-th time derivative of the interpolation polynomial f(t) over a phase of duration
/// `duration` [s] (2.7): f(0) = 0, f(T) = 1, 0 <= f <= 1.
/// @pre duration > 0, 0 <= t <= duration.
double interpolation_derivative(PolynomialOrder order, int p, double t, double duration);

/// sigma(t) = sum_{p=0}^{n_poly} b^p f^{(p)}(t), thesis (2.9).
double sigma(PolynomialOrder order, double t, double duration, double b);
/// rho(t) = sum_{p=0}^{floor(n_poly/2)} b^{2p} f^{(2p)}(t), thesis (2.11).
double rho(PolynomialOrder order, double t, double duration, double b);

/// Coefficients of the DCM closed form (2.8):
///   xi(t) = alpha v(0) + beta v(T) + gamma xi(T).  alpha + beta + gamma = 1.
struct DcmCoefficients {
  double alpha;
  double beta;
  double gamma;
};
DcmCoefficients dcm_coefficients(PolynomialOrder order, double t, double duration, double b);

/// Coefficients of the CoM closed form (2.10):
///   x(t) = alpha v(0) + beta v(T) + gamma xi(T) + delta x(0).  Their sum is 1.
struct ComCoefficients {
  double alpha;
  double beta;
  double gamma;
  double delta;
};
ComCoefficients com_coefficients(PolynomialOrder order, double t, double duration, double b);

/// Interpolation weight of the VRP (2.7): v(t) = (1 - f) v(0) + f v(T).
double vrp_weight(PolynomialOrder order, double t, double duration);

}  // namespace oilc

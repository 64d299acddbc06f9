#include "model/trajectory.h"

#include <cmath>

namespace oilc {
namespace {

// Coefficients c_j of f(s) = sum_j c_j s^j, s = t/T, for the three orders of (2.7).
struct Poly {
  int degree;
  double c[6];
};

Poly polynomial(PolynomialOrder order) {
  switch (order) {
    case PolynomialOrder::kLinear:
      return {1, {0, 1, 0, 0, 0, 0}};
    case PolynomialOrder::kCubic:  // s^2 (3 - 2 s)
      return {3, {0, 0, 3, -2, 0, 0}};
    case PolynomialOrder::kQuintic:  // s^3 (10 - 15 s + 6 s^2)
      return {5, {0, 0, 0, 10, -15, 6}};
  }
  return {1, {0, 1, 0, 0, 0, 0}};
}

}  // namespace

double interpolation_derivative(PolynomialOrder order, int p, double t, double duration) {
  const Poly poly = polynomial(order);
  if (p > poly.degree) return 0.0;
  const double s = t / duration;
  // Horner on the p-th derivative: sum_{j>=p} c_j j!/(j-p)! s^{j-p}, divided by T^p.
  double value = 0.0;
  for (int j = poly.degree; j >= p; --j) {
    double falling = 1.0;  // j! / (j-p)!
    for (int q = 0; q < p; ++q) falling *= static_cast<double>(j - q);
    value = value * s + poly.c[j] * falling;
  }
  double scale = 1.0;
  for (int q = 0; q < p; ++q) scale *= duration;
  return value / scale;
}

double sigma(PolynomialOrder order, double t, double duration, double b) {
  double sum = 0.0;
  double bp = 1.0;
  for (int p = 0; p <= static_cast<int>(order); ++p) {
    sum += bp * interpolation_derivative(order, p, t, duration);
    bp *= b;
  }
  return sum;
}

double rho(PolynomialOrder order, double t, double duration, double b) {
  double sum = 0.0;
  double b2p = 1.0;
  for (int p = 0; p <= static_cast<int>(order) / 2; ++p) {
    sum += b2p * interpolation_derivative(order, 2 * p, t, duration);
    b2p *= b * b;
  }
  return sum;
}

DcmCoefficients dcm_coefficients(PolynomialOrder order, double t, double duration, double b) {
  const double g = std::exp((t - duration) / b);  // gamma_xi(t) = e^{(t-T)/b}
  double s_t, s_T;
  if (order == PolynomialOrder::kLinear) {  // sigma = t/T + b/T, written out for the hot path
    s_t = (t + b) / duration;
    s_T = 1.0 + b / duration;
  } else {
    s_t = sigma(order, t, duration, b);
    s_T = sigma(order, duration, duration, b);
  }
  return {1.0 - s_t - g * (1.0 - s_T), s_t - g * s_T, g};
}

ComCoefficients com_coefficients(PolynomialOrder order, double t, double duration, double b) {
  // (e^{t/b} - e^{-t/b}) / (2 e^{T/b}), written without overflow for long phases.
  const double h = 0.5 * (std::exp((t - duration) / b) - std::exp(-(t + duration) / b));
  const double d = std::exp(-t / b);
  const double r_t = rho(order, t, duration, b);
  const double r_0 = rho(order, 0.0, duration, b);
  const double s_T = sigma(order, duration, duration, b);
  return {1.0 - r_t - (1.0 - r_0) * d - h * (1.0 - s_T), r_t - r_0 * d - h * s_T, h, d};
}

double vrp_weight(PolynomialOrder order, double t, double duration) {
  if (order == PolynomialOrder::kLinear) return t / duration;
  return interpolation_derivative(order, 0, t, duration);
}

}  // namespace oilc

// Properties of the closed forms (2.7)-(2.11): coefficient sums, boundary values, the ODEs they
// solve (checked by finite differences, not by re-deriving the formulas) and (3.21).
#include <gtest/gtest.h>

#include <cmath>

#include "model/trajectory.h"

namespace oilc {
namespace {

constexpr double kB = 0.3112;
const PolynomialOrder kOrders[] = {PolynomialOrder::kLinear, PolynomialOrder::kCubic,
                                   PolynomialOrder::kQuintic};

TEST(Trajectory, InterpolationPolynomialMeetsItsBoundaryConditions) {
  for (PolynomialOrder o : kOrders) {
    for (double T : {0.01, 0.3, 0.9, 2.4}) {
      EXPECT_NEAR(vrp_weight(o, 0.0, T), 0.0, 1e-15);
      EXPECT_NEAR(vrp_weight(o, T, T), 1.0, 1e-14);
      for (int i = 0; i <= 50; ++i) {
        const double f = vrp_weight(o, T * i / 50.0, T);
        EXPECT_GE(f, -1e-15);
        EXPECT_LE(f, 1.0 + 1e-15);
      }
    }
  }
}

TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  for (PolynomialOrder o : kOrders) {
    const double T = 0.7;
    for (int p = 0; p < static_cast<int>(o); ++p) {
      for (double t : {0.1, 0.35, 0.6}) {
        const double h = 1e-6;
        const double fd =
            (interpolation_derivative(o, p, t + h, T) - interpolation_derivative(o, p, t - h, T)) / (2 * h);
        const double exact = interpolation_derivative(o, p + 1, t, T);
        EXPECT_NEAR(fd, exact, 1e-5 * std::max(1.0, std::abs(exact))) << "order " << int(o) << " p " << p;
      }
    }
  }
}

TEST(Trajectory, DcmCoefficientsSumToOneAndStayInTheTriangle) {
  for (PolynomialOrder o : kOrders) {
    for (double T : {0.01, 0.3, 0.9, 2.4}) {
      for (int i = 0; i <= 40; ++i) {
        const double t = T * i / 40.0;
        const DcmCoefficients c = dcm_coefficients(o, t, T, kB);
        // The sum is 1 identically; in floating point the terms sigma(t) and sigma(T), which grow
        // like (b/T)^order, cancel, so rounding scales with them.
        const double scale = 1 + std::abs(sigma(o, t, T, kB)) + std::abs(sigma(o, T, T, kB));
        EXPECT_NEAR(c.alpha + c.beta + c.gamma, 1.0, 1e-14 * scale);
        // Convex property of [MEOAS18] (Section 2.1.2): inside the triangle v(0), v(T), xi(T).
        EXPECT_GE(c.alpha, -1e-12) << "order " << int(o) << " T " << T << " t " << t;
        EXPECT_GE(c.beta, -1e-12);
        EXPECT_GE(c.gamma, 0.0);
      }
    }
  }
}

TEST(Trajectory, ComCoefficientsSumToOne) {
  for (PolynomialOrder o : kOrders) {
    for (double T : {0.01, 0.3, 0.9, 2.4}) {
      for (int i = 0; i <= 40; ++i) {
        const double t = T * i / 40.0;
        const ComCoefficients c = com_coefficients(o, t, T, kB);
        const double scale =
            1 + std::abs(rho(o, t, T, kB)) + std::abs(rho(o, 0, T, kB)) + std::abs(sigma(o, T, T, kB));
        EXPECT_NEAR(c.alpha + c.beta + c.gamma + c.delta, 1.0, 1e-14 * scale);
      }
    }
  }
}

TEST(Trajectory, DcmClosedFormSolvesTheDcmDynamics) {
  // xi_dot = (xi - v) / b (2.6) along the closed form, for arbitrary waypoints.
  const double v0 = 0.3, v1 = -0.2, xiT = 0.7;
  for (PolynomialOrder o : kOrders) {
    const double T = 0.9;
    auto xi = [&](double t) {
      const DcmCoefficients c = dcm_coefficients(o, t, T, kB);
      return c.alpha * v0 + c.beta * v1 + c.gamma * xiT;
    };
    auto v = [&](double t) { return (1 - vrp_weight(o, t, T)) * v0 + vrp_weight(o, t, T) * v1; };
    for (double t : {0.05, 0.3, 0.45, 0.8}) {
      const double h = 1e-5;
      const double rate = (xi(t + h) - xi(t - h)) / (2 * h);
      EXPECT_NEAR(rate, (xi(t) - v(t)) / kB, 1e-7) << "order " << int(o) << " t " << t;
    }
    EXPECT_NEAR(xi(T), xiT, 1e-14);  // the end waypoint is reached
  }
}

TEST(Trajectory, ComClosedFormSolvesTheComDynamics) {
  // x_dot = -(x - xi) / b (2.2), starting at x(0).
  const double v0 = 0.1, v1 = 0.25, xiT = 0.4, x0 = -0.05;
  for (PolynomialOrder o : kOrders) {
    const double T = 0.6;
    auto xi = [&](double t) {
      const DcmCoefficients c = dcm_coefficients(o, t, T, kB);
      return c.alpha * v0 + c.beta * v1 + c.gamma * xiT;
    };
    auto x = [&](double t) {
      const ComCoefficients c = com_coefficients(o, t, T, kB);
      return c.alpha * v0 + c.beta * v1 + c.gamma * xiT + c.delta * x0;
    };
    EXPECT_NEAR(x(0.0), x0, 1e-14);
    for (double t : {0.05, 0.2, 0.45, 0.55}) {
      const double h = 1e-5;
      const double rate = (x(t + h) - x(t - h)) / (2 * h);
      EXPECT_NEAR(rate, -(x(t) - xi(t)) / kB, 1e-7) << "order " << int(o) << " t " << t;
    }
  }
}

TEST(Trajectory, FirstOrderStartCoefficientsAreThoseOfEquation321) {
  for (double T : {0.005, 0.01, 0.3, 1.2, 2.4}) {
    const double r = kB / T, e = std::exp(-T / kB);
    const DcmCoefficients c = dcm_coefficients(PolynomialOrder::kLinear, 0.0, T, kB);
    EXPECT_NEAR(c.alpha, 1 - r + r * e, 1e-13);
    EXPECT_NEAR(c.beta, r - (1 + r) * e, 1e-13);
    EXPECT_NEAR(c.gamma, e, 1e-15);
  }
}

}  // namespace
}  // namespace oilc

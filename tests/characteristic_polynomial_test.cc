// The four-term characteristic polynomial: first verified against det(lambda I - M) of the
// numerically built step map, then its roots (the O(n) route) against the dense eigensolver.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/characteristic_polynomial.h"
#include "analysis/lifted_model.h"
#include "analysis/spectrum.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::constant_spec;
using testing_support::matched_distance;

TEST(CharacteristicPolynomial, EqualsTheDeterminantOfTheNumericStepMap) {
  // p(lambda) = det(lambda I - M) at points away from the roots, for several sizes and gains.
  for (int n : {1, 2, 3, 8, 20}) {
    for (auto [kf, kl] : {std::pair{1.0, 0.5}, {0.8, 1.0}, {0.3, -0.4}}) {
      const LiftedSpec s = constant_spec(n, 0.6, kf, kl);
      const Eigen::MatrixXd M = step_map(s, 0);
      const FourTermPolynomial p = characteristic_polynomial(waypoint_interval(s.T, s.b, s.kxi), n, kf, kl);
      for (Complex z : {Complex(0.3, 0.2), Complex(-0.7, 0.1), Complex(1.1, -0.4)}) {
        const Eigen::MatrixXcd L = z * Eigen::MatrixXcd::Identity(n + 1, n + 1) - M.cast<Complex>();
        const Complex det = L.partialPivLu().determinant();
        EXPECT_LT(std::abs(det - p(z)), 1e-10 * std::max(1.0, std::abs(det))) << "n " << n;
      }
    }
  }
}

TEST(CharacteristicPolynomial, RootsPowerToTheDenseEigenvaluesOfA) {
  for (int n : {1, 2, 240}) {
    for (double t_iter : {0.2, 0.6, 1.2, 2.4}) {
      for (auto [kf, kl] : {std::pair{1.0, 0.1}, {0.8, 1.0}, {1.0, 1.9}, {0.5, 0.5}, {1.0, -0.5}}) {
        const LiftedSpec s = constant_spec(n, t_iter, kf, kl);
        const std::vector<Complex> dense = dense_eigenvalues(iteration_matrix(s));
        const PolynomialSpectrum poly =
            polynomial_spectrum(characteristic_polynomial(waypoint_interval(s.T, s.b, s.kxi), n, kf, kl));
        const double rho_dense = spectral_radius(dense), rho_poly = spectral_radius(poly.eigenvalues);
        EXPECT_NEAR(rho_poly, rho_dense, 1e-10)
            << "n " << n << " T_iter " << t_iter << " kf " << kf << " kl " << kl;
        // The whole spectrum, not only its radius (kf = kl gives a defective n-fold zero,
        // which a dense solver resolves only to eps^(1/n): compare radii there).
        if (kf != kl) {
          EXPECT_LT(matched_distance(dense, poly.eigenvalues), 1e-8) << n << " " << t_iter;
        }
      }
    }
  }
}

TEST(CharacteristicPolynomial, RandomConfigurationsAgreeWithTheDenseRoute) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> gain(-1.5, 2.5), duration(0.05, 3.0);
  std::uniform_int_distribution<int> size(49, 120);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = size(rng);
    const double kf = gain(rng), kl = gain(rng), t_iter = duration(rng);
    const LiftedSpec s = constant_spec(n, t_iter, kf, kl);
    const double rho_dense = spectral_radius(dense_eigenvalues(iteration_matrix(s)));
    const double rho_poly =
        polynomial_spectral_radius(characteristic_polynomial(waypoint_interval(s.T, s.b, s.kxi), n, kf, kl));
    EXPECT_NEAR(rho_poly, rho_dense, 1e-9 * std::max(1.0, rho_dense))
        << "n " << n << " T_iter " << t_iter << " kf " << kf << " kl " << kl;
  }
}

TEST(CharacteristicPolynomial, HardCaseWhereTheSpecialRootMeetsTheCircle) {
  // |k_f - k_l| = e^{-k_xi T_iter}: the circle of radius |c|^{1/n} passes through E, the
  // regime where Newton from the K = 0 roots is weakest.
  const int n = 240;
  const double t_iter = 2.4;
  const double c = std::exp(-4.0 * t_iter);
  const LiftedSpec s = constant_spec(n, t_iter, 1.0, 1.0 - c);
  const double rho_dense = spectral_radius(dense_eigenvalues(iteration_matrix(s)));
  const PolynomialSpectrum poly =
      polynomial_spectrum(characteristic_polynomial(waypoint_interval(s.T, s.b, s.kxi), n, 1.0, 1.0 - c));
  EXPECT_NEAR(spectral_radius(poly.eigenvalues), rho_dense, 1e-10);
  EXPECT_LT(poly.max_backward_error, 1e-11);
}

TEST(CharacteristicPolynomial, IsotropicRotationGivesThePlanarSpectrum) {
  const int n = 10;
  const double turn = 0.35;
  PlanarLiftedSpec pl;
  pl.n = n;
  pl.T = 0.05;
  pl.turn_angle = turn;
  pl.kf = {0.9};
  pl.kl_sagittal = pl.kl_lateral = {0.7};
  const std::vector<Complex> dense = dense_eigenvalues(planar_iteration_matrix(pl));
  const WaypointInterval w = waypoint_interval(pl.T, pl.b, pl.kxi);
  std::vector<Complex> poly =
      polynomial_spectrum(characteristic_polynomial(w, n, 0.9, 0.7, turn)).eigenvalues;
  const std::vector<Complex> other =
      polynomial_spectrum(characteristic_polynomial(w, n, 0.9, 0.7, -turn)).eigenvalues;
  poly.insert(poly.end(), other.begin(), other.end());
  EXPECT_LT(matched_distance(dense, poly), 1e-9);
}

TEST(CharacteristicPolynomial, ScalesToVeryManyWaypoints) {
  // n = 100000 (T_iter = 2.4 s at dt_ILC = 24 us): no dense matrix could hold this.
  const int n = 100000;
  const WaypointInterval w = waypoint_interval(2.4 / n, 0.3112, 4.0);
  const PolynomialSpectrum p = polynomial_spectrum(characteristic_polynomial(w, n, 0.8, 1.0));
  ASSERT_EQ(p.eigenvalues.size(), static_cast<size_t>(n + 1));
  EXPECT_LT(p.max_backward_error, 1e-11);
  // (The sum of the roots, E + K by Vieta, is one of the route's own acceptance checks, so a
  // test of it cannot fail.) A second evaluation instead: a Newton step on p in long double,
  // written from the definition, moves no root of the largest moduli or a sample of the rest.
  const FourTermPolynomial q = characteristic_polynomial(w, n, 0.8, 1.0);
  using LC = std::complex<long double>;
  auto newton_step = [&](Complex r) {
    const LC l(r.real(), r.imag()), E(q.E), c(q.c.real(), q.c.imag()), K(q.K.real(), q.K.imag());
    const LC ln = std::pow(l, n), dln = static_cast<long double>(n) * ln / l;
    const LC value = (l - E) * (ln - c) - K * ln;
    const LC slope = (ln - c) + (l - E) * dln - K * dln;
    return std::abs(value / slope);
  };
  std::vector<Complex> roots = p.roots;
  std::sort(roots.begin(), roots.end(), [](Complex a, Complex b) { return std::abs(a) > std::abs(b); });
  for (size_t i = 0; i < roots.size(); i += (i < 8 ? 1 : 997)) {
    EXPECT_LT(newton_step(roots[i]), 1e-12L * std::abs(roots[i])) << i;
  }
  // For long iterations the eigenvalues approach k_f - k_l ((3.37), whatever n is).
  EXPECT_NEAR(spectral_radius(p.eigenvalues), 0.2, 5e-3);
}

}  // namespace
}  // namespace oilc

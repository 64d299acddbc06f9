// The numeric lifted-system builder against independent routes: the thesis's closed form for
// one waypoint, the structure A = M^n, mode independence of the homogeneous part, the limits
// (3.37)-(3.38), the planar model against two one-axis models.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "analysis/lifted_model.h"
#include "analysis/spectrum.h"
#include "tests/test_support.h"
#include "model/errors.h"

namespace oilc {
namespace {

using testing_support::constant_spec;
using testing_support::matched_distance;



TEST(LiftedModel, OneWaypointBuilderReproducesTheClosedFormOf327And333) {
  for (double T : {0.01, 0.05, 0.2, 0.6, 1.2, 2.4}) {
    for (double kf : {0.1, 0.5, 0.8, 1.0}) {
      for (double kl : {-0.5, 0.1, 0.5, 1.0, 1.9}) {
        const Eigen::MatrixXd A = iteration_matrix(constant_spec(1, T, kf, kl));
        const Eigen::Matrix2d C = one_waypoint_matrix_closed_form(T, 0.3112, 4.0, kf, kl);
        EXPECT_LT((A - C).cwiseAbs().maxCoeff(), 1e-12) << "T " << T << " kf " << kf << " kl " << kl;
      }
    }
  }
}

TEST(LiftedModel, MeasuredAndCommandedModesShareTheHomogeneousMatrix) {
  for (int n : {1, 2, 7, 40}) {
    LiftedSpec s = constant_spec(n, 2.4, 0.8, 1.2);
    s.mode = ErrorSignal::kMeasured;
    const Eigen::MatrixXd Am = iteration_matrix(s);
    s.mode = ErrorSignal::kCommanded;
    const Eigen::MatrixXd Ac = iteration_matrix(s);
    EXPECT_EQ((Am - Ac).cwiseAbs().maxCoeff(), 0.0);  // (3.44) = (3.34), (3.62) = (3.61)
    // ... while the affine parts differ: only measurement learning sees d directly.
    s.mode = ErrorSignal::kMeasured;
    const Eigen::VectorXd cm = iteration_affine_map(s, 0.01).c;
    s.mode = ErrorSignal::kCommanded;
    const Eigen::VectorXd cc = iteration_affine_map(s, 0.01).c;
    EXPECT_GT((cm - cc).norm(), 1e-4);
  }
}

TEST(LiftedModel, IterationMatrixIsTheNthPowerOfTheStepMap) {
  for (int n : {1, 2, 5, 24}) {
    const LiftedSpec s = constant_spec(n, 1.8, 0.9, 0.7);
    const Eigen::MatrixXd M = step_map(s, 0);
    Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n + 1, n + 1);
    for (int k = 0; k < n; ++k) P = M * P;
    const Eigen::MatrixXd A = iteration_matrix(s);
    EXPECT_LT((A - P).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, A.cwiseAbs().maxCoeff()));
    // and so eig(A) = eig(M)^n
    std::vector<Complex> em = dense_eigenvalues(M);
    for (auto& z : em) z = std::pow(z, n);
    EXPECT_LT(matched_distance(dense_eigenvalues(A), em), 1e-9);
  }
}

TEST(LiftedModel, StepMapIsAShiftRegisterWithTwoDenseRows) {
  const int n = 6;
  const Eigen::MatrixXd M = step_map(constant_spec(n, 2.4, 1.0, 0.5), 0);
  // Rows 1..n-1 of the next state copy u_1..u_{n-1}: M(m, m+1) = 1, nothing else.
  for (int m = 1; m < n; ++m) {
    for (int j = 0; j <= n; ++j) EXPECT_EQ(M(m, j), j == m + 1 ? 1.0 : 0.0) << m << "," << j;
  }
  EXPECT_GT(M.row(0).cwiseAbs().minCoeff(), 0.0);  // x_{k+1}: dense
  EXPECT_GT(M.row(n).cwiseAbs().sum(), 0.0);        // u_{k+n}: dense
}

TEST(LiftedModel, LongIterationsSendNEigenvaluesToKfMinusKlAndOneToZero) {
  // (3.37)-(3.38): e^{-k_xi T_iter} -> 0.
  for (int n : {1, 2, 12}) {
    const double kf = 0.9, kl = 0.4;
    std::vector<Complex> ev = dense_eigenvalues(iteration_matrix(constant_spec(n, 12.0, kf, kl)));
    sort_by_modulus(ev);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(std::abs(ev[i] - (kf - kl)), 0.0, 1e-6) << n;
    EXPECT_LT(std::abs(ev[n]), 1e-6);
  }
}

TEST(LiftedModel, SpectrumDoesNotDependOnWhereTheIterationStarts) {
  // Varying gains: A is a product of different step maps; a cyclic shift of the gain pattern
  // permutes the product cyclically, which leaves the spectrum unchanged.
  const int n = 12;
  LiftedSpec s = constant_spec(n, 2.4, 1.0, 0.8);
  s.gains.clear();
  for (int j = 0; j < n; ++j) s.gains.push_back({j % 4 == 3 ? 0.5 : 1.0, 0.8 + 0.02 * j});
  const std::vector<Complex> e0 = dense_eigenvalues(iteration_matrix(s));
  std::rotate(s.gains.begin(), s.gains.begin() + 5, s.gains.end());
  EXPECT_LT(matched_distance(e0, dense_eigenvalues(iteration_matrix(s))), 1e-9);
}

TEST(LiftedModel, PlanarModelWithoutTurningIsTwoIndependentAxes) {
  const int n = 8;
  PlanarLiftedSpec p;
  p.n = n;
  p.T = 2.4 / n;
  p.kf = {0.9};
  p.kl_sagittal = {1.0};
  p.kl_lateral = {0.5};
  std::vector<Complex> both = dense_eigenvalues(planar_iteration_matrix(p));
  std::vector<Complex> sag = dense_eigenvalues(iteration_matrix(constant_spec(n, 2.4, 0.9, 1.0)));
  const std::vector<Complex> lat = dense_eigenvalues(iteration_matrix(constant_spec(n, 2.4, 0.9, 0.5)));
  sag.insert(sag.end(), lat.begin(), lat.end());
  EXPECT_LT(matched_distance(both, sag), 1e-9);
}

TEST(LiftedModel, RotationChangesTheSpectrumUnlessTheIterationIsLong) {
  // Section 3.2.1 argues |lambda(R_Delta)| = 1 leaves stability untouched. For isotropic gains
  // the moduli of A's eigenvalues with R_Delta differ from those without it once
  // e^{-k_xi T} is not negligible; for long waypoint intervals the effect vanishes.
  auto radius = [](double T, double turn) {
    PlanarLiftedSpec p;
    p.n = 1;
    p.T = T;
    p.turn_angle = turn;
    p.kf = {1.0};
    p.kl_sagittal = {0.5};
    p.kl_lateral = {0.5};
    return spectral_radius(dense_eigenvalues(planar_iteration_matrix(p)));
  };
  const double turn = 10.0 * M_PI / 180.0;  // Table A.2
  EXPECT_GT(std::abs(radius(0.1, turn) - radius(0.1, 0.0)), 1e-3);
  EXPECT_LT(std::abs(radius(2.4, turn) - radius(2.4, 0.0)), 1e-4);
}

TEST(LiftedModel, PrintedTerminalChangesTheSpectrum) {
  LiftedSpec s = constant_spec(4, 0.4, 1.0, 0.8);
  const double analysis = spectral_radius(dense_eigenvalues(iteration_matrix(s)));
  s.terminal = TerminalAnchor::kPrinted;
  const double printed = spectral_radius(dense_eigenvalues(iteration_matrix(s)));
  EXPECT_GT(std::abs(analysis - printed), 1e-4);
  s.n = 1;
  s.T = 0.4;
  EXPECT_THROW(iteration_matrix(s), InputError);  // needs n >= 2
}

TEST(LiftedModel, RefusesBadInputByName) {
  LiftedSpec s = constant_spec(4, 2.4, 1.0, 1.0);
  s.T = 0.0;
  EXPECT_THROW(iteration_matrix(s), InputError);
  s = constant_spec(4, 2.4, std::nan(""), 1.0);
  EXPECT_THROW(iteration_matrix(s), InputError);
  s = constant_spec(4, 2.4, 1.0, 1.0);
  s.gains = {{1.0, 1.0}, {1.0, 1.0}};  // neither 1 nor n entries
  EXPECT_THROW(iteration_matrix(s), InputError);
}

TEST(LiftedModel, DenseRouteRefusesMatricesItCannotHold) {
  try {
    require_dense_route_fits(100001);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos);
  }
  EXPECT_NO_THROW(require_dense_route_fits(241));
}

}  // namespace
}  // namespace oilc

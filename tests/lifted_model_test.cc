// The numeric lifted-system builder against independent routes: the thesis's closed form for
// one waypoint, the structure A = M^n, mode independence of the homogeneous part, the limits
// (3.37)-(3.38), the planar model against two one-axis models.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "analysis/characteristic_polynomial.h"
#include "analysis/lifted_model.h"
#include "analysis/spectrum.h"
#include "model/errors.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::constant_spec;
using testing_support::matched_distance;

// The step equations of lifted_model.h written out as scalar recurrences (no matrices): the
// state (x, u_0..u_{n-1}) through `steps` waypoints starting at waypoint `first`, d = 0. The
// weights: w.weight(m) (the unrolled (2.8) recursion) for the analysis terminal, or the given
// before/after lists.
Eigen::VectorXd by_hand(const LiftedSpec& s, const Eigen::VectorXd& s0, int steps, int first = 0,
                        const ReferenceWeights* printed = nullptr) {
  const int n = s.n;
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  auto before = [&](int m) { return printed ? printed->before[static_cast<size_t>(m)] : w.weight(m); };
  auto after = [&](int m) { return printed ? printed->after[static_cast<size_t>(m)] : w.weight(m); };
  std::vector<double> U(static_cast<size_t>(n + steps));
  for (int m = 0; m < n; ++m) U[static_cast<size_t>(m)] = s0(1 + m);
  double x = s0(0);
  for (int k = 0; k < steps; ++k) {
    const WaypointGains g = s.gains.size() == 1 ? s.gains[0] : s.gains[static_cast<size_t>((first + k) % n)];
    double r = 0.0, rstar = 0.0, rnext = 0.0;
    for (int m = 0; m < n; ++m) r += before(m) * U[static_cast<size_t>(k + m)];
    const double c = U[static_cast<size_t>(k)] + w.zeta * (x - r);     // (3.22)
    const double u_new = g.kf * U[static_cast<size_t>(k)] - g.kl * c;  // (3.23)
    U[static_cast<size_t>(k + n)] = u_new;
    for (int m = 0; m < n; ++m) rstar += after(m) * U[static_cast<size_t>(k + m)];
    rstar += after(n) * u_new;  // (3.29)
    for (int m = 0; m < n; ++m) rnext += before(m) * U[static_cast<size_t>(k + 1 + m)];
    x = rnext + w.E * (x - rstar);  // (3.32)
  }
  Eigen::VectorXd out(n + 1);
  out(0) = x;
  for (int m = 0; m < n; ++m) out(1 + m) = U[static_cast<size_t>(steps + m)];
  return out;
}

// The matrix of by_hand, column by column.
Eigen::MatrixXd matrix_by_hand(const LiftedSpec& s, int steps, int first = 0,
                               const ReferenceWeights* printed = nullptr) {
  Eigen::MatrixXd A(s.n + 1, s.n + 1);
  for (int j = 0; j <= s.n; ++j)
    A.col(j) = by_hand(s, Eigen::VectorXd::Unit(s.n + 1, j), steps, first, printed);
  return A;
}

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
    // ... while the affine parts differ: only measurement learning sees d directly, as an
    // extra -k_l d in u_{k+n} (3.25), which enters x_{k+1} through r_{k+1} (w_{n-1}) and
    // r*_k (-E w_n). So c_m - c_c = sum_j M^{n-1-j} g with g = -k_l d (w_{n-1} - E w_n, 0.., 1).
    const double d = 0.01;
    s.mode = ErrorSignal::kMeasured;
    const Eigen::VectorXd cm = iteration_affine_map(s, d).c;
    s.mode = ErrorSignal::kCommanded;
    const Eigen::VectorXd cc = iteration_affine_map(s, d).c;
    const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n + 1);
    g(0) = -1.2 * d * (w.weight(n - 1) - w.E * w.weight(n));
    g(n) = -1.2 * d;
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(n + 1);
    for (int j = 0; j < n; ++j) expected = by_hand(s, expected, 1) + g;  // M e + g, M by hand
    EXPECT_LT((cm - cc - expected).cwiseAbs().maxCoeff(), 1e-12) << n;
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
    // Both sides above share the step map; the scalar recurrences are a second route.
    const Eigen::MatrixXd H = matrix_by_hand(s, n);
    EXPECT_LT((A - H).cwiseAbs().maxCoeff(), 1e-11 * std::max(1.0, A.cwiseAbs().maxCoeff())) << n;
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
  // Rows 0 (x_{k+1}) and n (u_{k+n}): the step equations written out by hand.
  const Eigen::MatrixXd H = matrix_by_hand(constant_spec(n, 2.4, 1.0, 0.5), 1);
  EXPECT_LT((M.row(0) - H.row(0)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((M.row(n) - H.row(n)).cwiseAbs().maxCoeff(), 1e-14);
  // u_{k+n} = k_f u_k - k_l (u_k + zeta (x - sum w_m u_{k+m})), coefficient by coefficient.
  const WaypointInterval w = waypoint_interval(2.4 / n, 0.3112, 4.0);
  EXPECT_NEAR(M(n, 0), -0.5 * w.zeta, 1e-14);
  EXPECT_NEAR(M(n, 1), 1.0 - 0.5 + 0.5 * w.zeta * w.weight(0), 1e-14);
  for (int m = 1; m < n; ++m) EXPECT_NEAR(M(n, 1 + m), 0.5 * w.zeta * w.weight(m), 1e-14) << m;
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
  // Waypoint j must use gains[j]: the recurrences by hand with that indexing (a cyclic shift
  // of the pattern, below, could not see an index off by one).
  const Eigen::MatrixXd A = iteration_matrix(s);
  EXPECT_LT((A - matrix_by_hand(s, n)).cwiseAbs().maxCoeff(), 1e-11 * std::max(1.0, A.cwiseAbs().maxCoeff()));
  // The step map of waypoint 3 alone (k_f = 0.5 there).
  EXPECT_LT((step_map(s, 3) - matrix_by_hand(s, 1, 3)).cwiseAbs().maxCoeff(), 1e-13);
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
  // The value itself by the second route: the four-term polynomials with c, K times e^{+-i theta}.
  const WaypointInterval w = waypoint_interval(0.1, 0.3112, 4.0);
  const double poly = std::max(polynomial_spectral_radius(characteristic_polynomial(w, 1, 1.0, 0.5, turn)),
                               polynomial_spectral_radius(characteristic_polynomial(w, 1, 1.0, 0.5, -turn)));
  EXPECT_NEAR(radius(0.1, turn), poly, 1e-12);
  EXPECT_NEAR(radius(0.1, 0.0), polynomial_spectral_radius(characteristic_polynomial(w, 1, 1.0, 0.5)), 1e-12);
  EXPECT_LT(std::abs(radius(2.4, turn) - radius(2.4, 0.0)), 1e-4);
}

TEST(LiftedModel, PrintedTerminalChangesTheSpectrum) {
  LiftedSpec s = constant_spec(4, 0.4, 1.0, 0.8);
  const double analysis = spectral_radius(dense_eigenvalues(iteration_matrix(s)));
  s.terminal = TerminalAnchor::kPrinted;
  const double printed = spectral_radius(dense_eigenvalues(iteration_matrix(s)));
  EXPECT_GT(std::abs(analysis - printed), 1e-4);
  // The printed matrix by the recurrences with the printed weights (docs/model.md).
  const ReferenceWeights rw = reference_weights(waypoint_interval(s.T, s.b, s.kxi), s.n, s.terminal);
  EXPECT_LT((iteration_matrix(s) - matrix_by_hand(s, s.n, 0, &rw)).cwiseAbs().maxCoeff(), 1e-12);
  // The weights from the recursion xi_k = alpha v_k + beta v_{k+1} + gamma xi_{k+1} (2.8) with
  // the DCM at the newest entry V(last) held at its original value: the newest deviation enters
  // only through beta gamma^{last-1} (last = n-1 before learning, n after), the rest as w_m.
  const WaypointInterval wi = waypoint_interval(s.T, s.b, s.kxi);
  EXPECT_NEAR(rw.before[3], wi.beta * std::pow(wi.gamma, 2), 1e-15);
  EXPECT_NEAR(rw.after[4], wi.beta * std::pow(wi.gamma, 3), 1e-15);
  for (int m = 0; m < 3; ++m) EXPECT_NEAR(rw.before[m], wi.weight(m), 1e-15);
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(rw.after[m], wi.weight(m), 1e-15);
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
  } catch (const ResourceLimitError& e) {
    EXPECT_EQ(e.parameter(), "waypoints");
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos);
  }
  EXPECT_NO_THROW(require_dense_route_fits(241));
}

}  // namespace
}  // namespace oilc

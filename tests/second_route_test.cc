// Results against a second route that shares nothing with the first: the k_f branch of the
// exact boundary against a dense scan, the locus's parameter mapping against models built by
// hand, ||A||_2 and the transient peak against an SVD of another kind and explicit powers.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "analysis/lifted_model.h"
#include "analysis/spectrum.h"
#include "analysis/spectrum_routes.h"
#include "sweeps/boundary.h"
#include "sweeps/locus.h"

namespace oilc {
namespace {

double dense_rho(const IterationModel& m) {
  return spectral_radius(dense_eigenvalues(build_iteration_matrix(m)));
}

TEST(SecondRoute, ForgettingFactorBoundaryOfTheThetaRouteMatchesADenseScan) {
  for (double kl : {0.3, 0.8, 1.4}) {
    const IterationModel m = constant_gain_model(24, 2.4, 0.9, kl);
    const StabilityIntervals theta = stability_intervals(m, FreeGain::kForgettingFactor, -1.5, 2.5);
    ASSERT_EQ(theta.route, "theta");
    // The dense route by hand: sample rho over k_f, bisect every sign change of rho - 1.
    std::vector<double> ends;
    auto f = [&](double kf) {
      IterationModel x = m;
      x.kf_ss = x.kf_ds = kf;
      return dense_rho(x) - 1.0;
    };
    const int N = 400;
    double g0 = -1.5, f0 = f(g0);
    for (int j = 1; j <= N; ++j) {
      const double g1 = -1.5 + 4.0 * j / N, f1 = f(g1);
      if ((f0 < 0) != (f1 < 0)) ends.push_back(bisect_sign_change(f, g0, g1, 1e-11));
      g0 = g1;
      f0 = f1;
    }
    std::vector<double> theta_ends;
    for (const GainInterval& iv : theta.intervals) {
      if (!iv.lo_open) theta_ends.push_back(iv.lo);
      if (!iv.hi_open) theta_ends.push_back(iv.hi);
    }
    ASSERT_FALSE(ends.empty()) << kl;
    ASSERT_EQ(theta_ends.size(), ends.size()) << kl;
    for (size_t i = 0; i < ends.size(); ++i) EXPECT_NEAR(theta_ends[i], ends[i], 1e-8) << kl;
  }
}

TEST(SecondRoute, LocusOverKfAndTIterIsTheModelAtThatValue) {
  for (LocusParameter over : {LocusParameter::kForgettingFactor, LocusParameter::kIterationDuration,
                              LocusParameter::kLearningGain}) {
    LocusSpec spec;
    spec.base = constant_gain_model(12, 2.4, 0.9, 0.6);
    spec.base.kf_ds = 0.7;  // varying k_f: the DS value must move with the SS value
    spec.over = over;
    spec.from = over == LocusParameter::kIterationDuration ? 0.6 : 0.2;
    spec.to = over == LocusParameter::kIterationDuration ? 3.0 : 1.4;
    spec.steps = 7;
    spec.method = SpectrumMethod::kDense;
    const LocusResult r = compute_locus(spec);
    ASSERT_EQ(r.parameters.size(), 7u);
    for (size_t k = 0; k < r.parameters.size(); ++k) {
      const double v = r.parameters[k];
      IterationModel hand = constant_gain_model(12, 2.4, 0.9, 0.6);
      hand.kf_ds = 0.7;
      if (over == LocusParameter::kForgettingFactor) {
        hand.kf_ss = v;
        hand.kf_ds = v - 0.2;
      } else if (over == LocusParameter::kIterationDuration) {
        hand.t_iter = v;
      } else {
        hand.kl_lateral = hand.kl_sagittal = v;
      }
      double largest = 0.0;
      for (const auto& branch : r.branches) largest = std::max(largest, std::abs(branch[k]));
      EXPECT_NEAR(largest, dense_rho(hand), 1e-9) << locus_parameter_name(over) << " " << v;
      EXPECT_NEAR(std::abs(r.branches[static_cast<size_t>(r.max_branch[k])][k]), largest, 1e-12);
    }
  }
}

TEST(SecondRoute, LocusOverKfKeepsConstantGainsOnThePolynomialRoute) {
  // k_f = 0.3 - 0.1 + ... : the DS value must be the SS value itself, not a rounded neighbour
  // (which would make the gains "varying" and the polynomial route refuse).
  LocusSpec spec;
  spec.base = constant_gain_model(30, 2.4, 0.3, 0.5);
  spec.over = LocusParameter::kForgettingFactor;
  spec.from = 0.1;
  spec.to = 1.7;
  spec.steps = 17;
  spec.method = SpectrumMethod::kPolynomial;
  const LocusResult r = compute_locus(spec);
  for (size_t k = 0; k < r.parameters.size(); ++k) {
    double largest = 0.0;
    for (const auto& branch : r.branches) largest = std::max(largest, std::abs(branch[k]));
    EXPECT_NEAR(largest, dense_rho(constant_gain_model(30, 2.4, r.parameters[k], 0.5)), 1e-9);
  }
}

TEST(SecondRoute, VaryingForgettingFactorGoesToTheSupportPhaseItNames) {
  // k_f in SS and DS differ: the model's matrix against a LiftedSpec with per-waypoint gains
  // assigned by hand from the step plan's SS/DS pattern (n = 15: no waypoint on a phase change).
  IterationModel m = constant_gain_model(15, 2.4, 0.95, 0.6);
  m.kf_ds = 0.4;
  const std::vector<bool> ss = single_support_pattern(15, 2.4, 0.25);
  const long in_ss = std::count(ss.begin(), ss.end(), true);
  // 0.9 s SS and 0.3 s DS per step at 0.16 s per waypoint: 11 or 12 of 15 in SS.
  EXPECT_GE(in_ss, 11);
  EXPECT_LE(in_ss, 12);
  LiftedSpec hand;
  hand.n = 15;
  hand.T = 2.4 / 15;
  hand.gains.clear();
  for (bool s_phase : ss) hand.gains.push_back({s_phase ? 0.95 : 0.4, 0.6});
  EXPECT_LT((build_iteration_matrix(m) - iteration_matrix(hand)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(spectral_radius_of(m), spectral_radius(dense_eigenvalues(iteration_matrix(hand))), 1e-12);
}

Eigen::MatrixXd some_iteration_matrix(double kf, double kl) {
  LiftedSpec s;
  s.n = 10;
  s.T = 0.24;
  s.gains = {{kf, kl}};
  return iteration_matrix(s);
}

TEST(SecondRoute, Norm2IsTheLargestSingularValueByJacobiAndByPowerIteration) {
  for (auto [kf, kl] : {std::pair{0.9, 0.5}, std::pair{1.0, 1.6}, std::pair{0.4, -0.3}}) {
    const Eigen::MatrixXd A = some_iteration_matrix(kf, kl);
    const double jacobi = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
    // Power iteration on A^T A: sqrt of its largest eigenvalue.
    const Eigen::MatrixXd G = A.transpose() * A;
    Eigen::VectorXd v = Eigen::VectorXd::Ones(A.cols());
    double lambda = 0.0;
    for (int it = 0; it < 5000; ++it) {
      const Eigen::VectorXd w = G * v;
      lambda = v.dot(w) / v.dot(v);
      v = w.normalized();
    }
    EXPECT_NEAR(norm2(A), jacobi, 1e-12 * jacobi);
    EXPECT_NEAR(norm2(A), std::sqrt(lambda), 1e-9 * jacobi);
    EXPECT_GE(norm2(A), A.cwiseAbs().maxCoeff() * (1 - 1e-15));  // ||A||_2 >= max |a_ij|
  }
}

TEST(SecondRoute, TransientPeakIsTheLargestNormOfTheExplicitPowers) {
  const Eigen::MatrixXd A = some_iteration_matrix(0.9, 0.5);
  ASSERT_LT(spectral_radius(dense_eigenvalues(A)), 1.0);
  const TransientPeak t = transient_peak(A, 300);
  double best = 1.0;
  int at = 0;
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int k = 1; k <= t.searched; ++k) {
    P = P * A;  // A^k from the other side
    const double nk = Eigen::JacobiSVD<Eigen::MatrixXd>(P).singularValues()(0);
    if (nk > best) {
      best = nk;
      at = k;
    }
  }
  EXPECT_NEAR(t.peak, best, 1e-10 * best);
  EXPECT_EQ(t.at, at);
  // A nilpotent shear: ||A^0|| = 1, ||A|| = sqrt(a^2 + ...) exactly, then 0: the peak is at k = 1.
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(2, 2);
  N(0, 1) = 3.0;
  const TransientPeak tn = transient_peak(N, 10);
  EXPECT_DOUBLE_EQ(tn.peak, 3.0);
  EXPECT_EQ(tn.at, 1);
  EXPECT_TRUE(tn.complete);
  // A scaled rotation: ||A^k|| = r^k, so the peak is 1 at k = 0.
  const double r = 0.8, c = std::cos(0.3), s = std::sin(0.3);
  Eigen::MatrixXd R(2, 2);
  R << r * c, -r * s, r * s, r * c;
  const TransientPeak tr = transient_peak(R, 100);
  EXPECT_DOUBLE_EQ(tr.peak, 1.0);
  EXPECT_EQ(tr.at, 0);
}

}  // namespace
}  // namespace oilc

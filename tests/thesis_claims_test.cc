// The observations the thesis draws from Figures 3.4, 3.5 and 3.7, tested as claims. Where the
// toolkit's numbers disagree, the test asserts what the numbers say; docs/thesis-claims.md
// reports the disagreement with figures (regenerate with `oilc claims`).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/iteration_model.h"
#include "sweeps/boundary.h"
#include "sweeps/locus.h"

namespace oilc {
namespace {

double rho(int n, double t_iter, double kf, double kl) {
  return spectral_radius_of(constant_gain_model(n, t_iter, kf, kl));
}

const double kGains[] = {0.1, 0.5, 1.0};

TEST(ThesisClaims, Figure34_UnstableOnlyForKf1BelowT02_FailsForKf05Kl1) {
  // Claim (i): one |lambda| > 1 for k_f = 1 and T < 0.2 s, and only there.
  for (double kl : kGains) {
    EXPECT_GT(rho(1, 0.05, 1.0, kl), 1.0) << "k_l " << kl;  // k_f = 1 is unstable for short T
    for (int i = 20; i <= 240; ++i) EXPECT_LT(rho(1, 0.01 * i, 1.0, kl), 1.0);
  }
  // The numbers disagree with "only k_f = 1": k_f = 0.5, k_l = 1 is unstable at T = 0.02 s.
  EXPECT_GT(rho(1, 0.02, 0.5, 1.0), 1.0);
  // Every other combination is stable over the whole range.
  for (double kf : {0.1, 0.5}) {
    for (double kl : kGains) {
      if (kf == 0.5 && kl == 1.0) continue;
      for (int i = 1; i <= 240; ++i) EXPECT_LT(rho(1, 0.01 * i, kf, kl), 1.0) << kf << " " << kl;
    }
  }
}

TEST(ThesisClaims, Figure34_ConvergedByT12OnlyToAboutOnePercent) {
  // Claim (ii): both |lambda| have converged to |k_f - k_l| and 0 for T >= 1.2 s. At 1.2 s the
  // spectral radius still differs from |k_f - k_l| by up to ~1.3e-2 (k_f = k_l = 1), and the
  // difference shrinks like e^{-k_xi T}.
  double worst_12 = 0.0, worst_24 = 0.0;
  for (double kf : kGains) {
    for (double kl : kGains) {
      worst_12 = std::max(worst_12, std::abs(rho(1, 1.2, kf, kl) - std::abs(kf - kl)));
      worst_24 = std::max(worst_24, std::abs(rho(1, 2.4, kf, kl) - std::abs(kf - kl)));
    }
  }
  EXPECT_GT(worst_12, 5e-3);
  EXPECT_LT(worst_12, 2e-2);
  EXPECT_LT(worst_24, 1e-3);
}

TEST(ThesisClaims, Figure34_StableBetween02And12) {
  // Claim (iii): for 0.2 s <= T < 1.2 s all |lambda| < 1 when |k_f - k_l| < 1. Holds on the grid.
  for (double kf : kGains) {
    for (double kl : kGains) {
      for (int i = 20; i < 120; ++i) EXPECT_LT(rho(1, 0.01 * i, kf, kl), 1.0);
    }
  }
}

TEST(ThesisClaims, Figure35_TwoWaypointsStableAboveTIter02) {
  // Claim: for T_iter > 0.2 s all three |lambda| < 1. Holds; k_f = 1 is unstable only up to
  // T_iter = 0.14 s, k_f = 0.5 with k_l = 1 up to 0.04 s.
  for (double kf : kGains) {
    for (double kl : kGains) {
      for (int i = 21; i <= 240; ++i) EXPECT_LT(rho(2, 0.01 * i, kf, kl), 1.0) << kf << " " << kl;
    }
  }
  EXPECT_GT(rho(2, 0.14, 1.0, 0.5), 1.0);
  EXPECT_LT(rho(2, 0.15, 1.0, 0.5), 1.0);
  EXPECT_GT(rho(2, 0.04, 0.5, 1.0), 1.0);
}

TEST(ThesisClaims, Figure37_240WaypointsStableAboveTIter02AndNearPoint2ByTIter12) {
  // k_f = 0.8, k_l = 1: all |lambda| < 1 for T_iter > 0.2 s (holds), and "the blue curves
  // converge to |k_f - k_l| = 0.2 for T_iter >= 1.2 s": at 1.2 s the largest is 0.2059, 3 %
  // above; at 2.4 s 0.20016.
  for (int i = 21; i <= 240; ++i) EXPECT_LT(rho(240, 0.01 * i, 0.8, 1.0), 1.0);
  const double at12 = rho(240, 1.2, 0.8, 1.0), at24 = rho(240, 2.4, 0.8, 1.0);
  EXPECT_GT(at12 - 0.2, 5e-3);
  EXPECT_LT(at12 - 0.2, 1e-2);
  EXPECT_LT(at24 - 0.2, 3e-4);
  EXPECT_GT(at24, 0.2);  // approached from above, never reached
}

TEST(ThesisClaims, Section321_ShortIterationsDestabiliseKf1ForAnyWaypointCount) {
  // The instability below T_iter ~ 0.1-0.2 s for k_f = 1 is not an artefact of n = 1.
  for (int n : {1, 2, 240}) EXPECT_GT(rho(n, 0.05, 1.0, 0.5), 1.0) << n;
}

IterationModel gains(int n, double t_iter, double kf) { return constant_gain_model(n, t_iter, kf, 1.0); }

GainInterval stable_kl(int n, double t_iter, double kf) {
  const StabilityIntervals s = stability_intervals(gains(n, t_iter, kf), FreeGain::kLearningGain, -3, 4);
  EXPECT_EQ(s.intervals.size(), 1u);
  return s.intervals.front();
}

TEST(ThesisClaims, Figures36And38_CrossingAtKl2HoldsForTwoWaypointsNotFor240) {
  // k_f = 1, T_iter = 2.4 s: "the locus crosses the circle at k_l = 0 and k_l = 2", and "the loci
  // of Figure 3.6 and 3.8 are exactly the same". Two waypoints cross at 2.0000016; 240 waypoints
  // leave the circle already at k_l = 1.99858.
  const GainInterval two = stable_kl(2, 2.4, 1.0), many = stable_kl(240, 2.4, 1.0);
  EXPECT_NEAR(two.lo, 0.0, 1e-9);
  EXPECT_NEAR(many.lo, 0.0, 1e-9);
  EXPECT_NEAR(two.hi, 2.0, 1e-5);
  EXPECT_LT(many.hi, 2.0 - 1e-3);
  EXPECT_GT(many.hi, 2.0 - 2e-3);
  // The maximum-eigenvalue loci themselves differ visibly near the upper crossing.
  LocusSpec s;
  s.base = gains(2, 2.4, 1.0);
  s.from = 1.99;
  s.to = 2.01;
  s.steps = 21;
  const LocusResult a = compute_locus(s);
  s.base = gains(240, 2.4, 1.0);
  const LocusResult b = compute_locus(s);
  double worst = 0.0;
  for (int k = 0; k < s.steps; ++k) {
    worst = std::max(worst, std::abs(std::abs(a.branches[a.max_branch[k]][k]) - std::abs(b.branches[b.max_branch[k]][k])));
  }
  EXPECT_GT(worst, 1e-3);
}

TEST(ThesisClaims, Section323_RuleIsNotExactAtTIter12ForAnyN) {
  // "|k_f - k_l| < 1 suffices for T_iter >= 1.2 s, whatever n". With 240 waypoints the rule accepts
  // k_l up to 2 for k_f = 1, but rho >= 1 from k_l = 1.949 on (T_iter = 1.2 s); the wrongly
  // accepted stretch shrinks with T_iter but is still 1.4e-3 at 2.4 s.
  const double at12 = stable_kl(240, 1.2, 1.0).hi, at18 = stable_kl(240, 1.8, 1.0).hi,
               at24 = stable_kl(240, 2.4, 1.0).hi;
  EXPECT_LT(at12, 1.96);
  EXPECT_GT(at12, 1.94);
  EXPECT_LT(at12, at18);
  EXPECT_LT(at18, at24);
  EXPECT_LT(at24, 2.0);
  // Two waypoints err the other way at the lower end: for k_f = 0.5 the rule accepts
  // k_l in (-0.5, -0.4949) at T_iter = 1.2 s although the system is unstable there.
  EXPECT_GT(stable_kl(2, 1.2, 0.5).lo, -0.5 + 1e-3);
  // One waypoint: the true region is slightly larger than the rule's at both ends.
  const GainInterval one = stable_kl(1, 1.2, 0.5);
  EXPECT_LT(one.lo, -0.5);
  EXPECT_GT(one.hi, 1.5);
}

TEST(ThesisClaims, Section411_VaryingForgettingFactorConvergesForKlBelow15) {
  // "the framework should converge for 0 < k_l < 1.5 when 0.5 <= k_f <= 1": with k_f = 1 in SS
  // and 0.5 in DS (240 waypoints, T_iter = 2.4 s) the stable k_l interval is (0, 1.49975).
  IterationModel m = gains(240, 2.4, 1.0);
  m.kf_ds = 0.5;
  // Dense spectra (no polynomial for varying gains): a coarse scan, ends to 1e-6.
  const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, -0.5, 2.5, 1e-6, 30);
  ASSERT_EQ(s.intervals.size(), 1u);
  EXPECT_NEAR(s.intervals[0].lo, 0.0, 1e-6);
  EXPECT_GT(s.intervals[0].hi, 1.499);
  EXPECT_LT(s.intervals[0].hi, 1.5);
}

}  // namespace
}  // namespace oilc

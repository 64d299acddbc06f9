// The observations the thesis draws from Figures 3.4, 3.5 and 3.7, tested as claims, in two
// ways. First the claims table itself (reports/claims.h, what `oilc claims` and
// docs/thesis-claims.md show): every verdict follows from its measured values and criterion, and
// moving a value across its bound changes the verdict. Then independent re-derivations of the
// numbers the table's verdicts rest on, by other calls than the table's (a second route).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <set>
#include <stdexcept>

#include "analysis/arnoldi.h"
#include "analysis/lifted_model.h"
#include "analysis/spectrum_routes.h"
#include "reports/claims.h"
#include "reports/robustness_report.h"
#include "sweeps/boundary.h"
#include "sweeps/locus.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

using Cond = Condition::Test;

// A value on the side of `c` where it holds, and one just across its bound.
double satisfying(const Condition& c) {
  const double step = std::max(1e-3 * std::abs(c.bound), 1e-15);
  switch (c.test) {
    case Cond::kBelow:
      return c.bound - step;
    case Cond::kAtMost:
      return c.bound;
    case Cond::kAbove:
      return c.bound + step;
    case Cond::kAtLeast:
      return c.bound;
    case Cond::kMagnitudeBelow:
      return c.target + 0.5 * c.bound;
    case Cond::kYes:
      return 1.0;
  }
  return 0.0;
}
double violating(const Condition& c) {
  const double step = std::max(1e-3 * std::abs(c.bound), 1e-15);
  switch (c.test) {
    case Cond::kBelow:
      return c.bound;
    case Cond::kAtMost:
      return c.bound + step;
    case Cond::kAbove:
      return c.bound;
    case Cond::kAtLeast:
      return c.bound - step;
    case Cond::kMagnitudeBelow:
      return c.target - c.bound - step;
    case Cond::kYes:
      return 0.0;
  }
  return 0.0;
}

void set_value(std::vector<Measurement>& values, const std::string& key, double v) {
  for (Measurement& m : values) {
    if (m.key == key) m.value = v;
  }
}

TEST(ClaimsCriterion, FirstRuleWhoseConditionsAllHoldDecides) {
  const std::vector<Measurement> values = {{"x", "x", 0.5}, {"y", "y", 3.0}};
  const Criterion c = {{{"holds", {{"x", Cond::kBelow, 0.1}}},
                        {"approximately", {{"x", Cond::kBelow, 1.0}, {"y", Cond::kAtLeast, 3.0}}}},
                       "fails"};
  EXPECT_EQ(judge(c, values), "approximately");
  EXPECT_EQ(judge(c, {{"x", "x", 0.05}, {"y", "y", -1.0}}), "holds");
  EXPECT_EQ(judge(c, {{"x", "x", 0.5}, {"y", "y", 2.9}}), "fails");
  EXPECT_EQ(judge(c, {{"x", "x", 1.0}, {"y", "y", 3.0}}), "fails");  // bounds are strict where stated
  EXPECT_EQ(describe(c, values), "holds if x < 0.1; approximately if x < 1 and y >= 3; fails otherwise");
  // |x - 2| < 0.5, and a yes/no value.
  EXPECT_TRUE(condition_holds({"x", Cond::kMagnitudeBelow, 0.5, 2.0}, {{"x", "x", 1.6}}));
  EXPECT_FALSE(condition_holds({"x", Cond::kMagnitudeBelow, 0.5, 2.0}, {{"x", "x", 1.5}}));
  EXPECT_TRUE(condition_holds({"x", Cond::kYes, 0.0}, {{"x", "x", 1.0}}));
  EXPECT_FALSE(condition_holds({"x", Cond::kYes, 0.0}, {{"x", "x", 0.0}}));
  // A criterion naming a value the claim did not measure is an error, not a verdict.
  EXPECT_THROW(judge(c, {{"x", "x", 0.5}}), std::invalid_argument);
}

TEST(ClaimsTable, EveryVerdictFollowsFromItsValuesAndMovesWithThem) {
  const std::vector<Claim> claims = evaluate_claims();
  ASSERT_EQ(claims.size(), claims_table().size());
  std::set<std::string> ids;
  for (size_t i = 0; i < claims.size(); ++i) {
    const Claim& c = claims[i];
    SCOPED_TRACE(c.id);
    EXPECT_EQ(c.id, claims_table()[i].id);
    EXPECT_TRUE(ids.insert(c.id).second) << "duplicate id";
    for (const std::string* text : {&c.source, &c.statement, &c.measured, &c.command})
      EXPECT_FALSE(text->empty());
    ASSERT_FALSE(c.values.empty());
    for (const Measurement& m : c.values) EXPECT_TRUE(std::isfinite(m.value)) << m.key;
    ASSERT_FALSE(c.criterion.rules.empty());
    // The verdict and the words are those of the criterion applied to the measured values.
    EXPECT_EQ(c.verdict, judge(c.criterion, c.values));
    EXPECT_EQ(c.criterion_text, describe(c.criterion, c.values));
    // Every possible verdict differs from the fallback, so that each rule decides something.
    for (const Rule& r : c.criterion.rules) EXPECT_NE(r.verdict, c.criterion.otherwise);

    // The first rule's verdict follows when its conditions hold, and another verdict as soon
    // as one of them is moved across its bound.
    const Rule& first = c.criterion.rules.front();
    std::vector<Measurement> v = c.values;
    for (const Condition& k : first.all) set_value(v, k.key, satisfying(k));
    EXPECT_EQ(judge(c.criterion, v), first.verdict);
    for (const Condition& k : first.all) {
      std::vector<Measurement> w = v;
      set_value(w, k.key, violating(k));
      EXPECT_NE(judge(c.criterion, w), first.verdict) << k.key;
    }
    // The measured values themselves: moving one of them across a bound of the criterion, or
    // the values a rule tests all onto its side, changes the verdict (it is not fixed whatever
    // the numbers).
    bool moves = false;
    for (const Rule& r : c.criterion.rules) {
      std::vector<Measurement> all = c.values;
      for (const Condition& k : r.all) {
        std::vector<Measurement> w = c.values;
        set_value(w, k.key, condition_holds(k, c.values) ? violating(k) : satisfying(k));
        moves = moves || judge(c.criterion, w) != c.verdict;
        set_value(all, k.key, satisfying(k));
      }
      moves = moves || judge(c.criterion, all) != c.verdict;
    }
    EXPECT_TRUE(moves);
  }
}

const ClaimEntry& entry(const std::string& id) {
  for (const ClaimEntry& e : claims_table()) {
    if (e.id == id) return e;
  }
  throw std::invalid_argument("no claim " + id);
}

double value_of(const Claim& c, const std::string& key) {
  for (const Measurement& m : c.values) {
    if (m.key == key) return m.value;
  }
  throw std::invalid_argument(c.id + " has no value " + key);
}

double rho(int n, double t_iter, double kf, double kl) {
  return spectral_radius_of(constant_gain_model(n, t_iter, kf, kl));
}

// Second routes for the numbers the claims rest on, sharing no code with the polynomial route and
// the theta route of the boundaries: the dense eigenvalues of the matrix built from the step
// equations, the thesis's printed one-waypoint matrix (3.27)/(3.33), and the matrix-free Arnoldi
// operator.
double dense_rho(const IterationModel& m) { return spectral_radius_of(m, SpectrumMethod::kDense); }

double closed_form_rho(double t_iter, double kf, double kl) {
  const IterationModel m = constant_gain_model(1, t_iter, kf, kl);
  const Eigen::Matrix2d A = one_waypoint_matrix_closed_form(t_iter, m.b, m.kxi, kf, kl);
  return A.eigenvalues().cwiseAbs().maxCoeff();
}

// The k_l in [lo, hi] where rho(k_l) - 1 changes sign (one crossing in the bracket), by the
// Illinois variant of regula falsi to 1e-12; `rho_of` computes rho for a k_l.
template <class Rho>
double crossing(Rho rho_of, double lo, double hi) {
  double flo = rho_of(lo) - 1.0, fhi = rho_of(hi) - 1.0;
  EXPECT_NE(flo < 0.0, fhi < 0.0) << "no sign change in [" << lo << ", " << hi << "]";
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double x = (lo * fhi - hi * flo) / (fhi - flo), fx = rho_of(x) - 1.0;
    if ((fx < 0.0) == (flo < 0.0)) {
      lo = x;
      flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = x;
      fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
    if (fx == 0.0) return x;
  }
  return 0.5 * (lo + hi);
}

double dense_kl_crossing(int n, double t_iter, double kf, double lo, double hi) {
  return crossing([&](double kl) { return dense_rho(constant_gain_model(n, t_iter, kf, kl)); }, lo, hi);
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
  // The same distances by the thesis's printed one-waypoint matrix (3.27)/(3.33).
  double closed_12 = 0.0, closed_24 = 0.0;
  for (double kf : kGains) {
    for (double kl : kGains) {
      closed_12 = std::max(closed_12, std::abs(closed_form_rho(1.2, kf, kl) - std::abs(kf - kl)));
      closed_24 = std::max(closed_24, std::abs(closed_form_rho(2.4, kf, kl) - std::abs(kf - kl)));
    }
  }
  EXPECT_NEAR(worst_12, closed_12, 1e-10);
  EXPECT_NEAR(worst_24, closed_24, 1e-10);
  // "Converged" is not exact at 1.2 s (the distance is far above rounding) and shrinks like
  // e^{-k_xi T}: by 2.4 s by at least the factor e^{-k_xi 1.2 s} / 10.
  EXPECT_GT(closed_12, 1e-3);
  EXPECT_LT(closed_24, 10.0 * std::exp(-4.0 * 1.2) * closed_12);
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
  // The numbers against the dense eigenvalues of the built matrix (no polynomial).
  const double dense12 = dense_rho(constant_gain_model(240, 1.2, 0.8, 1.0));
  const double dense24 = dense_rho(constant_gain_model(240, 2.4, 0.8, 1.0));
  EXPECT_NEAR(at12, dense12, 1e-10);
  EXPECT_NEAR(at24, dense24, 1e-10);
  // Above 0.2 by far more than rounding at 1.2 s, approached from above at 2.4 s, the distance
  // shrinking with the coupling e^{-k_xi T} of neighbouring iterations (by at least e^{-4 * 1.2}).
  EXPECT_GT(dense12 - 0.2, 1e-3);
  EXPECT_GT(dense24, 0.2);
  EXPECT_LT(dense24 - 0.2, 10.0 * std::exp(-4.0 * 1.2) * (dense12 - 0.2));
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
  EXPECT_NEAR(two.hi, 2.0, 1e-5);  // the thesis's value
  // 240 waypoints: the end of the theta route against the crossing of the dense rho, which is
  // far below the thesis's 2 (the stretch the rule wrongly accepts is 1.4e-3 wide).
  const double dense_end = dense_kl_crossing(240, 2.4, 1.0, 1.99, 2.0);
  EXPECT_NEAR(many.hi, dense_end, 1e-8);
  EXPECT_GT(2.0 - dense_end, 1e-3);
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
    worst = std::max(
        worst, std::abs(std::abs(a.branches[a.max_branch[k]][k]) - std::abs(b.branches[b.max_branch[k]][k])));
  }
  EXPECT_GT(worst, 1e-3);
}

TEST(ThesisClaims, Section323_RuleIsNotExactAtTIter12ForAnyN) {
  // "|k_f - k_l| < 1 suffices for T_iter >= 1.2 s, whatever n". With 240 waypoints the rule accepts
  // k_l up to 2 for k_f = 1, but rho >= 1 from k_l = 1.949 on (T_iter = 1.2 s); the wrongly
  // accepted stretch shrinks with T_iter but is still 1.4e-3 at 2.4 s.
  const double at12 = stable_kl(240, 1.2, 1.0).hi, at18 = stable_kl(240, 1.8, 1.0).hi,
               at24 = stable_kl(240, 2.4, 1.0).hi;
  // The ends against the dense route's crossings (Illinois regula falsi on dense rho - 1).
  const double dense12 = dense_kl_crossing(240, 1.2, 1.0, 1.9, 2.0);
  EXPECT_NEAR(at12, dense12, 1e-8);
  EXPECT_GT(2.0 - dense12, 1e-2);  // the rule accepts a stretch of 0.05 that diverges
  EXPECT_LT(at12, at18);
  EXPECT_LT(at18, at24);
  EXPECT_LT(at24, 2.0);
  // Two waypoints err the other way at the lower end: for k_f = 0.5 the rule accepts
  // k_l in (-0.5, -0.4949) at T_iter = 1.2 s although the system is unstable there.
  const double two_lo = stable_kl(2, 1.2, 0.5).lo;
  EXPECT_NEAR(two_lo, dense_kl_crossing(2, 1.2, 0.5, -0.6, -0.45), 1e-9);
  EXPECT_GT(two_lo, -0.5 + 1e-3);
  // One waypoint: the true region is slightly larger than the rule's at both ends, by the printed
  // closed form as well.
  const GainInterval one = stable_kl(1, 1.2, 0.5);
  EXPECT_NEAR(one.lo, crossing([](double kl) { return closed_form_rho(1.2, 0.5, kl); }, -0.6, -0.5), 1e-9);
  EXPECT_NEAR(one.hi, crossing([](double kl) { return closed_form_rho(1.2, 0.5, kl); }, 1.5, 1.6), 1e-9);
  EXPECT_LT(one.lo, -0.5);
  EXPECT_GT(one.hi, 1.5);
}

TEST(ThesisClaims, Section411_VaryingForgettingFactorConvergesForKlBelow15) {
  OILC_RELEASE_ONLY("a scan of dense spectra over k_l");
  // "the framework should converge for 0 < k_l < 1.5 when 0.5 <= k_f <= 1": with k_f = 1 in SS
  // and 0.5 in DS (240 waypoints, T_iter = 2.4 s) the stable k_l interval is (0, 1.49975).
  IterationModel m = gains(240, 2.4, 1.0);
  m.kf_ds = 0.5;
  // Dense spectra (no polynomial for varying gains): a coarse scan, ends to 1e-6.
  const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, -0.5, 2.5, 1e-6, 30);
  ASSERT_EQ(s.intervals.size(), 1u);
  EXPECT_NEAR(s.intervals[0].lo, 0.0, 1e-6);
  // The end against the matrix-free Arnoldi route (shares nothing with the dense builder), and
  // below the thesis's 1.5.
  const double arnoldi_end = crossing(
      [&](double kl) {
        IterationModel x = m;
        x.kl_lateral = x.kl_sagittal = kl;
        return arnoldi_spectrum(x).spectral_radius;
      },
      1.495, 1.505);
  EXPECT_NEAR(s.intervals[0].hi, arnoldi_end, 2e-6);
  EXPECT_LT(s.intervals[0].hi, 1.5);
}

TEST(ThesisClaims, TheTablesLocusNumbersAreTheBoundarySearchesOfThisFile) {
  // The table's Figure 3.6 / 3.8 values against this file's own boundary searches (other
  // starting gains and range), and the verdicts against what those numbers mean.
  const Claim f36 = entry("fig3.6").evaluate(), f38 = entry("fig3.8").evaluate();
  const GainInterval two = stable_kl(2, 2.4, 1.0), many = stable_kl(240, 2.4, 1.0);
  EXPECT_NEAR(value_of(f36, "upper_crossing"), two.hi, 1e-8);
  EXPECT_NEAR(value_of(f36, "lower_crossing"), two.lo, 1e-8);
  EXPECT_NEAR(value_of(f38, "upper_crossing_240"), many.hi, 1e-8);
  EXPECT_EQ(f36.verdict, std::abs(two.hi - 2.0) < 1e-4 && std::abs(two.lo) < 1e-4 ? "holds" : "fails");
  EXPECT_EQ(f38.verdict, std::abs(two.hi - many.hi) < 1e-6 ? "holds" : "fails");
  const Claim rule = entry("rule-any-n").evaluate();
  EXPECT_NEAR(value_of(rule, "upper_end_240_1.2"), stable_kl(240, 1.2, 1.0).hi, 1e-8);
  // The rule accepts k_l up to 2 for k_f = 1; the unstable stretch is at least 2 - that end.
  EXPECT_GE(value_of(rule, "widest_unstable_stretch"), 2.0 - stable_kl(240, 1.2, 1.0).hi - 1e-8);
  EXPECT_EQ(rule.verdict, 2.0 - stable_kl(240, 1.2, 1.0).hi > 1e-6 ? "fails" : "holds");
}

TEST(ThesisClaims, TheTablesSpectralNumbersAreThisFilesSpectra) {
  const Claim f37 = entry("fig3.7").evaluate();
  EXPECT_NEAR(value_of(f37, "deviation_1.2"), rho(240, 1.2, 0.8, 1.0) - 0.2, 1e-12);
  double worst12 = 0.0;
  for (double kf : kGains) {
    for (double kl : kGains) worst12 = std::max(worst12, std::abs(rho(1, 1.2, kf, kl) - std::abs(kf - kl)));
  }
  const Claim f34 = entry("fig3.4-ii").evaluate();
  EXPECT_NEAR(value_of(f34, "deviation_1.2"), worst12, 1e-12);
  // Converged to within a few percent but visibly not at 1.2 s (Figure34_ConvergedByT12...).
  EXPECT_EQ(f34.verdict, worst12 < 1e-3 ? "holds" : worst12 < 5e-2 ? "approximately" : "fails");
  const Claim f34i = entry("fig3.4-i").evaluate();
  EXPECT_GT(value_of(f34i, "last_unstable_t_other"), 0.0);
  EXPECT_GT(rho(1, value_of(f34i, "last_unstable_t_other"), 0.5, 1.0), 1.0);
  // "Only k_f = 1 is unstable": a second unstable grid point makes it fail.
  EXPECT_EQ(f34i.verdict, rho(1, 0.02, 0.5, 1.0) > 1.0 ? "fails" : "holds");
}

// The long-run rate of the simulated changes is a second route to rho: for the delayed walk of
// Figure 4.4 it lands on the lifted model's spectral radius of the 1 kHz loop, above 1 with
// constant k_f and below 1 with k_f = 0.5 in DS, although the stable walk's e_m first rises for
// about 160 iterations (the lifted model's offset amplification peaks there: a non-normal
// transient, not a divergence).
TEST(ThesisClaims, Figure44_TheSimulatedLongRunRateIsTheLiftedSpectralRadius) {
  const Claim c = fig44_mismatch_claim();
  auto value = [&](const std::string& key) {
    for (const Measurement& m : c.values)
      if (m.key == key) return m.value;
    throw std::runtime_error("no value " + key);
  };
  const int delay = static_cast<int>(value("delay_samples"));
  ASSERT_GE(delay, 1);
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.0);
  m.plant.sample_time = 1e-3;
  m.plant.delay_samples = delay;
  IterationModel v = m;
  v.kf_ds = 0.5;
  const double rho_constant = spectral_radius_of(m), rho_varying = spectral_radius_of(v);
  EXPECT_GT(rho_constant, 1.0);
  EXPECT_LT(rho_varying, 1.0);
  EXPECT_NEAR(value("growth_constant"), rho_constant, 2e-3);
  EXPECT_NEAR(value("growth_varying"), rho_varying, 2e-2);
  EXPECT_LT(value("growth_varying"), 1.0);
}

}  // namespace
}  // namespace oilc

// A planar stability boundary with its own sagittal learning gain (k_l,sagittal != k_l,lateral):
// the boundary over k_l,lateral holds k_l,sagittal where the model has it. Checked against a
// dense scan of models built by hand (k_l,lateral set, k_l,sagittal left alone) and bisected here,
// with a turn (the axes couple) and without one (rho is the larger of the two axes' radii).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/spectrum_routes.h"
#include "sweeps/boundary.h"

namespace oilc {
namespace {

// rho - 1 of the model with k_l,lateral = g, by the dense route.
double excess(const IterationModel& base, double g) {
  IterationModel m = base;
  m.kl_lateral = g;
  return spectral_radius_of(m, SpectrumMethod::kDense) - 1.0;
}

// The k_l,lateral values in (lo, hi) where rho crosses 1: a 250-point scan, each sign change
// bisected to 1e-11.
std::vector<double> crossings_by_hand(const IterationModel& m, double lo, double hi) {
  std::vector<double> out;
  const int points = 250;
  double a = lo, fa = excess(m, lo);
  for (int j = 1; j <= points; ++j) {
    const double b = lo + (hi - lo) * j / points, fb = excess(m, b);
    if ((fa < 0.0) != (fb < 0.0)) {
      double l = a, r = b;
      const bool left_stable = fa < 0.0;
      while (r - l > 1e-11) {
        const double mid = 0.5 * (l + r);
        ((excess(m, mid) < 0.0) == left_stable ? l : r) = mid;
      }
      out.push_back(0.5 * (l + r));
    }
    a = b;
    fa = fb;
  }
  return out;
}

IterationModel planar(double kl_sagittal, double turn_deg) {
  IterationModel m = constant_gain_model(12, 1.2, 1.0, 1.0);
  m.kl_sagittal = kl_sagittal;
  m.turn_angle = turn_deg * M_PI / 180.0;
  return m;
}

TEST(PlanarBoundary, TheSagittalGainStaysWhereTheModelHasIt) {
  for (const auto& [turn, kl_sa] : {std::pair{10.0, 0.4}, std::pair{-25.0, 1.5}}) {
    {
      const IterationModel m = planar(kl_sa, turn);
      ASSERT_TRUE(m.needs_plane());
      const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, -0.5, 3.0);
      EXPECT_EQ(s.route, "scan");
      const std::vector<double> ends = crossings_by_hand(m, -0.5, 3.0);
      ASSERT_EQ(s.intervals.size(), 1u) << "turn " << turn << " kl_sa " << kl_sa;
      ASSERT_EQ(ends.size(), 2u) << "turn " << turn << " kl_sa " << kl_sa;
      EXPECT_NEAR(s.intervals[0].lo, ends[0], 2e-9) << "turn " << turn << " kl_sa " << kl_sa;
      EXPECT_NEAR(s.intervals[0].hi, ends[1], 2e-9) << "turn " << turn << " kl_sa " << kl_sa;
      // The check can tell: with the sagittal gain following the lateral one the upper end moves.
      IterationModel both = m;
      both.kl_sagittal = both.kl_lateral;
      const StabilityIntervals equal = stability_intervals(both, FreeGain::kLearningGain, -0.5, 3.0);
      ASSERT_FALSE(equal.intervals.empty());
      EXPECT_GT(
          std::abs(equal.intervals.back().hi - ends[1]) + std::abs(equal.intervals.front().lo - ends[0]),
          1e-3)
          << "turn " << turn << " kl_sa " << kl_sa;
    }
  }
}

// Without a turn the axes decouple: rho = max(rho_sagittal, rho_lateral). A sagittal gain outside
// the stable range (k_f = 1: k_l > 2 diverges) leaves no stable k_l,lateral at all.
TEST(PlanarBoundary, AnUnstableSagittalAxisLeavesNoStableLateralGain) {
  const IterationModel m = planar(2.6, 0.0);
  ASSERT_GT(excess(m, 1.0), 0.0);
  const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, -0.5, 3.0);
  EXPECT_TRUE(s.intervals.empty()) << s.intervals.size() << " intervals, the first from "
                                   << (s.intervals.empty() ? 0.0 : s.intervals[0].lo);
  // With a stable sagittal gain the lateral axis alone sets the interval, as one axis would.
  const IterationModel stable = planar(0.7, 0.0);
  const StabilityIntervals p = stability_intervals(stable, FreeGain::kLearningGain, -0.5, 3.0);
  const StabilityIntervals one =
      stability_intervals(constant_gain_model(12, 1.2, 1.0, 1.0), FreeGain::kLearningGain, -0.5, 3.0);
  ASSERT_EQ(p.intervals.size(), 1u);
  ASSERT_EQ(one.intervals.size(), 1u);
  EXPECT_NEAR(p.intervals[0].lo, one.intervals[0].lo, 2e-9);
  EXPECT_NEAR(p.intervals[0].hi, one.intervals[0].hi, 2e-9);
}

}  // namespace
}  // namespace oilc

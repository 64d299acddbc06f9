// The warm-started mismatch root finder of the robust searches against the cold one: along a line
// of neighbouring plants, across plants of different state counts (where the cache does not fit),
// and the grid part of a worst case against cold spectra of the same grid points.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/mismatch_model.h"
#include "analysis/mismatch_polynomial.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"

namespace oilc {
namespace {

IterationModel sampled_model(double kf, double kl, ErrorSignal mode) {
  IterationModel m = constant_gain_model(240, 2.4, kf, kl);
  m.mode = mode;
  m.plant.sample_time = 0.001;
  return m;
}

TEST(WarmStart, AlongALineOfPlantsItGivesTheColdSpectralRadius) {
  for (auto mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    IterationModel m = sampled_model(1.0, 1.0, mode);
    m.plant.actuation_lag = 0.0123;
    m.plant.delay_samples = 2;
    RootCache cache;
    std::vector<Complex> previous;  // the all-roots finder itself, warm-started along the line
    for (int i = 0; i <= 6; ++i) {
      m.plant.mass_error = -0.1 + 0.05 * i;
      const double cold = spectral_radius_of(m);
      const double warm = spectral_radius_of(m, cache);
      EXPECT_NEAR(warm, cold, 1e-12 * std::max(1.0, cold)) << i;
      ASSERT_EQ(cache.roots.size(), 1u);
      // The radius-only route fills the cache only where it falls back to all roots.
      EXPECT_TRUE(cache.roots.front().empty() || cache.roots.front().size() > 240u);
      const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
      const SplitPolynomial p = mismatch_polynomial(plant_block(m.plant, w, m.mode), w, m.n, 1.0, 1.0);
      previous = previous.empty() ? mismatch_polynomial_roots(p) : mismatch_polynomial_roots(p, previous);
      EXPECT_GT(previous.size(), 240u);  // n + plant states roots (minus 1/gamma)
      double rho = 0.0;
      for (Complex l : mismatch_polynomial_roots(p)) rho = std::max(rho, std::pow(std::abs(l), m.n));
      double rho_warm = 0.0;
      for (Complex l : previous) rho_warm = std::max(rho_warm, std::pow(std::abs(l), m.n));
      EXPECT_NEAR(rho_warm, rho, 1e-12 * std::max(1.0, rho)) << i;
    }
    // A plant with more states: the cached roots do not fit, the finder starts cold.
    m.plant.delay_samples = 3;
    EXPECT_NEAR(spectral_radius_of(m, cache), spectral_radius_of(m), 1e-12);
    // and a model the polynomial does not cover empties the cache and takes the dense route
    IterationModel varying = m;
    varying.kf_ds = 0.5;
    EXPECT_EQ(spectral_radius_of(varying, cache), spectral_radius_of(varying));
    EXPECT_TRUE(cache.roots.empty());
  }
}

TEST(WarmStart, TheGridOfAWorstCaseIsTheColdGrid) {
  IterationModel m = sampled_model(1.0, 1.0, ErrorSignal::kMeasured);
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.height_error = {-0.05, 0.05};
  box.actuation_lag = {0.0, 0.02};
  box.delay_samples = {0, 3};
  RobustOptions o;
  o.refine_starts = 0;  // the grid alone
  o.grid = 4;
  const WorstCase w = worst_case(m, box, o);
  double cold = 0.0;
  for (int d = 0; d <= 3; ++d) {
    for (int il = 0; il < 4; ++il) {
      for (int ih = 0; ih < 4; ++ih) {
        for (int im = 0; im < 4; ++im) {
          IterationModel q = m;
          q.plant.delay_samples = d;
          q.plant.actuation_lag = 0.02 * il / 3.0;
          q.plant.height_error = -0.05 + 0.1 * ih / 3.0;
          q.plant.mass_error = -0.1 + (0.2 - -0.1) * im / 3.0;
          cold = std::max(cold, spectral_radius_of(q));
        }
      }
    }
  }
  EXPECT_EQ(w.grid_points, 256);
  EXPECT_NEAR(w.spectral_radius, cold, 1e-12 * cold);
}

}  // namespace
}  // namespace oilc

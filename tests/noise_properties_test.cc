// Properties of the noise statistics (analysis/noise.h) that the route comparisons of noise_test
// cannot see, because both routes share them:
// - the mean absolute value of a biased Gaussian offset (the folded normal, behind
//   expected_e_m_lateral) against quadrature of |x| under the density, a seeded sample, and a
//   Monte Carlo of the closed-loop simulator with a constant push and error-signal noise;
// - the random CoP offset acts through the CoM-height error's force scale h, as the plant realises
//   it: on a plant whose mass error cancels that scale (1 + mass_error = h) the loop is the
//   nominal one, CoP offsets included, so its statistics must be the nominal plant's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/fixed_point.h"
#include "analysis/noise.h"
#include "model/defaults.h"
#include "model/simulator.h"
#include "tests/noise_test_support.h"

namespace oilc {
namespace {

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// E|X|, X ~ N(mean, std^2), by composite Simpson on [mean - 12 std, 0] and [0, mean + 12 std]
// (the kink of |x| at 0 on an end of both pieces).
double mean_abs_by_quadrature(double mean, double std) {
  const auto density = [&](double x) {
    const double z = (x - mean) / std;
    return std::exp(-0.5 * z * z) / (std * std::sqrt(2.0 * M_PI));
  };
  const auto simpson = [&](double a, double b) {
    if (!(b > a)) return 0.0;
    const int m = 20000;
    const double h = (b - a) / m;
    double s = 0.0;
    for (int i = 0; i <= m; ++i) {
      const double x = a + i * h;
      s += (i == 0 || i == m ? 1.0 : i % 2 == 1 ? 4.0 : 2.0) * std::abs(x) * density(x);
    }
    return s * h / 3.0;
  };
  const double lo = mean - 12.0 * std, hi = mean + 12.0 * std;
  return simpson(std::min(lo, 0.0), std::min(hi, 0.0)) + simpson(std::max(lo, 0.0), std::max(hi, 0.0));
}

TEST(NoiseFoldedNormal, MeanAbsoluteValueOfABiasedOffsetAgreesWithQuadrature) {
  const std::pair<double, double> cases[] = {{0.0, 1.0},   {1.0, 1.0},   {-1.0, 1.0},   {2.5, 0.7},
                                             {-2.5, 0.7},  {0.1, 3.0},   {-3e-3, 1e-3}, {4e-4, 1e-3},
                                             {1e-3, 1e-4}, {-1e-3, 2e-4}};
  for (const auto& [mean, std] : cases) {
    EXPECT_LT(rel(folded_normal_mean(mean, std), mean_abs_by_quadrature(mean, std)), 1e-9)
        << "mean " << mean << " std " << std;
  }
  // The two limits: no bias (std sqrt(2/pi)), no spread (|mean|), and the symmetry in the mean.
  EXPECT_NEAR(folded_normal_mean(0.0, 2.0), 2.0 * std::sqrt(2.0 / M_PI), 1e-15);
  EXPECT_EQ(folded_normal_mean(-0.3, 0.0), 0.3);
  EXPECT_NEAR(folded_normal_mean(-0.7, 0.4), folded_normal_mean(0.7, 0.4), 1e-15);
}

TEST(NoiseFoldedNormal, MeanAbsoluteValueOfABiasedOffsetAgreesWithASeededSample) {
  std::mt19937_64 rng(42);
  for (const auto& [mean, std] : {std::pair{1e-3, 1.5e-3}, std::pair{-2e-3, 1e-3}}) {
    std::normal_distribution<double> normal(mean, std);
    const int count = 200000;
    double s = 0.0, s2 = 0.0;
    for (int i = 0; i < count; ++i) {
      const double a = std::abs(normal(rng));
      s += a;
      s2 += a * a;
    }
    const double m = s / count, se = std::sqrt((s2 / count - m * m) / count);
    EXPECT_NEAR(folded_normal_mean(mean, std), m, 4.0 * se) << mean;
  }
}

// expected_e_m_lateral is the mean over the waypoints of E|v_m - v_d|, each waypoint's Gaussian
// given by the per-waypoint mean and RMS the same result reports.
TEST(NoiseFoldedNormal, ExpectedLateralErrorIsTheWaypointMeanOfTheFoldedNormal) {
  // A 2 N push: a residual of about half the noise's RMS, so that both parts of e_m matter.
  IterationModel m = constant_gain_model(24, 2.4, 0.8, 0.6);
  m.kf_ds = 0.5;
  NoiseOptions o;
  o.sigma = 2e-3;
  o.disturbance = disturbance_of_force(2.0, m.b, 77.5);
  const NoiseStatistics s = noise_statistics(m, o);
  double e = 0.0;
  for (int j = 0; j < 24; ++j) {
    e += mean_abs_by_quadrature(s.mean_measured_per_waypoint[j], s.rms_measured_per_waypoint[j]) / 24;
  }
  ASSERT_GT(s.rms_measured_error, 0.5 * s.repetitive_residual);
  EXPECT_LT(rel(s.expected_e_m_lateral, e), 1e-9);
  // Both parts matter here: the result lies strictly between the residual and residual + RMS.
  EXPECT_GT(s.expected_e_m_lateral, s.repetitive_residual * 1.05);
  EXPECT_LT(s.expected_e_m_lateral, s.repetitive_residual + s.rms_measured_error);
}

// The closed-loop simulator with a constant lateral push (the bias) and error-signal noise: the
// mean over seeds of the mean |v_m - v_d| over the waypoints of the last iteration against
// expected_e_m_lateral of the same sampled loop, on the Monte Carlo walk of the noise tests
// (noise_testing::monte_carlo_walk).
TEST(NoiseFoldedNormal, ExpectedLateralErrorAgreesWithAMonteCarloOfTheSimulator) {
  // A 2 N push (residual 0.61 mm) beside a noise of RMS 1.14 mm: both parts of e_m matter.
  const double kf = 0.8, kl = 0.6, sigma = 2e-3, force = 2.0;
  constexpr int n = 12, kIterations = 12, kSeeds = 200;
  const IterationModel m = noise_testing::monte_carlo_model(kf, kl, ErrorSignal::kMeasured);
  NoiseOptions o;
  o.sigma = sigma;
  o.disturbance = disturbance_of_force(force, m.b, 77.5);
  const NoiseStatistics pred = noise_statistics(m, o);
  SimulationConfig cfg;
  cfg.gains = {kf, kf, kl, kl};
  cfg.disturbances.force = {0.0, force};
  cfg.disturbances.error_noise = sigma;
  const SimulationOptions so = noise_testing::monte_carlo_walk(cfg, kIterations);
  double sum = 0.0, sum2 = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    cfg.seed = 7000u + static_cast<unsigned>(seed);
    const SimulationResult r = simulate(cfg, so);
    ASSERT_EQ(r.waypoints_per_iteration, n);
    double e = 0.0;
    int count = 0;
    for (const WaypointRow& w : r.waypoints) {
      if (w.index / n != kIterations - 1) continue;
      e += std::abs(w.measured_before.y()) / n;
      ++count;
    }
    ASSERT_EQ(count, n);
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / kSeeds, se = std::sqrt((sum2 / kSeeds - mean * mean) / (kSeeds - 1));
  EXPECT_NEAR(mean, pred.expected_e_m_lateral, 3.0 * se)
      << "Monte Carlo " << mean << " +- " << se << ", predicted " << pred.expected_e_m_lateral;
  // The interval is narrow enough to tell the folded normal from its two parts alone.
  EXPECT_LT(3.0 * se, 0.2 * std::abs(pred.expected_e_m_lateral - pred.repetitive_residual));
}

// Where the random touchdown impulses act: at the first waypoint of every DS phase (the
// simulator's impulse starts at the touchdown). Averaged over the iteration a shift of the impulse
// by a phase changes nothing when the gains are the same at every waypoint, so this compares the
// pattern over the waypoints: the variance of u and of v_m - v_d at each waypoint instant of the
// simulator's last iteration (200 seeds, impulses only, k_f 1 in SS and 0.5 in DS) against the
// prediction per waypoint, each within 4 standard errors of its sample variance. The walk of
// noise_test's Monte Carlo (T_SS 0.2 s, T_DS 0.1 s: waypoints 4, 5 and 10, 11 in DS).
TEST(NoiseTouchdownImpulse, ThePerWaypointVarianceFollowsTheTouchdownsOfTheSimulator) {
  constexpr int n = 12, kIterations = 14, kSeeds = 200;
  const double kf_ss = 1.0, kf_ds = 0.5, kl = 0.8, impulse = 0.5;
  IterationModel m = constant_gain_model(n, 0.6, kf_ss, kl);
  m.kf_ds = kf_ds;
  m.ds_share = 1.0 / 3.0;
  m.plant.sample_time = 0.005;
  SimulationConfig cfg;
  NoiseOptions o;
  o.sigma = 0.0;
  o.touchdown_impulse_std = impulse;
  o.mass = cfg.mass;
  const NoiseStatistics pred = noise_statistics(m, o);
  cfg.gains = {kf_ss, kf_ds, kl, kl};
  cfg.disturbances.touchdown_impulse_std = impulse;
  cfg.disturbances.impulse_duration = 0.05;  // the pulse fills the touchdown waypoint's interval
  cfg.walk.single_support = 0.2;
  cfg.walk.double_support = 0.1;
  cfg.walk.iterations = kIterations + 2;  // Algorithm 1 stops learning before the plan ends
  cfg.dt_ilc = 0.05;
  cfg.dt_s = 0.005;
  SimulationOptions so;
  so.record_waypoints = true;
  so.stop_after_iterations = kIterations;
  std::vector<std::vector<double>> u(n), e(n);
  for (int seed = 0; seed < kSeeds; ++seed) {
    cfg.seed = 9000u + static_cast<unsigned>(seed);
    const SimulationResult r = simulate(cfg, so);
    ASSERT_EQ(r.waypoints_per_iteration, n);
    for (const WaypointRow& w : r.waypoints) {
      if (w.index / n != kIterations - 1) continue;
      u[w.index % n].push_back(w.learned.y());
      e[w.index % n].push_back(w.measured_before.y());
    }
  }
  double lowest = 1e300, highest = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int q = 0; q < 2; ++q) {
      const std::vector<double>& x = q == 0 ? u[j] : e[j];
      ASSERT_EQ(x.size(), static_cast<size_t>(kSeeds));
      double mean = 0.0, m2 = 0.0, m4 = 0.0;
      for (double v : x) mean += v / kSeeds;
      for (double v : x) {
        m2 += std::pow(v - mean, 2) / kSeeds;
        m4 += std::pow(v - mean, 4) / kSeeds;
      }
      const double se = std::sqrt((m4 - m2 * m2) / kSeeds);  // of the sample variance
      const double p =
          std::pow(q == 0 ? pred.rms_offset_per_waypoint[j] : pred.rms_measured_per_waypoint[j], 2);
      EXPECT_NEAR(m2, p, 4.0 * se) << (q == 0 ? "u" : "v_m - v_d") << " at waypoint " << j;
      if (q == 1) {
        lowest = std::min(lowest, p);
        highest = std::max(highest, p);
      }
    }
  }
  // The pattern is pronounced: the variance differs by a factor of more than 2 over the waypoints.
  EXPECT_GT(highest, 2.0 * lowest);
}

// h = (dz + height_error) / dz, dz = b^2 g: the realised horizontal force, the CoP's shift
// included, is h times the commanded one, and 1 + mass_error = h divides it back out. The plant
// is then the nominal one, and the CoP offset's statistics with it.
TEST(NoiseCopOffset, APlantWhoseMassErrorCancelsItsHeightScaleHasTheNominalStatistics) {
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    for (double sample_time : {0.0, 0.01}) {
      for (double height_error : {0.1, -0.15}) {
        IterationModel nominal = constant_gain_model(24, 2.4, 1.0, 0.7);
        nominal.kf_ds = 0.5;
        nominal.mode = mode;
        nominal.plant.sample_time = sample_time;
        IterationModel m = nominal;
        const double dz = m.b * m.b * defaults::kGravity;
        m.plant.height_error = height_error;
        m.plant.mass_error = height_error / dz;  // 1 + mass_error = h
        NoiseOptions o;
        o.sigma = 0.0;
        o.cop_offset_std = 5e-3;
        const NoiseStatistics a = noise_statistics(nominal, o), b = noise_statistics(m, o);
        EXPECT_GT(a.rms_measured_error, 1e-4);
        EXPECT_LT(rel(b.rms_offset, a.rms_offset), 1e-9) << height_error;
        EXPECT_LT(rel(b.rms_commanded_error, a.rms_commanded_error), 1e-9) << height_error;
        EXPECT_LT(rel(b.rms_measured_error, a.rms_measured_error), 1e-9) << height_error;
        // With only the height error the offset's effect changes (kappa = h, the CoP through h).
        IterationModel h_only = nominal;
        h_only.plant.height_error = height_error;
        EXPECT_GT(rel(noise_statistics(h_only, o).rms_offset, a.rms_offset), 1e-3);
      }
    }
  }
}

}  // namespace
}  // namespace oilc

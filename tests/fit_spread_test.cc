// The standard deviations the plant fit reports (analysis/log_fit.h) against the spread of its
// estimates over seeded logs: 60 logs of one closed-loop walk of the sampled plant the fit
// assumes, each with its own white noise on the logged CoM and DCM. The logs are made here,
// sample by sample from the model's equations (not by the fit's code): one-step predictions from
// the logged state plus the noise, so that the noise is the residual and least squares is exact.
// The reported std of each parameter must match the observed spread to the sampling error of a
// 60-seed estimate (its relative std is about 1 / sqrt(2 * 59) = 9 %): a factor 2 or sqrt(2) in
// a std, or the lag's std taken as the full width of its interval, is outside.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/log_fit.h"

namespace oilc {
namespace {

struct Truth {
  double b = 0.3112, dt = 1e-3, kappa = 0.9, lag = 0.02;
  Eigen::Vector2d d{0.004, -0.006};
  double noise = 2e-5;  // [m] on the logged x and xi
  int samples = 800;
};

// A walk-like closed loop: v_c = xi + 0.8 (xi - ref) with a reference that steps every 0.15 s
// (both axes, different patterns); the plant of log_fit.h, x_dd = (kappa l - d) / b^2 with the
// lag l_k = a l_{k-1} + (1 - a) (x_k - v_c,k), held over each sample.
DcmLog noisy_log(const Truth& t, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, t.noise);
  const double a = std::exp(-t.dt / t.lag);
  DcmLog log;
  log.source = "seeded log " + std::to_string(seed);
  log.has_com = true;
  Eigen::Vector2d x = Eigen::Vector2d::Zero(), xi = Eigen::Vector2d::Zero(), l = Eigen::Vector2d::Zero();
  for (int k = 0; k < t.samples; ++k) {
    const int step = static_cast<int>(k * t.dt / 0.15);
    const Eigen::Vector2d ref(0.05 * ((step * 7) % 5 - 2), 0.04 * ((step * 3) % 4 - 1.5));
    const Eigen::Vector2d v_c = xi + 0.8 * (xi - ref);
    LogSample s;
    s.t = k * t.dt;
    s.v_c = v_c;
    s.xi = xi;
    s.x = x;
    log.samples.push_back(s);
    const Eigen::Vector2d f = x - v_c;
    l = k == 0 ? f : Eigen::Vector2d(a * l + (1.0 - a) * f);
    const Eigen::Vector2d acc = (t.kappa * l - t.d) / (t.b * t.b);
    const Eigen::Vector2d v = (xi - x) / t.b;  // (2.1)
    const Eigen::Vector2d x_next = x + v * t.dt + 0.5 * t.dt * t.dt * acc;
    const Eigen::Vector2d v_next = v + t.dt * acc;
    const Eigen::Vector2d xi_next = x_next + t.b * v_next;
    for (int i = 0; i < 2; ++i) {
      x[i] = x_next[i] + noise(rng);
      xi[i] = xi_next[i] + noise(rng);
    }
  }
  return log;
}

struct Spread {
  double mean = 0.0, std = 0.0, reported = 0.0;  // of the estimates; the mean reported std
};

void expect_spread_matches(const Spread& s, const char* what) {
  const double ratio = s.std / s.reported;
  EXPECT_GT(ratio, 0.78) << what << ": observed std " << s.std << ", reported " << s.reported;
  EXPECT_LT(ratio, 1.28) << what << ": observed std " << s.std << ", reported " << s.reported;
}

TEST(PlantFitSpread, ReportedStandardDeviationsMatchTheSpreadOverSeededLogs) {
  const Truth truth;
  PlantFitOptions o;
  o.b = truth.b;
  o.max_delay = 2;  // the fit tries 0, 1, 2 and must find 0 (a best at the bound is refused)
  constexpr int kSeeds = 60;
  std::vector<PlantFit> fits;
  // The reported std is that of the continuous parameters at the chosen delay: the spread is taken
  // over the fits that found the true delay, which most must.
  for (int seed = 0; seed < kSeeds; ++seed) {
    const PlantFit f = fit_plant_model(noisy_log(truth, 100 + seed), o);
    if (f.delay_samples == 0) fits.push_back(f);
  }
  ASSERT_GE(fits.size(), 0.8 * kSeeds);
  const double count = static_cast<double>(fits.size());
  auto spread = [&](auto value, auto reported) {
    Spread s;
    for (const PlantFit& f : fits) s.mean += value(f) / count;
    for (const PlantFit& f : fits) {
      s.std += std::pow(value(f) - s.mean, 2) / (count - 1);
      s.reported += reported(f) / count;
    }
    s.std = std::sqrt(s.std);
    return s;
  };
  const Spread lag = spread([](const PlantFit& f) { return f.actuation_lag; },
                            [](const PlantFit& f) { return f.actuation_lag_std; });
  const Spread a = spread([](const PlantFit& f) { return f.lag_coefficient; },
                          [](const PlantFit& f) { return f.lag_coefficient_std; });
  const Spread kappa =
      spread([](const PlantFit& f) { return f.kappa; }, [](const PlantFit& f) { return f.kappa_std; });
  const Spread dy =
      spread([](const PlantFit& f) { return f.d.y(); }, [](const PlantFit& f) { return f.d_std.y(); });
  // The estimates scatter about the truth (unbiased to a fraction of their spread).
  EXPECT_NEAR(lag.mean, truth.lag, 0.5 * lag.std);
  EXPECT_NEAR(kappa.mean, truth.kappa, 0.5 * kappa.std);
  EXPECT_NEAR(dy.mean, truth.d.y(), 0.5 * dy.std);
  // A spread well inside the ranges where the reported std is a meaningful (linear) measure.
  EXPECT_LT(lag.std, 0.1 * truth.lag);
  EXPECT_GT(lag.std, 1e-6);
  expect_spread_matches(lag, "actuation_lag");
  expect_spread_matches(a, "lag_coefficient");
  expect_spread_matches(kappa, "kappa");
  expect_spread_matches(dy, "d_y");
  // The uncertainty box of the fit at 3 sigma: its lag range is about +- 3 reported std wide.
  const UncertaintyBox box = uncertainty_from_fit(fits.front(), 3.0);
  const double width = box.actuation_lag.second - box.actuation_lag.first;
  EXPECT_NEAR(width, 6.0 * fits.front().actuation_lag_std, 0.05 * width);
}

}  // namespace
}  // namespace oilc

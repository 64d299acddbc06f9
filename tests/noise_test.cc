// Stationary noise statistics of the learning loop (analysis/noise.h, docs/noise.md) under white
// noise on the error signal: the two Lyapunov routes against each other, the e^{-T_iter/b} -> 0
// asymptote, the mean against the sparse periodic fixed point, and a Monte Carlo of the
// closed-loop simulator (200 seeds). The other sources: noise_disturbance_test.cc.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/fixed_point.h"
#include "analysis/noise.h"
#include "model/errors.h"
#include "model/simulator.h"
#include "sweeps/sweep.h"
#include "tests/noise_test_support.h"

namespace oilc {
namespace {

using namespace noise_testing;

TEST(Noise, DenseAndIterativeRoutesAgree) {
  struct Case {
    double kf, kf_ds, kl, lag, mass;
    ErrorSignal mode;
  };
  const Case cases[] = {{0.8, 0.8, 1.0, 0.0, 0.0, ErrorSignal::kMeasured},
                        {1.0, 0.5, 0.6, 0.0, 0.0, ErrorSignal::kCommanded},
                        {1.0, 1.0, 0.5, 0.02, 0.1, ErrorSignal::kMeasured}};
  for (const Case& c : cases) {
    IterationModel m = model(24, 2.4, c.kf, c.kl, c.mode);
    m.kf_ds = c.kf_ds;
    m.plant.actuation_lag = c.lag;
    m.plant.mass_error = c.mass;
    NoiseOptions o;
    o.sigma = 2e-3;
    o.disturbance = 0.01;
    o.touchdown_impulse_std = c.lag > 0.0 ? 0.5 : 0.0;
    o.method = NoiseMethod::kDense;
    const NoiseStatistics d = noise_statistics(m, o);
    o.method = NoiseMethod::kIterative;
    const NoiseStatistics it = noise_statistics(m, o);
    EXPECT_LT(rel(it.rms_offset, d.rms_offset), 1e-9);
    EXPECT_LT(rel(it.rms_commanded_error, d.rms_commanded_error), 1e-9);
    EXPECT_LT(rel(it.rms_measured_error, d.rms_measured_error), 1e-9);
    EXPECT_LT(d.periodicity_residual, 1e-9);
    EXPECT_LT(it.periodicity_residual, 1e-9);
    for (int j = 0; j < 24; ++j) {
      EXPECT_LT(rel(it.rms_offset_per_waypoint[j], d.rms_offset_per_waypoint[j]), 1e-8);
    }
    // Everything stochastic scales with sigma (and the impulse std), the mean does not.
    o.sigma = 4e-3;
    o.touchdown_impulse_std *= 2.0;
    const NoiseStatistics twice = noise_statistics(m, o);
    EXPECT_LT(rel(twice.rms_offset, 2.0 * d.rms_offset), 1e-9);
    EXPECT_LT(rel(twice.repetitive_residual, d.repetitive_residual), 1e-9);
  }
}

// As e^{-T_iter/b} -> 0 every waypoint decouples: u^{i+1} = (k_f - k_l) u^i - k_l eta.
TEST(Noise, OffsetVarianceTendsToTheDecoupledLimit) {
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    for (auto [kf, kl] : {std::pair{0.8, 1.0}, std::pair{1.0, 0.5}, std::pair{1.0, 1.5}}) {
      std::vector<double> err, eps;
      for (double t_iter : {1.2, 2.4, 3.6, 4.8}) {
        NoiseOptions o;
        o.sigma = 1e-3;
        const NoiseStatistics s = noise_statistics(model(24, t_iter, kf, kl, mode), o);
        err.push_back(rel(s.rms_offset * s.rms_offset, offset_variance_asymptote(kf, kl, o.sigma)));
        eps.push_back(std::exp(-t_iter / 0.3112));
      }
      for (size_t i = 0; i < err.size(); ++i) {
        // The relative distance is of the order of the coupling e^{-T_iter/b} (times O(1)).
        EXPECT_LT(err[i], 10.0 * eps[i]) << "kf " << kf << " kl " << kl << " i " << i;
      }
      EXPECT_LT(err.back(), 1e-5);
      EXPECT_LT(err.back(), err.front());
    }
  }
}

// The mean offsets under a constant disturbance against the sparse periodic fixed point
// (UMFPACK, the nominal lifted model without CoM states): a route that shares no code.
TEST(Noise, MeanIsThePeriodicFixedPoint) {
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    IterationModel m = model(48, 2.4, 1.0, 0.7, mode);
    m.kf_ds = 0.5;
    NoiseOptions o;
    o.disturbance = disturbance_of_force(30.0, m.b, 77.5);
    const NoiseStatistics s = noise_statistics(m, o);
    const FixedPoint fp = sparse_periodic_fixed_point(lifted_spec(m), o.disturbance);
    double residual = 0.0;
    for (int j = 0; j < 48; ++j) {
      EXPECT_NEAR(s.mean_measured_per_waypoint[j], fp.per_waypoint[j].measured, 1e-10);
      EXPECT_NEAR(s.mean_commanded_per_waypoint[j], fp.per_waypoint[j].commanded, 1e-10);
      residual += std::abs(fp.per_waypoint[j].measured) / 48;
    }
    EXPECT_NEAR(s.repetitive_residual, residual, 1e-12);
  }
}

// `oilc sweep --noise-sigma`: the columns carry noise_statistics of each configuration, and 0
// with noise_stationary = 0 where the learning diverges.
TEST(Noise, SweepColumnsAreTheStationaryStatistics) {
  SweepSpec spec;
  spec.waypoints = "24";
  spec.duration = "2.4";
  spec.kf = "1";
  spec.kl = "0.5,1.5,2.5";
  spec.noise_sigma = 1e-3;
  spec.threads = 1;
  spec.progress = false;
  const std::string dir = ::testing::TempDir() + "/oilc_noise_sweep";
  std::filesystem::create_directories(dir);
  run_sweep(spec, dir + "/s.csv");
  std::ifstream in(dir + "/s.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find(",rms_offset,stochastic_rms,noise_stationary"), std::string::npos) << line;
  const double kls[] = {0.5, 1.5, 2.5};
  for (double kl : kls) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 12u);
    if (kl < 2.0) {
      NoiseOptions o;
      o.sigma = 1e-3;
      const NoiseStatistics s = noise_statistics(model(24, 2.4, 1.0, kl, ErrorSignal::kMeasured), o);
      EXPECT_NEAR(v[9], s.rms_offset, 1e-15);
      EXPECT_NEAR(v[10], s.rms_measured_error, 1e-15);
      EXPECT_EQ(v[11], 1.0);
    } else {
      EXPECT_EQ(v[9], 0.0);
      EXPECT_EQ(v[11], 0.0);
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Noise, RefusesBadInputAndDivergentLearning) {
  NoiseOptions o;
  o.sigma = -1e-3;
  EXPECT_THROW(noise_statistics(model(12, 2.4, 1.0, 1.0, ErrorSignal::kMeasured), o), InputError);
  o.sigma = 1e-3;
  EXPECT_THROW(noise_statistics(model(12, 2.4, 1.0, 2.5, ErrorSignal::kMeasured), o), NumericalError);
  EXPECT_THROW(offset_variance_asymptote(1.0, 2.0, 1e-3), InputError);
  SimulationConfig cfg;
  cfg.disturbances.error_noise = -1e-3;
  try {
    simulate(cfg);
    ADD_FAILURE() << "a negative disturbance.error_noise was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disturbance.error_noise"), std::string::npos) << e.what();
  }
}

// The closed-loop simulator with disturbance.error_noise, 200 seeds per case: the per-waypoint
// sample variances of u = v_l - v_d, v_c - v_d and v_m - v_d in the last iteration, averaged
// over the iteration, against the lifted prediction of the same sampled loop (dt_s = 5 ms), with
// plant errors in five of the eight cases so that v_m, v_c and the two modes differ, and random
// touchdown impulses (0.1 N s, a pulse over the touchdown waypoint's interval) in two.
TEST(Noise, MonteCarloOfTheSimulatorAgreesWithTheLyapunovPrediction) {
  struct Case {
    double kf, kl;
    ErrorSignal mode;
    double mass_error, lag;    // with plant errors v_m and v_c differ, and so do the two modes
    double impulse_std = 0.0;  // random touchdown impulses [N s]
  };
  const Case cases[] = {
      {1.0, 0.5, ErrorSignal::kMeasured, 0.1, 0.01},     {0.8, 1.0, ErrorSignal::kMeasured, 0.0, 0.02},
      {1.0, 1.4, ErrorSignal::kMeasured, 0.0, 0.0},      {1.0, 0.5, ErrorSignal::kCommanded, 0.1, 0.01},
      {0.8, 1.0, ErrorSignal::kCommanded, 0.0, 0.02},    {0.9, 0.3, ErrorSignal::kCommanded, 0.0, 0.0},
      {1.0, 0.5, ErrorSignal::kMeasured, 0.0, 0.0, 0.1}, {0.8, 1.0, ErrorSignal::kCommanded, 0.1, 0.0, 0.1}};
  const double sigma = 2e-3;
  for (const Case& c : cases) {
    SimulationConfig cfg;  // the walk is expect_monte_carlo_agrees's
    cfg.signal = c.mode;
    cfg.gains = {c.kf, c.kf, c.kl, c.kl};
    cfg.disturbances.error_noise = sigma;
    cfg.model_errors.mass_error = c.mass_error;
    cfg.model_errors.actuation_lag = c.lag;
    cfg.disturbances.touchdown_impulse_std = c.impulse_std;
    cfg.disturbances.impulse_duration = 0.05;  // the pulse fills the touchdown waypoint's interval (dt_ILC)
    IterationModel m = monte_carlo_model(c.kf, c.kl, c.mode);
    m.plant.mass_error = c.mass_error;
    m.plant.actuation_lag = c.lag;
    NoiseOptions o;
    o.sigma = sigma;
    o.touchdown_impulse_std = c.impulse_std;
    o.mass = cfg.mass;
    char label[128];
    std::snprintf(label, sizeof label, "kf %.1f kl %.1f mass %.1f lag %.2f impulse %.1f %s", c.kf, c.kl,
                  c.mass_error, c.lag, c.impulse_std,
                  c.mode == ErrorSignal::kMeasured ? "measured" : "commanded");
    expect_monte_carlo_agrees(cfg, noise_statistics(m, o), label, {false, false, false}, 1000u);
  }
}

}  // namespace
}  // namespace oilc

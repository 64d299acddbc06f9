// Stationary noise statistics of the learning loop (analysis/noise.h, docs/noise.md): the two
// Lyapunov routes against each other, the e^{-T_iter/b} -> 0 asymptote, the mean against the
// sparse periodic fixed point, and a Monte Carlo of the closed-loop simulator (200 seeds).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

IterationModel model(int n, double t_iter, double kf, double kl, ErrorSignal mode) {
  IterationModel m = constant_gain_model(n, t_iter, kf, kl);
  m.mode = mode;
  return m;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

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
      EXPECT_NEAR(v[10], s.stochastic_rms, 1e-15);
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

// The simulator's walk of the Monte Carlo tests as a lifted model.
IterationModel monte_carlo_model(double kf, double kl, ErrorSignal mode) {
  IterationModel m = model(12, 0.6, kf, kl, mode);
  m.ds_share = 1.0 / 3.0;
  m.plant.sample_time = 0.005;
  return m;
}

// The Monte Carlo of the simulator (200 seeds from `seed_base`; the walk of T_SS = 0.2 s,
// T_DS = 0.1 s, dt_ILC = 50 ms, dt_s = 5 ms, 14 observed iterations of 16 planned), for any
// disturbance in `cfg`, against the prediction `pred`: the
// per-seed mean squared deviation of u, v_c - v_d, v_m - v_d over the last iteration, its 95 %
// interval, and whether the prediction lies inside. `skip` leaves out quantities the sources do
// not reach (their variance is 0 and has no interval).
void expect_monte_carlo_agrees(SimulationConfig cfg, const NoiseStatistics& pred, const std::string& label,
                               const std::vector<bool>& skip = {false, false, false},
                               unsigned seed_base = 5000u) {
  // OILC_MC_SEEDS=8000 runs more seeds locally (docs/noise.md quotes such runs); the suite uses 200.
  static const int kSeeds =
      std::getenv("OILC_MC_SEEDS") ? std::max(2, std::atoi(std::getenv("OILC_MC_SEEDS"))) : 200;
  constexpr int kIterations = 14, n = 12;
  cfg.walk.single_support = 0.2;
  cfg.walk.double_support = 0.1;
  cfg.walk.iterations = kIterations + 2;  // Algorithm 1 stops learning before the plan ends
  cfg.dt_ilc = 0.05;
  cfg.dt_s = 0.005;
  SimulationOptions so;
  so.record_waypoints = true;
  so.stop_after_iterations = kIterations;
  std::vector<std::vector<std::vector<double>>> samples(3, std::vector<std::vector<double>>(kSeeds));
  for (int seed = 0; seed < kSeeds; ++seed) {
    cfg.seed = seed_base + static_cast<unsigned>(seed);
    const SimulationResult r = simulate(cfg, so);
    ASSERT_EQ(r.waypoints_per_iteration, n);
    for (const WaypointRow& w : r.waypoints) {
      if (w.index / n != kIterations - 1) continue;
      samples[0][seed].push_back(w.learned.y());
      samples[1][seed].push_back(w.commanded_before.y());
      samples[2][seed].push_back(w.measured_before.y());
    }
    ASSERT_EQ(samples[0][seed].size(), static_cast<size_t>(n));
  }
  const double predicted[3] = {pred.rms_offset, pred.rms_commanded_error, pred.rms_measured_error};
  const char* names[3] = {"u", "v_c - v_d", "v_m - v_d"};
  for (int q = 0; q < 3; ++q) {
    if (skip[static_cast<size_t>(q)]) continue;
    std::vector<double> mean(n, 0.0);
    for (int s = 0; s < kSeeds; ++s) {
      for (int j = 0; j < n; ++j) mean[j] += samples[q][s][j] / kSeeds;
    }
    std::vector<double> stat(kSeeds, 0.0);
    for (int s = 0; s < kSeeds; ++s) {
      for (int j = 0; j < n; ++j) {
        const double dev = samples[q][s][j] - mean[j];
        stat[s] += dev * dev / n * kSeeds / (kSeeds - 1.0);
      }
    }
    double avg = 0.0, var = 0.0;
    for (double v : stat) avg += v / kSeeds;
    for (double v : stat) var += (v - avg) * (v - avg) / (kSeeds - 1.0);
    const double half = 1.96 * std::sqrt(var / kSeeds);
    const double p2 = predicted[q] * predicted[q];
    std::printf("MC %-9s %s: predicted %.4e m^2, Monte Carlo %.4e +- %.2e (z = %+.2f)\n", names[q],
                label.c_str(), p2, avg, half, (p2 - avg) / (half / 1.96));
    EXPECT_GT(half, 0.0) << label;
    EXPECT_LT(half, 0.25 * p2) << names[q] << " " << label;  // the interval says something
    EXPECT_GT(p2, avg - half) << names[q] << " " << label;
    EXPECT_LT(p2, avg + half) << names[q] << " " << label;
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

namespace oilc {
namespace {

// A random CoP offset per footstep: both routes agree with the offset's state c in the step
// map, the variance is proportional to its std^2, and independent sources add.
TEST(Noise, CopOffsetRoutesAgreeScaleAndAdd) {
  struct Case {
    double kf, kf_ds, kl, mass, height;
    double sample_time;
    ErrorSignal mode;
  };
  const Case cases[] = {{1.0, 1.0, 0.5, 0.0, 0.0, 0.0, ErrorSignal::kMeasured},
                        {1.0, 0.5, 0.8, 0.1, 0.0, 0.0, ErrorSignal::kMeasured},
                        {0.8, 0.8, 1.0, 0.0, 0.05, 0.01, ErrorSignal::kCommanded},
                        {1.0, 0.5, 1.2, 0.1, 0.0, 0.01, ErrorSignal::kMeasured}};
  for (const Case& c : cases) {
    IterationModel m = model(24, 2.4, c.kf, c.kl, c.mode);
    m.kf_ds = c.kf_ds;
    m.plant.mass_error = c.mass;
    m.plant.height_error = c.height;
    m.plant.sample_time = c.sample_time;
    NoiseOptions o;
    o.sigma = 0.0;
    o.cop_offset_std = 5e-3;
    o.method = NoiseMethod::kDense;
    const NoiseStatistics d = noise_statistics(m, o);
    o.method = NoiseMethod::kIterative;
    const NoiseStatistics it = noise_statistics(m, o);
    EXPECT_GT(d.rms_offset, 1e-4);
    EXPECT_LT(rel(it.rms_offset, d.rms_offset), 1e-9);
    EXPECT_LT(rel(it.rms_commanded_error, d.rms_commanded_error), 1e-9);
    EXPECT_LT(rel(it.rms_measured_error, d.rms_measured_error), 1e-9);
    EXPECT_LT(d.periodicity_residual, 1e-9);
    for (int j = 0; j < 24; ++j) {
      EXPECT_LT(rel(it.rms_measured_per_waypoint[j], d.rms_measured_per_waypoint[j]), 1e-8);
    }
    // Variance proportional to cop_offset_std^2.
    o.method = NoiseMethod::kDense;
    o.cop_offset_std = 15e-3;
    const NoiseStatistics triple = noise_statistics(m, o);
    EXPECT_LT(rel(triple.rms_offset, 3.0 * d.rms_offset), 1e-9);
    EXPECT_LT(rel(triple.rms_measured_error, 3.0 * d.rms_measured_error), 1e-9);
    // Independent sources add in variance, per waypoint.
    NoiseOptions white;
    white.sigma = 2e-3;
    white.touchdown_impulse_std = 0.2;
    const NoiseStatistics w = noise_statistics(m, white);
    NoiseOptions both = white;
    both.cop_offset_std = 5e-3;
    const NoiseStatistics sum = noise_statistics(m, both);
    for (int j = 0; j < 24; ++j) {
      const double add =
          std::pow(w.rms_measured_per_waypoint[j], 2) + std::pow(d.rms_measured_per_waypoint[j], 2);
      EXPECT_LT(rel(std::pow(sum.rms_measured_per_waypoint[j], 2), add), 1e-9);
    }
    EXPECT_LT(rel(sum.rms_offset * sum.rms_offset, w.rms_offset * w.rms_offset + d.rms_offset * d.rms_offset),
              1e-9);
  }
  // Where a CoP shift is not a VRP disturbance the option is refused, naming the flag.
  IterationModel lag = model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured);
  lag.plant.actuation_lag = 0.01;
  NoiseOptions o;
  o.cop_offset_std = 1e-3;
  try {
    noise_statistics(lag, o);
    ADD_FAILURE() << "a CoP offset with an actuation lag was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cop-offset-std"), std::string::npos) << e.what();
  }
  o.cop_offset_std = -1e-3;
  EXPECT_THROW(noise_statistics(model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured), o), InputError);
  SimulationConfig cfg;
  cfg.disturbances.cop_offset_std = -1e-3;
  try {
    simulate(cfg);
    ADD_FAILURE() << "a negative disturbance.cop_offset_std was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disturbance.cop_offset_std"), std::string::npos) << e.what();
  }
}

// The simulator with disturbance.cop_offset_std (a fresh offset per SS phase) against the
// Lyapunov prediction with the offset's state: four gains, both error signals, one with a mass
// error and one with the error-signal noise beside it.
TEST(Noise, MonteCarloOfRandomCopOffsetsAgreesWithTheLyapunovPrediction) {
  struct Case {
    double kf, kl;
    ErrorSignal mode;
    double mass_error, sigma;
  };
  const Case cases[] = {{1.0, 0.5, ErrorSignal::kMeasured, 0.1, 0.0},
                        {0.8, 1.0, ErrorSignal::kMeasured, 0.0, 0.0},
                        {1.0, 1.4, ErrorSignal::kCommanded, 0.0, 0.0},
                        {0.9, 0.3, ErrorSignal::kCommanded, 0.1, 1e-3}};
  const double cop_std = 4e-3;
  for (const Case& c : cases) {
    SimulationConfig cfg;
    cfg.signal = c.mode;
    cfg.gains = {c.kf, c.kf, c.kl, c.kl};
    cfg.model_errors.mass_error = c.mass_error;
    cfg.disturbances.cop_offset_std = cop_std;
    cfg.disturbances.cop_offset_lateral = 0.01;  // the repetitive part moves the mean only
    cfg.disturbances.error_noise = c.sigma;
    IterationModel m = monte_carlo_model(c.kf, c.kl, c.mode);
    m.plant.mass_error = c.mass_error;
    NoiseOptions o;
    o.sigma = c.sigma;
    o.cop_offset_std = cop_std;
    char label[160];
    std::snprintf(label, sizeof label, "CoP kf %.1f kl %.1f mass %.1f sigma %.0e %s", c.kf, c.kl,
                  c.mass_error, c.sigma, c.mode == ErrorSignal::kMeasured ? "measured" : "commanded");
    expect_monte_carlo_agrees(cfg, noise_statistics(m, o), label);
  }
}

// The dcm-model measurement's white sensor noise before its low-pass filters: both routes, the
// scaling, and the limit of a filter much faster than the control period, where the learner reads
// a white noise of known std and the Lyapunov solution must be that of the error-signal noise.
TEST(Noise, SensorNoiseBeforeTheFiltersRoutesScaleAndFastFilterLimit) {
  struct Case {
    double kf, kf_ds, kl, mass, lag, cutoff;
    ErrorSignal mode;
  };
  const Case cases[] = {{0.9, 0.9, 0.5, 0.0, 0.0, 20.0, ErrorSignal::kMeasured},
                        {1.0, 0.5, 0.4, 0.1, 0.01, 10.0, ErrorSignal::kMeasured},
                        {1.0, 1.0, 0.8, 0.0, 0.0, 5.0, ErrorSignal::kCommanded}};
  for (const Case& c : cases) {
    IterationModel m = model(24, 2.4, c.kf, c.kl, c.mode);
    m.kf_ds = c.kf_ds;
    m.plant.mass_error = c.mass;
    m.plant.actuation_lag = c.lag;
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = c.cutoff;
    m.plant.sample_time = 0.005;
    NoiseOptions o;
    o.sigma = 0.0;
    o.sensor_position_std = 1e-4;
    o.sensor_velocity_std = 1e-2;
    o.method = NoiseMethod::kDense;
    const NoiseStatistics d = noise_statistics(m, o);
    o.method = NoiseMethod::kIterative;
    const NoiseStatistics it = noise_statistics(m, o);
    EXPECT_GT(d.rms_measured_error, 1e-5);
    if (c.mode == ErrorSignal::kMeasured) {
      EXPECT_GT(d.rms_offset, 1e-6);
      EXPECT_LT(rel(it.rms_offset, d.rms_offset), 1e-9);
    } else {
      EXPECT_EQ(d.rms_offset, 0.0);  // commanded learning never reads the sensor
    }
    EXPECT_LT(rel(it.rms_measured_error, d.rms_measured_error), 1e-9);
    EXPECT_LT(d.periodicity_residual, 1e-9);
    // Variances add over the two noises and scale with their std^2.
    o.method = NoiseMethod::kDense;
    o.sensor_velocity_std = 0.0;
    const NoiseStatistics pos = noise_statistics(m, o);
    o.sensor_position_std = 0.0;
    o.sensor_velocity_std = 2e-2;
    const NoiseStatistics vel2 = noise_statistics(m, o);
    const double sum = pos.rms_measured_error * pos.rms_measured_error +
                       0.25 * vel2.rms_measured_error * vel2.rms_measured_error;
    EXPECT_LT(rel(d.rms_measured_error * d.rms_measured_error, sum), 1e-9);
  }
  // Fast filters (g = 1 - e^{-2 pi 1000 Hz 5 ms} = 1 - 2e-14): the measured VRP of sample q is
  // N_q - (b / dt_s)(N_q - N_{q-1}) + the state's part, N = n_x + b n_v, so the learner reads a
  // white noise of std sqrt(((1 - b/dt_s)^2 + (b/dt_s)^2) (sx^2 + b^2 sv^2)) once per update.
  for (auto [kf, kl] : {std::pair{0.9, 0.5}, std::pair{1.0, 1.0}}) {
    IterationModel m = model(24, 2.4, kf, kl, ErrorSignal::kMeasured);
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = 1000.0;
    m.plant.sample_time = 0.005;
    NoiseOptions sensor;
    sensor.sigma = 0.0;
    sensor.sensor_position_std = 1e-4;
    sensor.sensor_velocity_std = 1e-3;
    const double r = m.b / m.plant.sample_time;
    NoiseOptions white;
    white.sigma = std::sqrt(((1.0 - r) * (1.0 - r) + r * r) *
                            (1e-8 + m.b * m.b * sensor.sensor_velocity_std * sensor.sensor_velocity_std));
    const NoiseStatistics a = noise_statistics(m, sensor), w = noise_statistics(m, white);
    EXPECT_LT(rel(a.rms_offset, w.rms_offset), 1e-9) << kl;
    EXPECT_LT(rel(a.rms_commanded_error, w.rms_commanded_error), 1e-9) << kl;
    // The recorded v_m carries the reading's noise itself, independent of the state then.
    EXPECT_LT(rel(a.rms_measured_error * a.rms_measured_error,
                  w.rms_measured_error * w.rms_measured_error + white.sigma * white.sigma),
              1e-9)
        << kl;
  }
  // Refused without the dcm-model measurement or without a sampled plant, naming the flag.
  NoiseOptions o;
  o.sensor_position_std = 1e-4;
  for (bool sampled : {false, true}) {
    IterationModel m = model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured);
    if (sampled)
      m.plant.sample_time = 0.005;  // but the ideal measurement
    else
      m.plant.measurement = MeasurementKind::kDcmModel;
    try {
      noise_statistics(m, o);
      ADD_FAILURE() << "sensor noise accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("noise-position"), std::string::npos) << e.what();
    }
  }
}

// The simulator's measurement.noise_position / noise_velocity (dcm-model, per control sample,
// before the filters) against the prediction: measured-error learning at two gains and filter
// cutoffs, and commanded-error learning (where the sensor reaches v_m only) with the
// error-signal noise beside it.
TEST(Noise, MonteCarloOfSensorNoiseThroughTheFiltersAgreesWithTheLyapunovPrediction) {
  struct Case {
    double kf, kl, cutoff, mass_error, sigma;
    ErrorSignal mode;
  };
  const Case cases[] = {{0.9, 0.5, 20.0, 0.0, 0.0, ErrorSignal::kMeasured},
                        {1.0, 1.0, 20.0, 0.1, 0.0, ErrorSignal::kMeasured},
                        {0.9, 0.5, 5.0, 0.0, 1e-3, ErrorSignal::kCommanded}};
  for (const Case& c : cases) {
    SimulationConfig cfg;
    cfg.signal = c.mode;
    cfg.gains = {c.kf, c.kf, c.kl, c.kl};
    cfg.model_errors.mass_error = c.mass_error;
    cfg.measurement.kind = MeasurementKind::kDcmModel;
    cfg.measurement.lowpass_cutoff = c.cutoff;
    cfg.measurement.noise_position = 1e-4;
    cfg.measurement.noise_velocity = 1e-2;
    cfg.disturbances.error_noise = c.sigma;
    IterationModel m = monte_carlo_model(c.kf, c.kl, c.mode);
    m.plant.mass_error = c.mass_error;
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = c.cutoff;
    NoiseOptions o;
    o.sigma = c.sigma;
    o.sensor_position_std = 1e-4;
    o.sensor_velocity_std = 1e-2;
    char label[160];
    std::snprintf(label, sizeof label, "sensor kf %.1f kl %.1f cutoff %.0f Hz mass %.1f sigma %.0e %s", c.kf,
                  c.kl, c.cutoff, c.mass_error, c.sigma,
                  c.mode == ErrorSignal::kMeasured ? "measured" : "commanded");
    expect_monte_carlo_agrees(cfg, noise_statistics(m, o), label);
  }
}

}  // namespace
}  // namespace oilc

namespace oilc {
namespace {

// The held disturbances (a touchdown pulse over one interval, the CoP offset over an SS phase) in
// continuous time against the sampled loop at fine dt_s: the sampled statistics converge to the
// continuous ones at first order in dt_s, so that the Richardson extrapolation 2 s(dt/2) - s(dt)
// of the loops at 0.5 and 0.25 ms must meet the continuous value far closer than either loop
// (measured: within 1.3e-5 relative, the loops themselves 2e-5 to 1.7e-3 away). In continuous time
// the learner reads such a disturbance through the feed-through d_d at the instant after an
// interval it acted over, not at the instant it starts (the left limit there is free of it); the
// sampled loop has no feed-through, its reading is the sample before the instant.
TEST(Noise, HeldDisturbancesAgreeBetweenContinuousAndFinelySampledLoops) {
  double worst_loop = 0.0, worst_extrapolated = 0.0;
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    for (auto [kf, kl] : {std::pair{1.0, 0.7}, std::pair{0.8, 1.2}}) {
      for (int source = 0; source < 2; ++source) {
        NoiseOptions o;
        o.sigma = 0.0;
        (source == 0 ? o.touchdown_impulse_std : o.cop_offset_std) = source == 0 ? 1.0 : 5e-3;
        IterationModel m = model(24, 2.4, kf, kl, mode);
        m.plant.mass_error = 0.1;
        const NoiseStatistics c = noise_statistics(m, o);
        m.plant.sample_time = 0.0005;
        const NoiseStatistics s = noise_statistics(m, o);
        m.plant.sample_time = 0.00025;
        const NoiseStatistics h = noise_statistics(m, o);
        const std::string what = std::string(source == 0 ? "impulse" : "CoP") + " kl " + std::to_string(kl) +
                                 (mode == ErrorSignal::kMeasured ? " measured" : " commanded");
        const double cs[3] = {c.rms_offset, c.rms_commanded_error, c.rms_measured_error};
        const double ss[3] = {s.rms_offset, s.rms_commanded_error, s.rms_measured_error};
        const double hs[3] = {h.rms_offset, h.rms_commanded_error, h.rms_measured_error};
        for (int q = 0; q < 3; ++q) {
          EXPECT_GT(cs[q], 1e-5) << what << " " << q;
          EXPECT_LT(rel(hs[q], cs[q]), 2e-3) << what << " " << q;
          EXPECT_LT(rel(2.0 * hs[q] - ss[q], cs[q]), 5e-5) << what << " " << q;
          worst_loop = std::max(worst_loop, rel(hs[q], cs[q]));
          worst_extrapolated = std::max(worst_extrapolated, rel(2.0 * hs[q] - ss[q], cs[q]));
        }
      }
    }
  }
  std::printf(
      "largest relative distance to the continuous statistics: the 0.25 ms loop %.2e, "
      "the extrapolation %.2e\n",
      worst_loop, worst_extrapolated);
}

}  // namespace
}  // namespace oilc

namespace oilc {
namespace {

// The CoP offset is a physical disturbance per footstep: its stationary RMS in metres does not
// depend on how finely the learner samples (dt_ILC 10 ms -> 5 ms) or the loop runs (dt_s 1 ms ->
// 0.5 ms), to 1 %.
TEST(Noise, CopOffsetStatisticsDoNotDependOnTheSampling) {
  OILC_RELEASE_ONLY("the noise statistics at two dt_ILC and two modes");
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    NoiseOptions o;
    o.sigma = 0.0;
    o.cop_offset_std = 5e-3;
    IterationModel a = model(240, 2.4, 1.0, 0.5, mode), b = model(480, 2.4, 1.0, 0.5, mode);
    a.kf_ds = b.kf_ds = 0.5;
    const NoiseStatistics sa = noise_statistics(a, o), sb = noise_statistics(b, o);
    EXPECT_LT(rel(sa.rms_offset, sb.rms_offset), 1e-2);
    EXPECT_LT(rel(sa.rms_commanded_error, sb.rms_commanded_error), 1e-2);
    EXPECT_LT(rel(sa.rms_measured_error, sb.rms_measured_error), 1e-2);
    IterationModel c = model(120, 2.4, 1.0, 0.5, mode), d = c;
    c.plant.sample_time = 0.001;
    d.plant.sample_time = 0.0005;
    const NoiseStatistics sc = noise_statistics(c, o), sd = noise_statistics(d, o);
    EXPECT_LT(rel(sc.rms_offset, sd.rms_offset), 1e-2);
    EXPECT_LT(rel(sc.rms_commanded_error, sd.rms_commanded_error), 1e-2);
    EXPECT_LT(rel(sc.rms_measured_error, sd.rms_measured_error), 1e-2);
  }
}

// The analysis is one axis's: a sagittal gain that differs is refused by name, not ignored.
TEST(Noise, ADifferentSagittalGainIsRefusedNotIgnored) {
  IterationModel m = model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured);
  m.kl_sagittal = 1.0;
  try {
    noise_statistics(m, NoiseOptions{});
    ADD_FAILURE() << "a sagittal gain other than the lateral one was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "kl-sagittal") << e.what();
  }
  m.kl_sagittal = m.kl_lateral;
  EXPECT_NO_THROW(noise_statistics(m, NoiseOptions{}));
}

}  // namespace
}  // namespace oilc

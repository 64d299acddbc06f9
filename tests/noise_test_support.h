#pragma once
// What the noise tests share (noise_test.cc: white noise on the error signal; noise_disturbance_test.cc:
// the per-footstep disturbances and the sensor noise): a one-axis model, a relative difference,
// and the Monte Carlo of the closed-loop simulator against a Lyapunov prediction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "analysis/noise.h"
#include "model/simulator.h"

namespace oilc::noise_testing {

inline IterationModel model(int n, double t_iter, double kf, double kl, ErrorSignal mode) {
  IterationModel m = constant_gain_model(n, t_iter, kf, kl);
  m.mode = mode;
  return m;
}

inline double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// The simulator's walk of the Monte Carlo tests as a lifted model.
inline IterationModel monte_carlo_model(double kf, double kl, ErrorSignal mode) {
  IterationModel m = model(12, 0.6, kf, kl, mode);
  m.ds_share = 1.0 / 3.0;
  m.plant.sample_time = 0.005;
  return m;
}

// The simulator's walk of the Monte Carlo tests (T_SS = 0.2 s, T_DS = 0.1 s, dt_ILC = 50 ms,
// dt_s = 5 ms: the 12 waypoints of monte_carlo_model) set in `cfg`, learning over `iterations`
// (the plan has two more: Algorithm 1 stops learning before the plan ends); the options record
// every waypoint.
inline SimulationOptions monte_carlo_walk(SimulationConfig& cfg, int iterations) {
  cfg.walk.single_support = 0.2;
  cfg.walk.double_support = 0.1;
  cfg.walk.iterations = iterations + 2;
  cfg.dt_ilc = 0.05;
  cfg.dt_s = 0.005;
  SimulationOptions so;
  so.record_waypoints = true;
  so.stop_after_iterations = iterations;
  return so;
}

// The Monte Carlo of the simulator (200 seeds from `seed_base`; the walk of T_SS = 0.2 s,
// T_DS = 0.1 s, dt_ILC = 50 ms, dt_s = 5 ms, 14 observed iterations of 16 planned), for any
// disturbance in `cfg`, against the prediction `pred`: the
// per-seed mean squared deviation of u, v_c - v_d, v_m - v_d over the last iteration, its 95 %
// interval, and whether the prediction lies inside. `skip` leaves out quantities the sources do
// not reach (their variance is 0 and has no interval).
inline void expect_monte_carlo_agrees(SimulationConfig cfg, const NoiseStatistics& pred,
                                      const std::string& label,
                                      const std::vector<bool>& skip = {false, false, false},
                                      unsigned seed_base = 5000u) {
  // OILC_MC_SEEDS=8000 runs more seeds locally (docs/noise.md quotes such runs); the suite uses 200.
  static const int kSeeds =
      std::getenv("OILC_MC_SEEDS") ? std::max(2, std::atoi(std::getenv("OILC_MC_SEEDS"))) : 200;
  constexpr int kIterations = 14, n = 12;
  const SimulationOptions so = monte_carlo_walk(cfg, kIterations);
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

}  // namespace oilc::noise_testing

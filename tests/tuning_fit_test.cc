// Gain selection (NLopt) against the structure of the problem and a grid search; the DCM model
// fit (Ceres) against a simulation whose b and push are known.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "analysis/gain_tuning.h"
#include "analysis/log_fit.h"
#include "model/errors.h"
#include "model/simulator.h"
#include "reports/simulation_output.h"

namespace oilc {
namespace {

TuningSpec varying_forgetting() {
  TuningSpec s;
  s.base.kf_ss = 1.0;
  s.base.kf_ds = 0.5;
  s.t_iters = {1.8, 2.4};
  s.dt_ilc = 0.1;  // 18 and 24 waypoints: dense spectra stay cheap
  s.max_evaluations = 120;
  return s;
}

TEST(GainTuning, FindsTheMiddleOfTheTwoForgettingFactors) {
  // For long iterations rho ~ max(|k_f,SS - k_l|, |k_f,DS - k_l|), smallest at the mean 0.75.
  const TuningResult r = tune_gains(varying_forgetting());
  EXPECT_NEAR(r.kl, 0.75, 0.02);
  EXPECT_NEAR(r.worst_rho, 0.25, 0.02);
  ASSERT_EQ(r.rho_per_t_iter.size(), 2u);
}

TEST(GainTuning, NoGridPointBeatsTheOptimum) {
  const TuningSpec s = varying_forgetting();
  const TuningResult r = tune_gains(s);
  for (double kl = 0.05; kl <= 2.5; kl += 0.05) {
    EXPECT_GE(worst_case_radius(s, kl, s.base.kf_ds) + 1e-9, r.worst_rho) << "k_l " << kl;
  }
}

TEST(GainTuning, RefusesTimingsOffTheWaypointGrid) {
  TuningSpec s = varying_forgetting();
  s.t_iters = {2.45};
  EXPECT_THROW(tune_gains(s), InputError);
  s.t_iters.clear();
  EXPECT_THROW(tune_gains(s), InputError);
}

TEST(DcmFit, RecoversTheTimeConstantAndThePushFromASimulatedLog) {
  SimulationConfig c;
  c.walk.iterations = 2;
  c.ilc_enabled = false;
  c.disturbances.force = {0.0, 30.0};
  SimulationOptions o;
  o.record_trajectory = true;
  const SimulationResult r = simulate(c, o);
  const std::string path = ::testing::TempDir() + "/oilc_fit_log.csv";
  {
    std::ofstream f(path);
    write_trajectory_csv(f, r);
  }
  const DcmFit fit = fit_dcm_model(read_dcm_log(path), 0.25, 1.0, 1e9);
  const double d = -c.walk.b * c.walk.b * 30.0 / c.mass;  // (SPEC section 6)
  EXPECT_NEAR(fit.b, c.walk.b, 0.005 * c.walk.b);  // ZOH sampling biases b slightly
  EXPECT_NEAR(fit.d.y(), d, 1e-4);
  EXPECT_NEAR(fit.d.x(), 0.0, 1e-4);
  EXPECT_LT(fit.rms, 1e-5);
  std::remove(path.c_str());
}

TEST(DcmFit, RefusesLogsItCannotUse) {
  const std::string path = ::testing::TempDir() + "/oilc_fit_bad.csv";
  std::ofstream(path) << "t,v_c_x\n0,1\n";
  EXPECT_THROW(read_dcm_log(path), InputError);  // columns missing
  std::vector<LogSample> few(5, LogSample{0.0, {0, 0}, {0, 0}});
  EXPECT_THROW(fit_dcm_model(few, 0.3, 0, 1), InputError);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace oilc

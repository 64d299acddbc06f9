// Gain selection (NLopt) against the structure of the problem and a grid search. The log fits
// (Ceres) are tested in log_fit_test.cc.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/gain_tuning.h"
#include "model/errors.h"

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

}  // namespace
}  // namespace oilc

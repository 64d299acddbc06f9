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

// Bad ranges and uncomputable timings are refused by their flags before NLopt runs (inside the
// objective they became NLopt's "invalid argument", exit 3).
TEST(GainTuning, RefusesBadRangesAndTimingsByTheirFlagsBeforeNLopt) {
  auto refusal = [](const TuningSpec& s) -> std::string {
    try {
      tune_gains(s);
    } catch (const InputError& e) {
      return e.what();
    } catch (const ResourceLimitError& e) {  // a T_iter whose dense matrix is too large
      return e.what();
    }
    return "(no InputError)";
  };
  TuningSpec s = varying_forgetting();
  s.kl_lo = -1e7;
  s.kl_hi = 1e7;
  EXPECT_EQ(refusal(s).rfind("--kl-range: must lie within [-5, 5] (the range of learning.kl_lateral)", 0), 0u)
      << refusal(s);
  s = varying_forgetting();
  s.tune_kf_ds = true;
  s.kf_ds_hi = 3.0;
  EXPECT_EQ(refusal(s).rfind("--kf-ds-range: must lie within [-2, 2] (the range of learning.kf_ds)", 0), 0u)
      << refusal(s);
  s = varying_forgetting();
  s.kl_lo = s.kl_hi = 1.0;
  EXPECT_EQ(refusal(s).rfind("--kl-range: needs FROM < TO", 0), 0u) << refusal(s);
  s = varying_forgetting();
  s.dt_ilc = 0.01;
  s.t_iters = {
      200.0};  // 20000 waypoints with k_f varying: too large for dense, T_iter / b too large matrix-free
  EXPECT_EQ(refusal(s).rfind("--t-iter: T_iter = 200 s (n = 20000 waypoints)", 0), 0u) << refusal(s);
}

}  // namespace
}  // namespace oilc

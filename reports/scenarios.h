#pragma once
// Scenarios the report's data (report_data.cc) and the claims (claims.cc) share: each defined
// once here, so that a figure's CSV and the claim judged from the same figure run the same
// simulation.
#include <vector>

#include "model/defaults.h"
#include "model/simulator.h"

namespace oilc {

/// Straight walking with the thesis's timing and the 30 N lateral push of Figure 3.2.
inline SimulationConfig pushed_walk(int iterations) {
  SimulationConfig c;
  c.walk.iterations = iterations;
  c.disturbances.force = {0.0, defaults::kLateralForce};
  return c;
}

/// Figures 4.3 / 4.4: the pushed walk with random, non-repetitive touchdown impulses. The
/// learning gains are the thesis's constant k_f = 1; set kf_double_support for the varying one.
inline constexpr int kFig44Iterations = 20;
inline constexpr double kFig44TouchdownImpulseStd = 2.0; /**< [N s] */
inline SimulationConfig fig4_4_walk() {
  SimulationConfig c = pushed_walk(kFig44Iterations);
  c.disturbances.touchdown_impulse_std = kFig44TouchdownImpulseStd;
  return c;
}

/// Figure 4.5: the pushed walk with k_f = 1 in SS and 0.5 in DS and k_l = `kl` on both axes,
/// for each k_l of kFig45LearningGains.
inline constexpr int kFig45Iterations = 14;
inline const std::vector<double> kFig45LearningGains = {0.4, 0.6, 0.8, 1.0, 1.2, 1.4};
inline SimulationConfig fig4_5_walk(double kl) {
  SimulationConfig c = pushed_walk(kFig45Iterations);
  c.gains.kf_double_support = defaults::kForgettingFactorDs;
  c.gains.kl_lateral = c.gains.kl_sagittal = kl;
  return c;
}

}  // namespace oilc

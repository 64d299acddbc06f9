#pragma once
// The thesis's whole-body experiments of Section 4.1 on the humanoid (docs/humanoid.md): Figures
// 4.2, 4.4 and 4.5 on Atlas with Table A.1's mass errors and the force-sensor VRP (2.16), the
// claims of those figures judged on it, and the prediction table of `oilc validate` over gain
// pairs. The humanoid comes in as a Plant (sweeps/validation.h), so that this library does not
// link DART: the front end passes it.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "reports/verdict.h"
#include "sweeps/validation.h"

namespace oilc {

/// The walk of Section 4.1 on the plant: T_SS 0.9 s, T_DS 0.3 s, 0.15 m steps, the force-sensor
/// VRP (2.16), learning in x and y with k_f = 1, k_l = 1, `iterations` iterations.
SimulationConfig section41_walk(const Plant& plant, int iterations);
inline constexpr int kHumanoidFigureIterations = 10;
/// Figure 4.5's gains on the humanoid (the thesis's 0.4 .. 1.4), k_f 1 in SS and 0.5 in DS.
inline const std::vector<double> kHumanoidFig45Gains = {0.4, 0.8, 1.4};

/// One gain pair of the prediction table.
struct PredictionRow {
  double kf_ss = 1.0, kf_ds = 1.0, kl = 1.0;
  ValidationResult result;
};
/// The gain pairs of the table: constant and varying k_f, k_l below and above k_f.
struct GainPair {
  double kf_ss, kf_ds, kl;
};
const std::vector<GainPair>& prediction_gain_pairs();
/// The gains file of a pair for the plant (its model.b, the walk's timing, the force sensor).
ParameterSet prediction_gains(const Plant& plant, const GainPair& pair);
/// `oilc validate` over prediction_gain_pairs() (`iterations` each), rows in that order.
std::vector<PredictionRow> prediction_table(const Plant& plant, const ValidationSpec& spec,
                                            std::ostream* log);

/// The humanoid's experiments: the runs of Figures 4.4 and 4.5 and the prediction table.
struct HumanoidExperiments {
  std::vector<std::pair<std::string, SimulationResult>> fig4_4; /**< no learning, constant k_f, varying k_f */
  std::vector<std::pair<std::string, SimulationResult>> fig4_5; /**< one per kHumanoidFig45Gains */
  std::vector<PredictionRow> predictions;
};
HumanoidExperiments run_humanoid_experiments(const Plant& plant, std::ostream* log);

/// The claims of Section 4.1 judged on the humanoid, from the experiments.
std::vector<Claim> humanoid_claims(const HumanoidExperiments& e);

/// Writes the data of the report's humanoid section into `folder` and returns the file names:
/// humanoid_fig4_4.csv, humanoid_fig4_5.csv, humanoid_fig4_2_off.csv / _on.csv (trajectories),
/// humanoid_predictions.csv, humanoid_claims.json.
std::vector<std::string> write_humanoid_report_data(const std::string& folder, const Plant& plant,
                                                    std::ostream& log);

}  // namespace oilc

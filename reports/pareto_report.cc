#include "reports/pareto_report.h"

#include <nlohmann/json.hpp>

#include "analysis/pareto.h"
#include "model/defaults.h"
#include "reports/pareto_output.h"

namespace oilc {

std::vector<std::string> write_pareto_data(const std::string& folder) {
  // The same front as
  //   oilc tune --objective pareto --gains examples/toro_gains.yaml --kl-range 0.05:1.65 --points 33
  //        --noise-sigma 0.001 --output pareto_front.csv
  // (spacing 0.05: the thesis's 0.5 and 1 are grid points).
  ParetoSpec s;
  IterationModel& m = s.tuning.base;
  m.n = defaults::kWaypointsPerIteration;
  m.t_iter = defaults::kIterationDuration;
  m.kf_ss = defaults::kForgettingFactor;
  m.kf_ds = defaults::kForgettingFactorDs;
  m.kl_lateral = defaults::kLearningGainLateral;
  m.kl_sagittal = defaults::kLearningGainSagittal;
  m.mode = ErrorSignal::kCommanded;
  s.tuning.t_iters = {defaults::kIterationDuration};
  s.tuning.dt_ilc = defaults::kIlcInterval;
  s.tuning.kl_lo = 0.05;
  s.tuning.kl_hi = 1.65;
  s.points = 33;
  s.noise_sigma = 1e-3;
  const ParetoResult r = pareto_front(s);
  nlohmann::json thesis = nlohmann::json::array();
  for (const auto& [label, kl] :
       {std::pair<const char*, double>{"k_l,la (thesis, TORO)", defaults::kLearningGainLateral},
        {"k_l,sa (thesis, TORO)", defaults::kLearningGainSagittal}}) {
    nlohmann::json j = pareto_point_json(evaluate_pareto_point(s, kl, m.kf_ds));
    j["label"] = label;
    thesis.push_back(j);
  }
  write_pareto_csv(s, r, folder + "/pareto_front.csv", {{"thesis_gains", thesis}});
  return {"pareto_front.csv", "pareto_front.csv.json"};
}

}  // namespace oilc

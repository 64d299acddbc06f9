#include "reports/report_data.h"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "oilc_version.h"
#include "reports/claims.h"
#include "reports/frequency_report.h"
#include "reports/humanoid_report.h"
#include "reports/noise_report.h"
#include "reports/pareto_report.h"
#include "reports/prelearn_report.h"
#include "reports/q_filter_report.h"
#include "reports/robustness_report.h"
#include "reports/scenarios.h"
#include "reports/simulation_output.h"
#include "sweeps/locus.h"
#include "sweeps/region.h"
#include "sweeps/sweep.h"

namespace oilc {

void write_report_data(const std::string& target, std::ostream& log, const Plant* humanoid) {
  // Every file is written into a temporary folder first and replaces its previous version in
  // `target` only when all are written, together: an interrupted or failed report leaves the
  // previous one as it was, not a mix of old and new files.
  AtomicFolder staged(target);
  const std::string& folder = staged.path();
  const auto start = std::chrono::steady_clock::now();
  auto step = [&](const std::string& what) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log << "oilc report: " << what << " (" << static_cast<int>(t) << " s)\n" << std::flush;
  };
  nlohmann::json manifest;
  manifest["oilc_version"] = OILC_VERSION;
  auto eigen_sweep = [&](const std::string& name, const std::string& n, const std::string& duration,
                         bool waypoint_duration, const std::string& kf, const std::string& kl) {
    SweepSpec s;
    s.waypoints = n;
    s.duration = duration;
    s.sweep_waypoint_duration = waypoint_duration;
    s.kf = kf;
    s.kl = kl;
    s.eigenvalues = true;
    s.progress = false;
    run_sweep(s, folder + "/" + name + ".csv");
    manifest["files"].push_back(name + ".csv");
  };
  step("Figure 3.4: one waypoint, |lambda| versus T");
  eigen_sweep("fig3_4", "1", "0.01:2.4:0.01", false, "0.1,0.5,1", "0.1,0.5,1");
  step("Figure 3.5: two waypoints");
  eigen_sweep("fig3_5", "2", "0.01:1.2:0.01", true, "0.1,0.5,1", "0.1,0.5,1");
  step("Figure 3.7: 240 waypoints");
  eigen_sweep("fig3_7", "240", "0.01:2.4:0.01", false, "0.8", "1");
  for (int n : {2, 240}) {
    step("Figure 3." + std::string(n == 2 ? "6" : "8") + ": locus over k_l");
    LocusSpec s;
    s.base = constant_gain_model(n, 2.4, 1.0, 1.0);
    const std::string name = n == 2 ? "fig3_6" : "fig3_8";
    write_locus_csv(s, compute_locus(s), folder + "/" + name + ".csv");
    manifest["files"].push_back(name + ".csv");
  }
  for (const char* t : {"1.2", "1.8", "2.4"}) {
    step(std::string("stability map at T_iter = ") + t + " s");
    RegionSpec s;
    s.base = constant_gain_model(240, std::stod(t), 1.0, 1.0);
    s.kf = "0:1.5:0.01";
    s.kl = "-1:2.5:0.01";
    s.progress = false;
    const std::string name = std::string("region_240_") + t;
    write_region_csv(s, compute_region(s), folder + "/" + name + ".csv");
    manifest["files"].push_back(name + ".csv");
  }
  step("simulations (Figures 4.2, 4.4, 4.5, 3.2)");
  {
    SimulationOptions o;
    o.record_trajectory = true;
    o.trajectory_decimation = 10;
    SimulationConfig c = pushed_walk(6);
    c.ilc_enabled = false;
    const SimulationResult off = simulate(c, o);
    c.ilc_enabled = true;
    const SimulationResult on = simulate(c, o);
    write_file_atomically(folder + "/sim_fig4_2_off.csv",
                          [&](std::ostream& os) { write_trajectory_csv(os, off); });
    write_file_atomically(folder + "/sim_fig4_2_on.csv",
                          [&](std::ostream& os) { write_trajectory_csv(os, on); });
    c.learner = LearnerKind::kPreviousIteration;
    const SimulationResult prev = simulate(c, o);
    write_file_atomically(folder + "/sim_fig3_2.csv",
                          [&](std::ostream& os) { write_trajectory_csv(os, prev); });
    for (const char* f : {"sim_fig4_2_off.csv", "sim_fig4_2_on.csv", "sim_fig3_2.csv"})
      manifest["files"].push_back(f);
  }
  {
    SimulationConfig c = fig4_4_walk();
    std::vector<std::pair<std::string, SimulationResult>> runs;
    c.ilc_enabled = false;
    runs.emplace_back("no learning", simulate(c));
    c.ilc_enabled = true;
    runs.emplace_back("constant k_f = 1", simulate(c));
    c.gains.kf_double_support = defaults::kForgettingFactorDs;
    runs.emplace_back("k_f = 0.5 in DS", simulate(c));
    write_iteration_errors_csv(folder + "/sim_fig4_4.csv", runs);
    manifest["files"].push_back("sim_fig4_4.csv");
  }
  {
    std::vector<std::pair<std::string, SimulationResult>> runs;
    for (double kl : kFig45LearningGains) {
      char label[32];
      std::snprintf(label, sizeof label, "k_l = %.1f", kl);
      runs.emplace_back(label, simulate(fig4_5_walk(kl)));
    }
    write_iteration_errors_csv(folder + "/sim_fig4_5.csv", runs);
    manifest["files"].push_back("sim_fig4_5.csv");
  }
  step("robustness: the thesis's gains against plant errors");
  for (const std::string& f : write_robustness_data(folder)) manifest["files"].push_back(f);
  step("noise: predicted RMS against a Monte Carlo of the simulator");
  for (const std::string& f : write_noise_data(folder)) manifest["files"].push_back(f);
  step("trade-off: the Pareto front of convergence against noise over k_l");
  for (const std::string& f : write_pareto_data(folder)) manifest["files"].push_back(f);
  step("Q-filter: what it buys against plant errors and what it costs");
  for (const std::string& f : write_q_filter_data(folder)) manifest["files"].push_back(f);
  step("frequency view: |H| and the Nyquist curve of the thesis's constant gains");
  for (const std::string& f : write_frequency_report_data(folder)) manifest["files"].push_back(f);
  if (humanoid) {
    step("the humanoid: Figures 4.2, 4.4, 4.5 on Atlas and the prediction table of oilc validate");
    for (const std::string& f : write_humanoid_report_data(folder, *humanoid, log))
      manifest["files"].push_back(f);
  }
  step("pre-learning: Figure 4.6 analog");
  for (const std::string& f : write_prelearn_data(folder)) manifest["files"].push_back(f);
  step("claims");
  const std::vector<Claim> claims = evaluate_claims();
  write_file_atomically(folder + "/claims.json",
                        [&](std::ostream& os) { os << claims_json(claims).dump(2) << "\n"; });
  manifest["files"].push_back("claims.json");
  write_file_atomically(folder + "/manifest.json", [&](std::ostream& os) { os << manifest.dump(2) << "\n"; });
  staged.commit();
  step("data written to " + target);
}

}  // namespace oilc

#include "reports/humanoid_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/gain_check.h"
#include "io/atomic_file.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "reports/claims.h"
#include "reports/simulation_output.h"

namespace oilc {
namespace {

using Test = Condition::Test;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string text(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

SimulationResult run(const Plant& plant, const SimulationConfig& c, std::ostream* log,
                     const std::string& what, const SimulationOptions& o = {}) {
  if (log) *log << "oilc report: humanoid, " << what << "\n" << std::flush;
  return plant.run(c, o);
}

// The measured rate of a row: the larger resolved axis; none if neither axis is resolved.
std::optional<double> measured(const PredictionRow& r) {
  return r.result.measured ? r.result.measured->rate : std::nullopt;
}

constexpr int kTailIterations = 4;  // the "final" error: the mean of the last iterations

}  // namespace

SimulationConfig section41_walk(const Plant& plant, int iterations) {
  SimulationConfig c = plant.defaults;
  c.walk.iterations = iterations;
  c.walk.single_support = defaults::kSingleSupport;
  c.walk.double_support = defaults::kDoubleSupport;
  c.walk.step_length = defaults::kStepLength;
  c.measurement.kind = MeasurementKind::kForceSensor;  // Section 4.1: FT sensors in simulation
  c.gains = LearnerGains{};
  return c;
}

const std::vector<GainPair>& prediction_gain_pairs() {
  static const std::vector<GainPair> pairs = {{1.0, 1.0, 0.2}, {1.0, 1.0, 0.4}, {1.0, 1.0, 0.7},
                                              {0.9, 0.9, 0.5}, {0.8, 0.8, 0.3}, {1.0, 1.0, 1.3},
                                              {1.0, 0.5, 0.5}};
  return pairs;
}

ParameterSet prediction_gains(const Plant& plant, const GainPair& pair) {
  const SimulationConfig walk = section41_walk(plant, 1);
  ParameterSet g(gain_file_parameters());
  g.set("walking.t_ss", text(walk.walk.single_support));
  g.set("walking.t_ds", text(walk.walk.double_support));
  g.set("walking.dt_ilc", text(walk.dt_ilc));
  g.set("model.b", text(walk.walk.b));
  g.set("model.kxi", text(walk.kxi));
  g.set("learning.kf_ss", text(pair.kf_ss));
  g.set("learning.kf_ds", text(pair.kf_ds));
  g.set("learning.kl_sagittal", text(pair.kl));
  g.set("learning.kl_lateral", text(pair.kl));
  g.set("measurement", "force-sensor");
  g.set("control.sample_time", text(walk.dt_s));
  return g;
}

std::vector<PredictionRow> prediction_table(const Plant& plant, const ValidationSpec& spec,
                                            std::ostream* log) {
  std::vector<PredictionRow> rows;
  for (const GainPair& p : prediction_gain_pairs()) {
    if (log) {
      *log << "oilc report: humanoid, validate k_f " << p.kf_ss << "/" << p.kf_ds << ", k_l " << p.kl << "\n"
           << std::flush;
    }
    const ParameterSet gains = prediction_gains(plant, p);
    SimulationConfig c = section41_walk(plant, spec.iterations);
    c.gains = {p.kf_ss, p.kf_ds, p.kl, p.kl};
    rows.push_back({p.kf_ss, p.kf_ds, p.kl, run_validation(gains, c, plant.run, spec)});
  }
  return rows;
}

HumanoidExperiments run_humanoid_experiments(const Plant& plant, std::ostream* log) {
  HumanoidExperiments e;
  SimulationOptions traced;
  traced.record_trajectory = true;
  traced.trajectory_decimation = 10;
  SimulationConfig c = section41_walk(plant, kHumanoidFigureIterations);
  c.ilc_enabled = false;
  e.fig4_4.emplace_back("no learning", run(plant, c, log, "Figure 4.4, no learning", traced));
  c.ilc_enabled = true;
  e.fig4_4.emplace_back("constant k_f = 1", run(plant, c, log, "Figure 4.4, constant k_f", traced));
  c.gains.kf_double_support = defaults::kForgettingFactorDs;
  e.fig4_4.emplace_back("k_f = 0.5 in DS", run(plant, c, log, "Figure 4.4, k_f = 0.5 in DS"));
  for (double kl : kHumanoidFig45Gains) {
    c.gains.kl_lateral = c.gains.kl_sagittal = kl;
    char label[32];
    std::snprintf(label, sizeof label, "k_l = %.1f", kl);
    e.fig4_5.emplace_back(label, run(plant, c, log, std::string("Figure 4.5, ") + label));
  }
  e.predictions = prediction_table(plant, ValidationSpec{}, log);
  return e;
}

std::vector<Claim> humanoid_claims(const HumanoidExperiments& e) {
  std::vector<Claim> out;
  const std::string robot = "Atlas in DART, Table A.1's mass errors, force-sensor VRP, ";
  for (const auto& [label, r] : e.fig4_4) {
    // Figure 4.4's claims compare whole walks: a fall leaves nothing to compare.
    if (r.fall || static_cast<int>(r.iterations.size()) < kTailIterations + 1) {
      throw NumericalError(
          "the humanoid's Figure 4.4 walk (" + label + ") ended after " +
          std::to_string(r.iterations.size()) + " iterations" +
          (r.fall ? " (fell at " + fmt("%.3f", r.fall->time) + " s: " + r.fall->cause + ")" : ""));
    }
  }
  {
    const SimulationResult& off = e.fig4_4[0].second;
    const SimulationResult& constant = e.fig4_4[1].second;
    const SimulationResult& varying = e.fig4_4[2].second;
    double lowest = constant.iterations[1].e_m;
    for (size_t i = 1; i < constant.iterations.size(); ++i)
      lowest = std::min(lowest, constant.iterations[i].e_m);
    const double c_tail = mean_of_last_iterations(constant, kTailIterations);
    const double v_tail = mean_of_last_iterations(varying, kTailIterations);
    out.push_back(judged_claim(
        "fig4.4-humanoid", "Section 4.1.1, Figures 4.3, 4.4 (on the humanoid)",
        "with a constant k_f = 1 the average error grows again from the 2nd iteration; k_f = 0.5 in DS "
        "suppresses it",
        robot + "k_l = 1: e_m of the last 4 iterations " + fmt("%.2f", 1e3 * c_tail) +
            " mm (constant k_f), " + fmt("%.2f", 1e3 * v_tail) + " mm (0.5 in DS), " +
            fmt("%.2f", 1e3 * mean_of_last_iterations(off, kTailIterations)) +
            " mm without learning; the constant k_f's last e_m is " +
            fmt("%.2f", constant.iterations.back().e_m / lowest) + " times its lowest",
        {{"varying_minus_constant", "e_m of the last 4 iterations, k_f 0.5 in DS minus constant k_f [m]",
          v_tail - c_tail},
         {"constant_regrowth", "the constant k_f's last e_m over its lowest from iteration 1 on",
          constant.iterations.back().e_m / lowest}},
        {{{"holds",
           {{"varying_minus_constant", Test::kBelow, 0.0}, {"constant_regrowth", Test::kAbove, 1.1}}}},
         "not reproduced"},
        "oilc simulate --plant humanoid --set measurement=force-sensor --set walking.iterations=10 [--set "
        "learning.kf_ds=0.5]"));
  }
  {
    const SimulationResult& varying = e.fig4_4[2].second;
    const double ratio = varying.iterations.back().e_m / varying.iterations.front().e_m;
    out.push_back(judged_claim(
        "fig4.4-lowering-humanoid", "Section 4.1.1, Figure 4.4 (on the humanoid)",
        "VRP-OILC with the varying forgetting factor reduces the average measured VRP error",
        robot + "k_f 1/0.5, k_l = 1: e_m " + fmt("%.2f", 1e3 * varying.iterations.front().e_m) +
            " mm in iteration 0, " + fmt("%.2f", 1e3 * varying.iterations.back().e_m) + " mm in iteration " +
            std::to_string(varying.iterations.back().index),
        {{"last_over_first", "e_m of the last iteration over that of iteration 0", ratio}},
        {{{"holds", {{"last_over_first", Test::kBelow, 0.7}}}}, "fails"},
        "oilc simulate --plant humanoid --set measurement=force-sensor --set walking.iterations=10 "
        "--set learning.kf_ds=0.5"));
  }
  {
    std::ostringstream m;
    std::vector<double> finals;
    double growth_last = 0.0;
    bool fell = false;
    for (const auto& [label, r] : e.fig4_5) {
      fell = fell || r.fall.has_value();
      finals.push_back(r.iterations.empty()
                           ? 0.0
                           : mean_of_last_iterations(
                                 r, std::min<int>(kTailIterations, static_cast<int>(r.iterations.size()))));
      m << label << ": " << fmt("%.2f", 1e3 * finals.back()) << " mm" << (r.fall ? " (fell)" : "") << "; ";
    }
    const SimulationResult& last = e.fig4_5.back().second;
    if (last.iterations.size() >= 2) {
      double lowest = last.iterations[1].e_m;
      for (size_t i = 1; i < last.iterations.size(); ++i) lowest = std::min(lowest, last.iterations[i].e_m);
      growth_last = last.iterations.back().e_m / lowest;
    }
    const bool diverged = e.fig4_5.back().second.fall.has_value() || growth_last > 2.0;
    out.push_back(judged_claim(
        "fig4.5-humanoid", "Section 4.1.1, Figure 4.5 (on the humanoid)",
        "a higher k_l converges faster but ends with a larger average VRP error; k_l = 1.4 diverges",
        robot + "k_f 1/0.5: e_m of the last 4 iterations " + m.str() + "k_l = 1.4's last e_m is " +
            fmt("%.2f", growth_last) + " times its lowest",
        {{"final_error_increase", "the final e_m of the largest k_l minus that of the smallest [m]",
          finals.back() - finals.front()},
         {"diverges", "k_l = 1.4 diverges (falls, or its e_m ends over twice its lowest): 1 yes, 0 no",
          diverged ? 1.0 : 0.0}},
        {{{"holds", {{"final_error_increase", Test::kAbove, 0.0}, {"diverges", Test::kYes, 0.0}}},
          {"larger error, no divergence", {{"final_error_increase", Test::kAbove, 0.0}}}},
         "not reproduced"},
        "oilc simulate --plant humanoid --set measurement=force-sensor --set walking.iterations=10 --set "
        "learning.kf_ds=0.5 "
        "--set learning.kl_sagittal=1.4 --set learning.kl_lateral=1.4"));
  }
  {
    int counted = 0, better = 0, above_both = 0;
    double worst_fitted = 0.0, worst_nominal = 0.0;
    const PredictionRow* worst_row = nullptr;
    for (const PredictionRow& r : e.predictions) {
      const std::optional<double> rate = measured(r);
      if (!rate || r.result.fit.samples == 0) continue;
      ++counted;
      const double ef = std::abs(r.result.fitted.overall() - *rate),
                   en = std::abs(r.result.nominal.overall() - *rate);
      better += ef < en;
      above_both += *rate > std::max(r.result.fitted.overall(), r.result.nominal.overall());
      if (!worst_row || ef > worst_fitted) worst_row = &r;
      worst_fitted = std::max(worst_fitted, ef);
      worst_nominal = std::max(worst_nominal, en);
    }
    out.push_back(judged_claim(
        "validation-humanoid", "oilc validate (the toolkit's prediction on a robot it did not write)",
        "the rate predicted from a short log (3 iterations, `oilc fit`'s plant) is closer to the rate the "
        "robot "
        "shows than the nominal model's on most gain pairs",
        robot + std::to_string(counted) +
            " gain pairs with a resolved rate: the fitted prediction is closer on " + std::to_string(better) +
            "; largest error " + fmt("%.4f", worst_fitted) + " (fitted) against " +
            fmt("%.4f", worst_nominal) + " (nominal); the robot learns slower than both predict on " +
            std::to_string(above_both),
        {{"pairs", "gain pairs with a resolved measured rate", static_cast<double>(counted)},
         {"fitted_closer_share", "the share of them where the fitted prediction is closer",
          counted ? static_cast<double>(better) / counted : 0.0},
         {"largest_fitted_error", "the largest |fitted rho - measured rate|", worst_fitted}},
        {{{"holds", {{"fitted_closer_share", Test::kAbove, 0.5}, {"pairs", Test::kAtLeast, 4.0}}}}, "fails"},
        "oilc validate --plant humanoid --gains examples/atlas_gains.yaml --gains-set "
        "learning.kl_lateral=0.4 "
        "--gains-set learning.kl_sagittal=0.4 --gains-set learning.kf_ds=1"));
    std::string where = "no gain pair with a resolved rate";
    if (worst_row) {
      where = "largest error at k_f " + fmt("%g", worst_row->kf_ss) + "/" + fmt("%g", worst_row->kf_ds) +
              ", k_l " + fmt("%g", worst_row->kl) + ": fitted " +
              fmt("%.4f", worst_row->result.fitted.overall()) + ", nominal " +
              fmt("%.4f", worst_row->result.nominal.overall()) + ", shown " +
              fmt("%.4f", *measured(*worst_row));
    }
    out.push_back(judged_claim(
        "validation-humanoid-accuracy",
        "oilc validate (the toolkit's prediction on a robot it did not write)",
        "the rate predicted from a short log is within 0.05 of the rate the robot shows on every gain pair",
        robot + std::to_string(counted) + " gain pairs with a resolved rate; " + where,
        {{"pairs", "gain pairs with a resolved measured rate", static_cast<double>(counted)},
         {"largest_fitted_error", "the largest |fitted rho - measured rate|", worst_fitted}},
        {{{"holds", {{"largest_fitted_error", Test::kBelow, 0.05}, {"pairs", Test::kAtLeast, 4.0}}}},
         "fails"},
        "oilc validate --plant humanoid --gains examples/atlas_gains.yaml --gains-set "
        "learning.kl_lateral=1.3 "
        "--gains-set learning.kl_sagittal=1.3 --gains-set learning.kf_ds=1"));
  }
  return out;
}

std::vector<std::string> write_humanoid_report_data(const std::string& folder, const Plant& plant,
                                                    std::ostream& log) {
  const HumanoidExperiments e = run_humanoid_experiments(plant, &log);
  std::vector<std::string> files;
  write_iteration_errors_csv(folder + "/humanoid_fig4_4.csv", e.fig4_4);
  write_iteration_errors_csv(folder + "/humanoid_fig4_5.csv", e.fig4_5);
  files.insert(files.end(), {"humanoid_fig4_4.csv", "humanoid_fig4_5.csv"});
  const char* traces[2] = {"humanoid_fig4_2_off.csv", "humanoid_fig4_2_on.csv"};
  for (int k = 0; k < 2; ++k) {
    write_file_atomically(folder + "/" + traces[k],
                          [&](std::ostream& os) { write_trajectory_csv(os, e.fig4_4[k].second); });
    files.push_back(traces[k]);
  }
  write_file_atomically(folder + "/humanoid_predictions.csv", [&](std::ostream& os) {
    os << "kf_ss,kf_ds,kl,measured_sagittal,measured_lateral,measured,nominal,fitted,fitted_sampled,robust,"
          "kappa,"
          "force_scale,mass_error,height_error,actuation_lag,delay_samples,floor_sagittal,floor_lateral\n";
    auto opt = [](const std::optional<double>& v) { return v ? text(*v) : std::string(); };
    for (const PredictionRow& r : e.predictions) {
      const ValidationResult& v = r.result;
      os << r.kf_ss << ',' << r.kf_ds << ',' << r.kl << ','
         << (v.measured ? opt(v.measured->sagittal.rate) : "") << ','
         << (v.measured ? opt(v.measured->lateral.rate) : "") << ',' << opt(measured(r)) << ','
         << text(v.nominal.overall()) << ',' << text(v.fitted.overall()) << ','
         << text(v.fitted_sampled.overall()) << ',' << text(v.robust.spectral_radius) << ','
         << text(v.fit.kappa) << ',' << (v.force_scale ? text(v.force_scale->scale) : "") << ','
         << text(v.fitted_plant.mass_error) << ',' << text(v.fitted_plant.height_error) << ','
         << text(v.fitted_plant.actuation_lag) << ',' << v.fitted_plant.delay_samples << ','
         << (v.measured ? text(v.measured->sagittal.floor) : "") << ','
         << (v.measured ? text(v.measured->lateral.floor) : "") << '\n';
    }
  });
  files.push_back("humanoid_predictions.csv");
  const std::vector<Claim> claims = humanoid_claims(e);
  write_file_atomically(folder + "/humanoid_claims.json",
                        [&](std::ostream& os) { os << claims_json(claims).dump(2) << '\n'; });
  files.push_back("humanoid_claims.json");
  return files;
}

}  // namespace oilc

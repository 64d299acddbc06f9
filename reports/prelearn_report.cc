#include "reports/prelearn_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/fixed_point.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/prelearn_config.h"
#include "model/simulation_config.h"

namespace oilc {
namespace {

std::string fmt(const char* f, double a) {
  char b[128];
  std::snprintf(b, sizeof b, f, a);
  return b;
}
std::string pad(const std::string& s, size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

const char* distance_name(PrelearnDistance d) {
  return d == PrelearnDistance::kMahalanobis    ? "mahalanobis"
         : d == PrelearnDistance::kStandardised ? "standardised"
                                                : "thesis";
}
const char* resampling_name(PrelearnResampling r) {
  return r == PrelearnResampling::kPhase ? "phase" : r == PrelearnResampling::kIndex ? "index" : "thesis";
}

nlohmann::json neighbours_json(const PrelearnDatabase& db, const std::vector<PrelearnNeighbour>& ns) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& n : ns) {
    j.push_back({{"sample", n.sample},
                 {"label", db.samples[static_cast<size_t>(n.sample)].label},
                 {"distance", n.distance},
                 {"weight", n.weight}});
  }
  return j;
}

double rms(const std::vector<Eigen::Vector2d>& v, int axis) {
  double s = 0.0;
  for (const auto& x : v) s += axis < 0 ? x.squaredNorm() : x[axis] * x[axis];
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

nlohmann::json prelearn_prediction_json(const PrelearnDatabase& db, const PrelearnQuery& q,
                                        const PrelearnPrediction& r) {
  nlohmann::json theta = nlohmann::json::object();
  for (size_t a = 0; a < db.axes.size(); ++a) theta[db.axes[a].key] = q.theta[a];
  nlohmann::json dv = nlohmann::json::array();
  for (const auto& v : r.delta_v) dv.push_back({v.x(), v.y()});
  return {{"theta", theta},
          {"k", q.k},
          {"distance", distance_name(q.distance)},
          {"resampling", resampling_name(q.resampling)},
          {"waypoints", r.delta_v.size()},
          {"units", {{"delta_v", "m, frame G_0: x sagittal, y lateral"}, {"distance", "-"}}},
          {"neighbours", neighbours_json(db, r.neighbours)},
          {"rms_delta_v", {{"sagittal", rms(r.delta_v, 0)}, {"lateral", rms(r.delta_v, 1)}}},
          {"delta_v", dv}};
}

void print_prelearn_prediction(std::ostream& out, const PrelearnDatabase& db, const PrelearnQuery& q,
                               const PrelearnPrediction& r) {
  out << "theta* =";
  for (size_t a = 0; a < db.axes.size(); ++a)
    out << " " << db.axes[a].key << " " << q.theta[a] << " " << db.axes[a].unit << ";";
  out << "\nk = " << q.k << ", distance " << distance_name(q.distance) << ", resampling "
      << resampling_name(q.resampling) << ", n* = " << r.delta_v.size() << " waypoints\n";
  for (const auto& n : r.neighbours) {
    out << "  " << pad(db.samples[static_cast<size_t>(n.sample)].label, 36)
        << " d = " << fmt("%.4f", n.distance) << "  w = " << fmt("%.4f", n.weight) << "\n";
  }
  out << "RMS Delta V: sagittal " << fmt("%.2f", 1e3 * rms(r.delta_v, 0)) << " mm, lateral "
      << fmt("%.2f", 1e3 * rms(r.delta_v, 1)) << " mm (--json for every waypoint)\n";
}

nlohmann::json prelearn_validation_json(const PrelearnDatabase& db, const PrelearnQuery& q,
                                        const std::vector<PrelearnValidationRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : rows) {
    j.push_back({{"sample", r.sample},
                 {"label", r.label},
                 {"rms_error", r.rms_error},
                 {"rms_delta_v", r.rms_delta_v},
                 {"neighbours", neighbours_json(db, r.neighbours)}});
  }
  return {{"k", q.k},
          {"distance", distance_name(q.distance)},
          {"resampling", resampling_name(q.resampling)},
          {"units", {{"rms_error", "m"}, {"rms_delta_v", "m"}}},
          {"samples", j}};
}

void print_prelearn_validation(std::ostream& out, const PrelearnDatabase& /*db*/, const PrelearnQuery& q,
                               const std::vector<PrelearnValidationRow>& rows) {
  out << "leave-one-out, k = " << q.k << ", distance " << distance_name(q.distance) << ", resampling "
      << resampling_name(q.resampling) << "\n";
  out << pad("sample", 36) << "  RMS error [mm]  RMS Delta V [mm]\n";
  for (const auto& r : rows) {
    out << pad(r.label, 36) << "  " << fmt("%14.3f", 1e3 * r.rms_error) << "  "
        << fmt("%16.3f", 1e3 * r.rms_delta_v) << "\n";
  }
}

// ---------------------------------------------------------------------------------------------
// The Figure 4.6 analog.

ParameterSet prelearn_figure_conditions() {
  ParameterSet p;
  apply_thesis_prelearn_defaults(p);
  p.set("disturbance.force_lateral", "30");
  p.set("disturbance.cop_offset_lateral", "0.01");
  p.set("disturbance.cop_offset_sagittal", "0.01");
  p.set("disturbance.touchdown_impulse", "3");
  p.set("model.mass_error", "0.05");
  return p;
}

ParameterSet prelearn_fast_walk(const ParameterSet& conditions, int iterations) {
  ParameterSet p = conditions;
  p.set("walking.t_ss", "0.7");
  p.set("walking.t_ds", "0.2");
  p.set("walking.step_length", "0.15");
  p.set("learning.kl_sagittal", "0.4");
  p.set("learning.kl_lateral", "0.4");
  p.set("learning.kf_ss", "1");
  p.set("learning.kf_ds", "0.5");
  p.set("walking.iterations", std::to_string(iterations));
  return p;
}

PrelearnFigure compute_prelearn_figure(int iterations) {
  PrelearnFigure f;
  PrelearnBuildSpec spec;
  spec.conditions = prelearn_figure_conditions();
  f.database = build_prelearn_database(spec);
  const ParameterSet walk = prelearn_fast_walk(spec.conditions, iterations);
  f.query = prelearn_query(walk, f.database, "(in memory)", "prelearn");
  f.prediction = predict_delta_v(f.database, f.query);
  SimulationConfig c = load_simulation_config(walk);
  f.runs.push_back({"without pre-learning", simulate(c).iterations});
  c.prelearned = f.prediction.delta_v;
  f.runs.push_back({"with pre-learning", simulate(c).iterations});
  PrelearnQuery literal = f.query;
  literal.distance = PrelearnDistance::kThesis;
  literal.resampling = PrelearnResampling::kThesis;
  c.prelearned = predict_delta_v(f.database, literal).delta_v;
  f.runs.push_back({"with pre-learning; (3.7) and (3.9) as printed", simulate(c).iterations});
  return f;
}

Claim prelearn_claim(const PrelearnFigure& f) {
  const auto& np = f.runs[0].iterations;
  const auto& p = f.runs[1].iterations;
  // Faster convergence: the first iteration whose e_m is within 10 % of the last one without
  // pre-learning (the level both runs settle to).
  const double level = 1.1 * np.back().e_m;
  auto reach = [&](const std::vector<IterationErrors>& r) {
    for (const auto& e : r) {
      if (e.e_m <= level) return e.index;
    }
    return static_cast<int>(r.size());
  };
  double worst_later = 0.0;  // largest e_p(i) / e_np(i) for i >= 1
  for (size_t i = 1; i < np.size(); ++i) worst_later = std::max(worst_later, p[i].e_m / np[i].e_m);
  const double ratio0 = p[0].e_m / np[0].e_m;
  const int r_np = reach(np), r_p = reach(p);
  std::ostringstream m;
  m << "fast walk (T_SS 0.7 s, T_DS 0.2 s, 0.15 m steps, k_l 0.4, k_f 1/0.5; 30 N push, 10 mm CoP offsets, 3 "
       "N s touchdowns, "
       "5 % mass error), Table A.2 database (12 samples, k = "
    << f.query.k << "): e_m iteration 0 " << fmt("%.2f", 1e3 * p[0].e_m) << " mm with vs "
    << fmt("%.2f", 1e3 * np[0].e_m) << " mm without (x" << fmt("%.2f", ratio0) << "); iteration 1 "
    << fmt("%.2f", 1e3 * p[1].e_m) << " vs " << fmt("%.2f", 1e3 * np[1].e_m) << " mm; largest later ratio x"
    << fmt("%.3f", worst_later) << "; within 10 % of the final error from iteration " << r_p << " with vs "
    << r_np << " without";
  using Test = Condition::Test;
  return judged_claim("prelearn-fig4.6", "Section 4.1.2, Figure 4.6",
                      "pre-learning lowers the iteration-0 error and converges faster", m.str(),
                      {{"iteration0_ratio", "e_m(0) with pre-learning / without", ratio0},
                       {"worst_later_ratio", "the largest e_m(i) with / without for i >= 1", worst_later},
                       {"iterations_saved", "iterations to 1.1 x the final error: without minus with",
                        static_cast<double>(r_np - r_p)}},
                      {{{"holds",
                         {{"iteration0_ratio", Test::kAtMost, 0.8},
                          {"worst_later_ratio", Test::kAtMost, 1.05},
                          {"iterations_saved", Test::kAtLeast, 1.0}}}},
                       "fails"},
                      "oilc prelearn build --set disturbance.force_lateral=30 --set "
                      "disturbance.cop_offset_lateral=0.01 --set "
                      "disturbance.cop_offset_sagittal=0.01 --set disturbance.touchdown_impulse=3 --set "
                      "model.mass_error=0.05 --output db.json");
}

Claim prelearn_claim() { return prelearn_claim(compute_prelearn_figure()); }

PrelearnLiftedComparison compare_prelearn_with_lifted_model() {
  PrelearnBuildSpec spec;
  apply_thesis_prelearn_defaults(spec.conditions);
  spec.conditions.set("disturbance.force_lateral", "30");
  const PrelearnDatabase db = build_prelearn_database(spec);
  const ParameterSet walk = prelearn_fast_walk(spec.conditions, 3);
  const PrelearnPrediction pred = predict_delta_v(db, prelearn_query(walk, db, "(in memory)", "prelearn"));
  SimulationConfig c = load_simulation_config(walk);
  const int n = waypoints_per_iteration(c);
  LiftedSpec ls;
  ls.n = n;
  ls.T = c.dt_ilc;
  ls.b = c.walk.b;
  ls.kxi = c.kxi;
  ls.mode = c.signal;
  ls.terminal = c.terminal;
  ls.gains.clear();
  const double t_ss = c.walk.single_support, t_ds = c.walk.double_support;
  for (int j = 0; j < n; ++j) {  // SS waypoints [0, T_SS) and [T_SS + T_DS, 2 T_SS + T_DS)
    const double t = j * c.dt_ilc + 1e-9;
    const bool ss = t < t_ss || (t >= t_ss + t_ds && t < 2 * t_ss + t_ds);
    ls.gains.push_back({ss ? c.gains.kf_single_support : c.gains.kf_double_support, c.gains.kl_lateral});
  }
  const double d = disturbance_of_force(c.disturbances.force.y(), c.walk.b, c.mass);
  const AffineIterationMap map = iteration_affine_map(ls, d);
  SimulationOptions to_start;
  to_start.stop_after_iterations = 0;
  const double x0 = simulate(c, to_start).final_dcm_offset.y();  // the same in both runs
  auto mean_abs = [&](const Eigen::VectorXd& s) {
    double sum = 0.0;
    for (const VrpOffsets& o : offsets_along(ls, s, d)) sum += std::abs(o.measured);
    return sum / n;
  };
  PrelearnLiftedComparison out;
  for (int with = 0; with < 2; ++with) {
    Eigen::VectorXd s0 = Eigen::VectorXd::Zero(n + 1);
    s0[0] = x0;
    c.prelearned.clear();
    if (with) {
      c.prelearned = pred.delta_v;
      for (int m = 0; m < n; ++m) s0[m + 1] = pred.delta_v[static_cast<size_t>(m)].y();
    }
    const SimulationResult r = simulate(c);
    const Eigen::VectorXd s1 = map.A * s0 + map.c;
    double* sim = with ? out.simulated_with : out.simulated_without;
    double* lifted = with ? out.lifted_with : out.lifted_without;
    for (int i = 0; i < 2; ++i) sim[i] = r.iterations[static_cast<size_t>(i)].e_m_lateral;
    lifted[0] = mean_abs(s0);
    lifted[1] = mean_abs(s1);
  }
  return out;
}

std::vector<std::string> write_prelearn_data(const std::string& folder) {
  const PrelearnFigure f = compute_prelearn_figure();
  write_file_atomically(folder + "/prelearn_fig4_6.csv", [&](std::ostream& os) {
    os << "run,iteration,e_m,e_m_sagittal,e_m_lateral,e_true\n";
    for (const auto& run : f.runs) {
      for (const auto& e : run.iterations) {
        os << run.label << "," << e.index << "," << fmt("%.10g", e.e_m) << "," << fmt("%.10g", e.e_m_sagittal)
           << "," << fmt("%.10g", e.e_m_lateral) << "," << fmt("%.10g", e.e_true) << "\n";
      }
    }
  });
  write_file_atomically(folder + "/prelearn_delta_v.csv", [&](std::ostream& os) {
    os << "series,waypoint,t,sagittal,lateral\n";
    const double dt = f.query.timing.dt_ilc;
    for (size_t j = 0; j < f.prediction.delta_v.size(); ++j) {
      os << "prediction," << j << "," << fmt("%.6g", dt * j) << ","
         << fmt("%.10g", f.prediction.delta_v[j].x()) << "," << fmt("%.10g", f.prediction.delta_v[j].y())
         << "\n";
    }
    for (const auto& n : f.prediction.neighbours) {
      const PrelearnSample& s = f.database.samples[static_cast<size_t>(n.sample)];
      for (size_t j = 0; j < s.delta_v.size(); ++j) {
        os << "\"" << s.label << " (w " << fmt("%.3f", n.weight) << ")\"," << j << ","
           << fmt("%.6g", s.dt_ilc * j) << "," << fmt("%.10g", s.delta_v[j].x()) << ","
           << fmt("%.10g", s.delta_v[j].y()) << "\n";
      }
    }
  });
  const PrelearnLiftedComparison l = compare_prelearn_with_lifted_model();
  write_file_atomically(folder + "/prelearn_lifted.csv", [&](std::ostream& os) {
    os << "run,iteration,simulated_e_m_lateral,lifted_e_m_lateral\n";
    for (int i = 0; i < 2; ++i) {
      os << "without pre-learning," << i << "," << fmt("%.10g", l.simulated_without[i]) << ","
         << fmt("%.10g", l.lifted_without[i]) << "\n";
    }
    for (int i = 0; i < 2; ++i) {
      os << "with pre-learning," << i << "," << fmt("%.10g", l.simulated_with[i]) << ","
         << fmt("%.10g", l.lifted_with[i]) << "\n";
    }
  });
  const std::string text = prelearn_database_text(f.database);
  write_file_atomically(folder + "/prelearn_database.json", [&](std::ostream& os) { os << text; });
  return {"prelearn_fig4_6.csv", "prelearn_delta_v.csv", "prelearn_lifted.csv", "prelearn_database.json"};
}

}  // namespace oilc

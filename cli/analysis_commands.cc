#include <iostream>
#include <tuple>

#include "analysis/identification.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/defaults.h"
#include "reports/analysis_output.h"

namespace oilc::cli {

Action add_eig(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string method = "auto";
    bool json = false;
    bool no_norms = false;
    int max_power = 400;
    int list = 10;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  add_method_option(app, o->method);
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--no-norms", o->no_norms, "skip ||A||_2 and the transient peak (no dense matrix)");
  app.add_option("--max-power", o->max_power, "powers A^k searched for the transient peak")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--list", o->list, "eigenvalues listed in the text output")->capture_default_str();
  return [o]() {
    const IterationModel m = o->model.model();
    SpectrumOptions so;
    so.method = parse_method(o->method);
    so.norms = !o->no_norms;
    so.max_power = o->max_power;
    const SpectrumReport r = analyse_spectrum(m, so);
    if (o->json) {
      std::cout << spectrum_json(m, r).dump(2) << "\n";
    } else {
      print_spectrum(std::cout, m, r, o->list);
    }
    return 0;
  };
}

Action add_fixed_point(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    double force = defaults::kLateralForce;
    double mass = defaults::kMass;
    double sim_dt = 1e-4;
    bool no_simulation = false;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  o->model.waypoints = 1;
  add_model_options(app, o->model);
  app.add_option("--force-lateral", o->force, "constant lateral force on the CoM [N]")->capture_default_str();
  app.add_option("--mass", o->mass, "robot mass [kg]")->capture_default_str();
  app.add_option("--sim-dt", o->sim_dt, "largest simulation step [s]")->capture_default_str();
  app.add_flag("--no-simulation", o->no_simulation, "skip the closed-loop route");
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const IterationModel m = o->model.model();
    const FixedPointComparison c = compare_fixed_points(m, o->force, o->mass, !o->no_simulation, o->sim_dt);
    if (o->json) {
      std::cout << fixed_point_json(m, o->force, o->mass, c).dump(2) << "\n";
    } else {
      print_fixed_points(std::cout, m, o->force, c);
    }
    return 0;
  };
}

}  // namespace oilc::cli

#include "bench/bench.h"

namespace oilc::cli {

Action add_bench(CLI::App& app) {
  struct Opts {
    BenchOptions bench;
    bool json = false, no_numpy = false;
  };
  auto o = std::make_shared<Opts>();
  o->bench.numpy_script = std::string(OILC_SOURCE_DIR) + "/bench/numpy_eigvals.py";
  app.add_flag("--quick", o->bench.quick, "smaller sizes (200 x 200 map, fewer configurations)");
  app.add_flag("--json", o->json, "print the figures as JSON after the table");
  app.add_option("--python", o->bench.python, "Python with numpy for the numpy comparison")->capture_default_str();
  app.add_option("--numpy-script", o->bench.numpy_script, "bench/numpy_eigvals.py")->capture_default_str();
  app.add_flag("--no-numpy", o->no_numpy, "skip the numpy comparison");
  app.add_option("--threads", o->bench.threads, "threads for the map (0 = all cores)")->capture_default_str();
  return [o]() {
    BenchOptions b = o->bench;
    if (o->no_numpy) b.numpy_script.clear();
    const nlohmann::json j = run_benchmarks(b, std::cout);
    if (o->json) std::cout << j.dump(2) << "\n";
    return 0;
  };
}

}  // namespace oilc::cli

#include "analysis/gain_check.h"
#include "sweeps/model_json.h"

namespace oilc::cli {

Action add_check(CLI::App& app) {
  struct Opts {
    std::string gains;
    double margin = 0.0;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "YAML file with walking:, model: and learning: keys")->required();
  app.add_option("--margin", o->margin, "pass only if rho <= 1 - margin")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    ParameterSet p(gain_file_parameters());
    p.load_yaml(o->gains);
    const GainVerdict v = check_gains(p, o->margin);
    const SpectrumReport& s = v.spectrum;
    if (o->json) {
      nlohmann::json j;
      j["pass"] = v.pass;
      j["spectral_radius"] = s.spectral_radius;
      j["margin"] = v.margin;
      j["norm2"] = s.norm2 ? nlohmann::json(*s.norm2) : nlohmann::json(nullptr);
      j["transient_peak"] = s.transient ? nlohmann::json(s.transient->peak) : nlohmann::json(nullptr);
      j["rule_kf_minus_kl_below_one"] = v.rule_says_stable;
      j["method"] = s.method;
      j["model"] = model_json(v.model);
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << (v.pass ? "PASS" : "FAIL") << "  rho = " << s.spectral_radius
                << (v.pass ? " <= " : " > ") << 1.0 - v.margin << " (margin " << v.margin << ")";
      if (s.norm2) std::cout << "  ||A||_2 = " << *s.norm2;
      if (s.transient) std::cout << "  transient peak = " << s.transient->peak << " (k = " << s.transient->at << ")";
      if (s.spectral_radius >= 1.0) std::cout << "  powers grow without bound";
      std::cout << "  [n = " << v.model.n << ", T_iter = " << v.model.t_iter << " s, " << s.method << "]\n";
      if (v.rule_says_stable && s.spectral_radius >= 1.0) {
        std::cout << "note: the thesis's rule |k_f - k_l| < 1 accepts these gains, but rho >= 1: the "
                     "learning diverges\n";
      }
    }
    return v.pass ? 0 : 1;
  };
}

}  // namespace oilc::cli

#include "reports/claims.h"
#include "reports/report_data.h"

namespace oilc::cli {

Action add_claims(CLI::App& app) {
  auto format = std::make_shared<std::string>("text");
  app.add_option("--format", *format, "text, markdown or json")
      ->check(CLI::IsMember({"text", "markdown", "json"}))->capture_default_str();
  return [format]() {
    const auto claims = evaluate_claims();
    if (*format == "json") std::cout << claims_json(claims).dump(2) << "\n";
    else if (*format == "markdown") print_claims_markdown(std::cout, claims);
    else print_claims_text(std::cout, claims);
    return 0;
  };
}

Action add_report(CLI::App& app) {
  auto folder = std::make_shared<std::string>("reports/out");
  app.add_option("--output", *folder, "folder for the data (reports/make_report.py draws from it)")->capture_default_str();
  return [folder]() {
    write_report_data(*folder, std::cerr);
    return 0;
  };
}

}  // namespace oilc::cli

#include "analysis/gain_tuning.h"
#include "model/errors.h"
#include "sweeps/grid.h"

namespace oilc::cli {

Action add_tune(CLI::App& app) {
  struct Opts {
    std::string gains, t_iters, tune = "kl", kl_range = "0.05:2.5", kf_ds_range = "0.3:1";
    int max_evaluations = 200;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "gains YAML (as for check): timing, model, fixed gains")->required();
  app.add_option("--t-iter", o->t_iters, "iteration durations to cover, a list [s] (default: the file's)");
  app.add_option("--tune", o->tune, "kl, kf-ds or both")->check(CLI::IsMember({"kl", "kf-ds", "both"}))
      ->capture_default_str();
  app.add_option("--kl-range", o->kl_range, "search range FROM:TO of k_l")->capture_default_str();
  app.add_option("--kf-ds-range", o->kf_ds_range, "search range FROM:TO of k_f in DS")->capture_default_str();
  app.add_option("--max-evaluations", o->max_evaluations, "objective evaluations")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    ParameterSet p(gain_file_parameters());
    p.load_yaml(o->gains);
    TuningSpec s;
    s.base = gain_file_model(p);
    s.dt_ilc = p.real("walking.dt_ilc");
    s.t_iters = o->t_iters.empty() ? std::vector<double>{s.base.t_iter} : parse_values("--t-iter", o->t_iters).values;
    s.tune_kl = o->tune != "kf-ds";
    s.tune_kf_ds = o->tune != "kl";
    std::tie(s.kl_lo, s.kl_hi) = parse_range("--kl-range", o->kl_range);
    std::tie(s.kf_ds_lo, s.kf_ds_hi) = parse_range("--kf-ds-range", o->kf_ds_range);
    s.max_evaluations = o->max_evaluations;
    const TuningResult r = tune_gains(s);
    if (o->json) {
      std::cout << nlohmann::json{{"kl", r.kl}, {"kf_ds", r.kf_ds}, {"worst_spectral_radius", r.worst_rho},
                                  {"t_iter", s.t_iters}, {"spectral_radius_per_t_iter", r.rho_per_t_iter},
                                  {"evaluations", r.evaluations}, {"algorithm", r.algorithm}}.dump(2)
                << "\n";
    } else {
      std::cout << "oilc tune (" << r.algorithm << ", " << r.evaluations << " evaluations): k_l = " << r.kl
                << ", k_f in DS = " << r.kf_ds << ", k_f in SS = " << s.base.kf_ss << "\n";
      for (size_t i = 0; i < s.t_iters.size(); ++i) {
        std::cout << "  T_iter = " << s.t_iters[i] << " s: rho = " << r.rho_per_t_iter[i] << "\n";
      }
      std::cout << "  worst-case rho = " << r.worst_rho << "\n";
    }
    return 0;
  };
}

}  // namespace oilc::cli

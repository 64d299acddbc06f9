#include <iostream>
#include <optional>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/errors.h"
#include "analysis/gain_check.h"
#include "model/parameters.h"
#include "reports/sweep_output.h"
#include "sweeps/atomic_file.h"
#include "sweeps/sweep.h"

namespace oilc::cli {

Action add_sweep(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    SweepSpec spec;
    std::string t;  // waypoint duration sweep
    std::string method = "auto", output, shard;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model, false);
  app.remove_option(app.get_option("--waypoints"));
  app.remove_option(app.get_option("--t-iter"));
  app.remove_option(app.get_option("--b"));
  app.remove_option(app.get_option("--kxi"));
  app.add_option("--waypoints", o->spec.waypoints, "n: value, FROM:TO:STEP or list")->capture_default_str();
  CLI::Option* t_iter =
      app.add_option("--t-iter", o->spec.duration, "T_iter [s]: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--t", o->t, "sweep the waypoint duration T [s] instead of T_iter")->excludes(t_iter);
  app.add_option("--kf", o->spec.kf, "k_f: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--kl", o->spec.kl, "k_l: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--b", o->spec.b, "b [s]: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--kxi", o->spec.kxi, "k_xi [1/s]: value, FROM:TO:STEP or list")->capture_default_str();
  add_method_option(app, o->method);
  app.add_option("--output", o->output, "CSV file (a JSON sidecar FILE.json is written beside it)")->required();
  app.add_flag("--eigenvalues", o->spec.eigenvalues, "one row per eigenvalue instead of per configuration");
  app.add_flag("--norms", o->spec.norms, "add ||A||_2 and the transient peak (dense matrices)");
  app.add_option("--shard", o->shard, "I/N: compute the I-th of N parts (0-based)");
  app.add_option("--threads", o->spec.threads, "worker threads (0 = all cores)")->capture_default_str();
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  return [o]() {
    SweepSpec s = o->spec;
    s.base = o->model.model();
    s.kf_ds_follows_kf = !o->model.kf_ds;
    s.kl_sagittal_follows_kl = !o->model.kl_sagittal;
    if (!o->t.empty()) {
      s.sweep_waypoint_duration = true;
      s.duration = o->t;
    }
    s.method = parse_method(o->method);
    s.progress = !o->quiet;
    if (!o->shard.empty()) {
      parse_shard(o->shard, s.shard_index, s.shard_count);
      s.sharded = true;
    }
    const SweepOutcome r = run_sweep(s, o->output);
    std::cerr << "oilc sweep: " << r.configurations << " configurations, " << r.rows << " rows in "
              << r.seconds << " s -> " << o->output << "\n";
    return 0;
  };
}

Action add_merge(CLI::App& app) {
  auto output = std::make_shared<std::string>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  app.add_option("--output", *output, "merged CSV")->required();
  app.add_option("shards", *inputs, "the shard CSV files (their sidecars beside them)")->required();
  return [output, inputs]() {
    merge_shards(*inputs, *output);
    return 0;
  };
}

Action add_locus(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string over = "kl", method = "auto", output;
    double from = -1.2, to = 2.2;
    int steps = 341;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  o->model.kf = 1.0;
  add_model_options(app, o->model);
  app.add_option("--over", o->over, "parameter: kl, kf or t_iter")
      ->check(CLI::IsMember({"kl", "kf", "t_iter"}))->capture_default_str();
  app.add_option("--from", o->from, "first value")->capture_default_str();
  app.add_option("--to", o->to, "last value")->capture_default_str();
  app.add_option("--steps", o->steps, "values, both ends included")->capture_default_str();
  add_method_option(app, o->method);
  app.add_option("--output", o->output, "CSV of every branch (and a JSON sidecar)");
  app.add_flag("--json", o->json, "print the crossings as JSON");
  return [o]() {
    LocusSpec s;
    s.base = o->model.model();
    s.over = o->over == "kl" ? LocusParameter::kLearningGain
             : o->over == "kf" ? LocusParameter::kForgettingFactor
                               : LocusParameter::kIterationDuration;
    s.from = o->from;
    s.to = o->to;
    s.steps = o->steps;
    s.method = parse_method(o->method);
    if (!o->output.empty()) check_output_pair(o->output);
    const LocusResult r = compute_locus(s);
    if (!o->output.empty()) write_locus_csv(s, r, o->output);
    if (o->json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& c : r.crossings) {
        j.push_back({{"parameter", c.parameter}, {"eigenvalue", {c.eigenvalue.real(), c.eigenvalue.imag()}}, {"leaving", c.leaving}});
      }
      std::cout << nlohmann::json{{"crossings", j}, {"method", r.method}}.dump(2) << "\n";
    } else {
      print_locus(std::cout, s, r);
    }
    return 0;
  };
}

Action add_boundary(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::optional<double> kf, kl;
    std::string range = "-5:5";
    bool critical = false, json = false;
    std::string t_range = "0.01:10";
    double tolerance = 1e-9;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model, false);
  add_optional_real(app, "--kf", o->kf, "fix k_f and find the stable k_l intervals");
  add_optional_real(app, "--kl", o->kl, "fix k_l and find the stable k_f intervals");
  app.add_option("--range", o->range, "search range FROM:TO of the free gain")->capture_default_str();
  app.add_flag("--critical-t-iter", o->critical, "with --kf and --kl: T_iter where rho crosses 1");
  app.add_option("--t-range", o->t_range, "search range FROM:TO of T_iter [s]")->capture_default_str();
  app.add_option("--tolerance", o->tolerance, "accuracy of the ends")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    IterationModel m = o->model.model();
    const bool has_kf = o->kf.has_value(), has_kl = o->kl.has_value();
    if (has_kf) m.kf_ss = m.kf_ds = *o->kf;
    if (o->model.kf_ds) m.kf_ds = *o->model.kf_ds;
    if (has_kl) m.kl_lateral = m.kl_sagittal = *o->kl;
    if (o->model.kl_sagittal) m.kl_sagittal = *o->model.kl_sagittal;
    if (o->critical) {
      if (!has_kf || !has_kl) throw InputError("--critical-t-iter", "needs both --kf and --kl");
      const auto [lo, hi] = parse_range("--t-range", o->t_range);
      const CriticalDuration c = critical_iteration_duration(m, lo, hi, 600, o->tolerance);
      if (o->json) std::cout << critical_json(m, c).dump(2) << "\n";
      else print_critical(std::cout, m, c);
      return 0;
    }
    if (has_kf == has_kl) throw InputError("--kf/--kl", "give exactly one of them (the other is free)");
    const FreeGain free = has_kf ? FreeGain::kLearningGain : FreeGain::kForgettingFactor;
    const auto [lo, hi] = parse_range("--range", o->range);
    const StabilityIntervals s = stability_intervals(m, free, lo, hi, o->tolerance);
    if (o->json) std::cout << intervals_json(m, free, s).dump(2) << "\n";
    else print_intervals(std::cout, m, free, s);
    return 0;
  };
}

Action add_region(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    RegionSpec spec;
    std::string output, robust;
    bool json = false, quiet = false;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model, false);
  app.add_option("--robust", o->robust,
                 "YAML with an uncertainty: block (a gains file): map the worst case over its box");
  app.add_option("--kf", o->spec.kf, "k_f grid FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--kl", o->spec.kl, "k_l grid FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--output", o->output, "CSV of the map (and a JSON sidecar)");
  app.add_option("--threads", o->spec.threads, "worker threads (0 = all cores)")->capture_default_str();
  app.add_flag("--json", o->json, "print the summary as JSON");
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  return [o]() {
    RegionSpec s = o->spec;
    s.base = o->model.model();
    s.progress = !o->quiet;
    if (!o->robust.empty()) {
      ParameterSet p(gain_file_parameters());
      p.load_yaml(o->robust, "--robust", false);
      s.box = gain_file_uncertainty(p, s.base.plant, false);
      if (!s.box) throw InputError("--robust", "'" + o->robust + "' has no uncertainty: block");
      if (s.box->delay_samples.second > 0 && !(s.base.plant.sample_time > 0.0)) {
        throw InputError("--robust", "'" + o->robust + "' has a delay range (uncertainty.delay_samples): it needs --sample-time > 0");
      }
    }
    if (!o->output.empty()) check_output_pair(o->output);
    const RegionMap map = compute_region(s);
    if (!o->output.empty()) write_region_csv(s, map, o->output);
    if (o->json) std::cout << region_json(s, map).dump(2) << "\n";
    else print_region(std::cout, s, map);
    return 0;
  };
}

}  // namespace oilc::cli

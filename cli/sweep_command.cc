#include <algorithm>
#include <iostream>

#include "analysis/noise.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "sweeps/grid.h"
#include "sweeps/sweep.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_sweep(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    SweepSpec spec;
    std::string t;  // waypoint duration sweep
    std::string method = spectrum_method_names()[0], output, shard;
    bool quiet = false, force = false;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model, false, false);  // the swept ones take lists below
  app.add_option("--waypoints", o->spec.waypoints, "n: value, FROM:TO:STEP or list")->capture_default_str();
  CLI::Option* t_iter =
      app.add_option("--t-iter", o->spec.duration, "T_iter [s]: value, FROM:TO:STEP or list")
          ->capture_default_str();
  app.add_option("--t", o->t, "sweep the waypoint duration T [s] instead of T_iter")->excludes(t_iter);
  app.add_option("--kf", o->spec.kf, "k_f: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--kl", o->spec.kl, "k_l: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--b", o->spec.b, "b [s]: value, FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--kxi", o->spec.kxi, "k_xi [1/s]: value, FROM:TO:STEP or list")->capture_default_str();
  add_method_option(app, o->method);
  app.add_option("--output", o->output, "CSV file (a JSON sidecar FILE.json is written beside it)")
      ->required();
  app.add_flag("--eigenvalues", o->spec.eigenvalues, "one row per eigenvalue instead of per configuration");
  app.add_flag("--norms", o->spec.norms, "add ||A||_2 and the transient peak (dense matrices)");
  // The range is oilc noise's --sigma (its row), checked by run_sweep before any work.
  add_optional_real(app, "--noise-sigma", o->spec.noise_sigma,
                    "add the stationary noise columns for this error-signal noise std (" +
                        option_row(noise_option_table(), "sigma").allowed() + ")");
  app.add_option("--shard", o->shard, "I/N: compute the I-th of N parts (0-based)");
  app.add_option("--threads", o->spec.threads, "worker threads (0 = all cores)")->capture_default_str();
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_force_option(app, o->force);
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
    require_feasible(sweep_cost(s), "--output", o->force, estimate_log(o->quiet), "oilc sweep");
    const SweepOutcome r = run_sweep(s, o->output);
    std::cerr << "oilc sweep: " << r.configurations << " configurations, " << r.rows << " rows in "
              << r.seconds << " s -> " << o->output << "\n";
    return 0;
  };
}

}  // namespace oilc::cli

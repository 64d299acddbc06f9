#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <tuple>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/gain_check_output.h"
#include "sweeps/grid.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {
namespace {

// Every objective evaluation computes rho at each T_iter (over the quick grid of the box when
// there is one); the search makes up to max_evaluations of them, plus one check of the start
// point and the final full evaluation.
WorkEstimate tuning_cost(const TuningSpec& s) {
  double per_objective = 0.0, memory = 0.0;
  for (double t : s.t_iters) {
    IterationModel m = s.base;
    m.t_iter = t;
    m.n = static_cast<int>(std::clamp<double>(std::round(t / s.dt_ilc), 1.0, 1e8));
    if (s.tune_kf_ds) m.kf_ds = 0.5 * (s.kf_ds_lo + s.kf_ds_hi);  // varying k_f: the dense route
    const WorkEstimate e = spectrum_cost(m);
    per_objective += e.flops;
    memory = std::max(memory, e.memory_bytes);
  }
  // With a box: each objective is the quick grid (up to quick_grid^4 points), the result the
  // full search (grid^3 x delay_points points and the refinements).
  const RobustOptions& r = s.robust;
  const double quick = s.box ? std::pow(static_cast<double>(r.quick_grid), 4.0) : 1.0;
  const double full = s.box ? std::pow(static_cast<double>(r.grid), 3.0) * r.delay_points +
                                  static_cast<double>(r.refine_starts) * r.refine_evaluations
                            : 1.0;
  WorkEstimate total;
  total.flops = per_objective * (quick * (s.max_evaluations + 1.0) + full);
  total.memory_bytes = memory;
  std::ostringstream route;
  const double longest = *std::max_element(s.t_iters.begin(), s.t_iters.end());
  route << s.max_evaluations << " evaluations of rho at " << s.t_iters.size()
        << " T_iter values, the longest " << longest << " s with n = " << std::lround(longest / s.dt_ilc)
        << " waypoints" << (s.box ? ", over the box's quick grid" : "");
  total.route = route.str();
  return total;
}

}  // namespace

Action add_tune(CLI::App& app) {
  struct Opts {
    std::string gains, t_iters, tune = "kl", kl_range = "0.05:2.5", kf_ds_range = "0.3:1";
    int max_evaluations = 200;
    bool json = false, force = false;
    ModelOptions plant;  // only the plant flags: they override the gains file's keys
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "gains YAML (as for check): timing, model, fixed gains")->required();
  app.add_option("--t-iter", o->t_iters, "iteration durations to cover, a list [s] (default: the file's)");
  app.add_option("--tune", o->tune, "kl, kf-ds or both")
      ->check(CLI::IsMember({"kl", "kf-ds", "both"}))
      ->capture_default_str();
  app.add_option("--kl-range", o->kl_range, "search range FROM:TO of k_l, inside learning.kl_lateral's range")
      ->capture_default_str();
  app.add_option("--kf-ds-range", o->kf_ds_range,
                 "search range FROM:TO of k_f in DS, inside learning.kf_ds's range")
      ->capture_default_str();
  app.add_option("--max-evaluations", o->max_evaluations, "objective evaluations")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  add_plant_options(app, o->plant);
  add_force_option(app, o->force);
  return [o, &app]() {
    ParameterSet p(gain_file_parameters());
    p.load_yaml(o->gains, "--gains", false);  // an empty gains file names no gains
    const auto renamed = apply_plant_flags(app, p);
    TuningSpec s;
    s.base = with_flag_names(renamed, [&] { return gain_file_model(p); });
    s.dt_ilc = p.real("walking.dt_ilc");
    s.t_iters =
        o->t_iters.empty() ? std::vector<double>{s.base.t_iter} : parse_values("--t-iter", o->t_iters).values;
    s.tune_kl = o->tune != "kf-ds";
    s.tune_kf_ds = o->tune != "kl";
    std::tie(s.kl_lo, s.kl_hi) = parse_range("--kl-range", o->kl_range);
    std::tie(s.kf_ds_lo, s.kf_ds_hi) = parse_range("--kf-ds-range", o->kf_ds_range);
    s.max_evaluations = o->max_evaluations;
    s.box = with_flag_names(renamed, [&] { return gain_file_uncertainty(p, s.base.plant); });
    require_feasible(tuning_cost(s), "--t-iter", o->force, std::cerr, "oilc tune");
    const TuningResult r = tune_gains(s);
    if (o->json) {
      std::cout << tune_json(s, r).dump(2) << "\n";
    } else {
      print_tune(std::cout, s, r);
    }
    return 0;
  };
}

}  // namespace oilc::cli

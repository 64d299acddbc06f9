#include <iostream>

#include "analysis/gain_check.h"
#include "analysis/robustness.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/errors.h"
#include "reports/gain_check_output.h"
#include "sweeps/progress.h"
#include "sweeps/threads.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_robust(CLI::App& app) {
  struct Opts {
    std::string gains;
    RobustOptions robust;
    int threads = kAllCores;
    bool json = false, quiet = false, force = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "gains YAML with an uncertainty: block (as for check)")->required();
  app.add_option("--grid", o->robust.grid, "grid points per error range, ends included [2, 50]")
      ->capture_default_str();
  app.add_option("--delay-points", o->robust.delay_points,
                 "delay values tried by the quick search (margin scale) [2, 101]; the worst case tries every "
                 "delay value of the box")
      ->capture_default_str();
  app.add_option("--refine-starts", o->robust.refine_starts, "best grid points refined by BOBYQA [0, 20]")
      ->capture_default_str();
  app.add_option("--refine-evaluations", o->robust.refine_evaluations,
                 "BOBYQA evaluations per start [5, 10000]")
      ->capture_default_str();
  app.add_option("--scale-cap", o->robust.scale_cap, "largest margin scale searched [0.001, 100]")
      ->capture_default_str();
  app.add_option("--scale-tolerance", o->robust.scale_tolerance, "relative width of the final scale bracket")
      ->capture_default_str();
  app.add_option("--quick-grid", o->robust.quick_grid,
                 "grid points per range of the quick search (margin-scale steps) [2, 20]")
      ->capture_default_str();
  app.add_option("--threads", o->threads, "worker threads, 0 = all cores")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_force_option(app, o->force);
  return [o, &app]() {
    const auto limit = limit_threads(o->threads);
    validate(o->robust);
    const ParameterSet p = load_gains_file(app, o->gains).keys;  // robust has no plant flags
    const IterationModel m = gain_file_model(p);
    const std::optional<UncertaintyBox> box = gain_file_uncertainty(p, m.plant);
    if (!box) throw InputError("--gains", "'" + o->gains + "' has no uncertainty: block");
    validate(m);
    require_feasible(robust_cost(m, *box, o->robust), "--grid", o->force, estimate_log(o->quiet),
                     "oilc robust");
    RobustOptions opts = o->robust;
    // Progress lines (sweeps/progress.h): after the quiet time, at most one every two seconds.
    auto progress = std::make_shared<StagedProgress>(std::cerr, "oilc robust", !o->quiet);
    opts.progress = [progress](const std::string& stage, long done, long total) {
      progress->update(stage, done, total);
    };
    const RobustReport r = robust_analysis(m, *box, opts);
    progress->finish();
    if (o->json) {
      std::cout << robust_json(m, r).dump(2) << "\n";
    } else {
      print_robust(std::cout, m, r);
    }
    return 0;
  };
}

}  // namespace oilc::cli

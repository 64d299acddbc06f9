#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/gain_check_output.h"
#include "reports/pareto_output.h"
#include "sweeps/progress.h"
#include "sweeps/tune_run.h"

namespace oilc::cli {

Action add_tune(CLI::App& app) {
  // The options are the rows of tune_option_table(); their defaults the request's (the library's).
  const std::vector<ParameterSpec>& table = tune_option_table();
  struct Opts {
    TuneRequest request;
    std::string gains, kl_range, kf_ds_range;
    bool json = false, quiet = false;
    ModelOptions plant;  // only the plant flags: they override the gains file's keys
  };
  auto o = std::make_shared<Opts>();
  TuneRequest& q = o->request;
  o->kl_range = option_row(table, "kl_range").default_value;
  o->kf_ds_range = option_row(table, "kf_ds_range").default_value;
  app.add_option("--gains", o->gains, "gains YAML (as for check): timing, model, fixed gains")->required();
  add_table_option(app, table, "t_iter", q.t_iter);
  add_table_option(app, table, "tune", q.tune);
  add_table_option(app, table, "axis", q.axis);
  add_table_option(app, table, "kl_range", o->kl_range);
  add_table_option(app, table, "kf_ds_range", o->kf_ds_range);
  add_table_option(app, table, "max_evaluations", q.max_evaluations);
  add_table_option(app, table, "objective", q.objective);
  add_table_option(app, table, "convergence", q.convergence);
  add_table_option(app, table, "noise_sigma", q.noise_sigma);
  add_table_option(app, table, "points", q.points);
  add_table_option(app, table, "refine", q.refine);
  add_table_option(app, table, "output", q.output);
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_plant_options(app, o->plant, true);
  add_force_option(app, q.force);
  return [o, &app]() {
    TuneRequest& q = o->request;
    q.given = given_options(app, tune_option_table());
    GainsFile gains = load_gains_file(app, o->gains);
    q.gains = std::move(gains.keys);
    q.renamed = std::move(gains.renamed);
    q.gains_path = o->gains;
    q.kl_range = parse_range("--kl-range", o->kl_range);
    q.kf_ds_range = parse_range("--kf-ds-range", o->kf_ds_range);
    q.estimate = &estimate_log(o->quiet);
    // Progress lines on stderr (sweeps/progress.h) for the stages the tuning reports.
    auto progress = std::make_shared<StagedProgress>(std::cerr, "oilc tune", !o->quiet);
    q.progress = [progress](const std::string& stage, long done, long total) {
      progress->update(stage, done, total);
    };
    const TuneRun run = run_tune(q);
    progress->finish();
    if (run.pareto) {
      if (!q.output.empty()) write_pareto_csv(run.front, run.front_result, q.output);
      if (o->json) {
        std::cout << pareto_json(run.front, run.front_result).dump(2) << "\n";
      } else {
        print_pareto(std::cout, run.front, run.front_result);
      }
      return 0;
    }
    if (o->json) {
      std::cout << tune_json(run.tuning, run.result).dump(2) << "\n";
    } else {
      print_tune(std::cout, run.tuning, run.result);
    }
    // Gains that do not converge are no answer: exit 1 like a failed check.
    return run.result.converges ? 0 : 1;
  };
}

}  // namespace oilc::cli

// oilc fit: the DCM stage (b, d) and the plant stage (kappa, lag, delay, d) of a log, and the
// uncertainty block for `oilc check --gains`.
#include <iostream>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/fit_output.h"
#include "sweeps/fit_run.h"

namespace oilc::cli {

Action add_fit(CLI::App& app) {
  const std::vector<ParameterSpec>& table = fit_option_table();
  struct Opts {
    FitRequest request;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  FitRequest& q = o->request;
  app.add_option("--log", q.log,
                 "CSV with t, v_c_x, v_c_y, xi_x, xi_y (and x_x, x_y for the plant stage), "
                 "as written by oilc simulate --trajectory-csv")
      ->required();
  add_table_option(app, table, "stage", q.stage);
  app.add_option("--b-initial", q.b_initial, "DCM stage: initial guess of b [s]")->capture_default_str();
  app.add_option("--b", q.plant.b, "plant stage: the model's (controller's) b [s]")->capture_default_str();
  app.add_option("--max-delay", q.plant.max_delay, "plant stage: delays tried, 0..K [control samples]")
      ->capture_default_str();
  app.add_option("--from", q.plant.from, "first time used [s]");
  app.add_option("--to", q.plant.to, "last time used [s]");
  add_table_option(app, table, "uncertainty_out", q.uncertainty_out);
  add_table_option(app, table, "sigmas", q.sigmas);
  app.add_flag("--json", o->json, "print one JSON object");
  return [o, &app]() {
    FitRequest& q = o->request;
    q.sigmas_given = app.count("--sigmas") > 0;
    const FitRun run = run_fit(q);
    write_fit_uncertainty(q, run);
    if (o->json) {
      std::cout << fit_json(run.dcm, run.plant).dump(2) << "\n";
    } else {
      print_fit(std::cout, run.dcm, run.plant);
      if (!q.uncertainty_out.empty())
        std::cout << "  uncertainty block written to " << q.uncertainty_out << "\n";
    }
    return 0;
  };
}

}  // namespace oilc::cli

#include <iostream>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/noise_output.h"
#include "sweeps/noise_run.h"

namespace oilc::cli {

Action add_noise(CLI::App& app) {
  // The options beside the model are the rows of noise_option_table(), with the request's
  // defaults (NoiseOptions', and no push).
  const std::vector<ParameterSpec>& table = noise_option_table();
  struct Opts {
    ModelOptions model;
    NoiseRequest request;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  NoiseRequest& q = o->request;
  add_model_options(app, o->model);
  add_table_option(app, table, "sigma", q.options.sigma);
  add_table_option(app, table, "force_lateral", q.force_lateral);
  add_table_option(app, table, "mass", q.options.mass);
  add_table_option(app, table, "touchdown_impulse_std", q.options.touchdown_impulse_std);
  add_table_option(app, table, "cop_offset_std", q.options.cop_offset_std);
  add_table_option(app, table, "noise_position", q.options.sensor_position_std);
  add_table_option(app, table, "noise_velocity", q.options.sensor_velocity_std);
  add_table_option(app, table, "route", q.route);
  app.add_flag("--json", o->json, "print one JSON object");
  add_force_option(app, q.force);
  return [o]() {
    NoiseRequest& q = o->request;
    q.model = o->model.model();
    q.estimate = &std::cerr;
    const NoiseStatistics s = run_noise(q);
    if (o->json) {
      std::cout << noise_json(q.model, q.force_lateral, q.options.mass, s).dump(2) << "\n";
    } else {
      print_noise(std::cout, q.model, q.force_lateral, s);
    }
    return 0;
  };
}

}  // namespace oilc::cli

#include <iostream>

#include "analysis/spectrum_routes.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/spectrum_output.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_eig(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string method = spectrum_method_names()[0];
    bool json = false;
    bool no_norms = false;
    bool force = false;
    int max_power = kDefaultMaxPower;
    int list = 10;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  add_method_option(app, o->method);
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--no-norms", o->no_norms, "skip ||A||_2 and the transient peak (no dense matrix)");
  app.add_option("--max-power", o->max_power, "powers A^k searched for the transient peak")
      ->check(CLI::Range(1, kMaxPowerLimit))
      ->capture_default_str();
  app.add_option("--list", o->list, "eigenvalues listed in the text output")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  add_force_option(app, o->force);
  return [o]() {
    const IterationModel m = o->model.model();
    SpectrumOptions so;
    so.method = parse_method(o->method);
    so.norms = !o->no_norms;
    so.max_power = o->max_power;
    require_spectrum_feasible(m, so.method, so.norms, so.max_power, "--waypoints", o->force, "oilc eig",
                              "--method auto takes the polynomial route where it applies");
    const SpectrumReport r = analyse_spectrum(m, so);
    const EigenExtras extras = eigen_extras(m, r, o->json);  // the text has no learned-reference line
    if (o->json) {
      std::cout << eig_json(m, r, extras).dump(2) << "\n";
    } else {
      print_spectrum(std::cout, m, r, o->list, extras);
    }
    return 0;
  };
}

}  // namespace oilc::cli

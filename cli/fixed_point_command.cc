#include <iostream>

#include "analysis/identification.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/defaults.h"
#include "reports/analysis_output.h"

namespace oilc::cli {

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
    // With rho >= 1 there are no converged offsets: exit 1 like a failed check.
    const bool converges = c.spectral_radius < 1.0;
    if (o->json) {
      std::cout << fixed_point_json(m, o->force, o->mass, c).dump(2) << "\n";
    } else {
      print_fixed_points(std::cout, m, o->force, c);
    }
    return converges ? 0 : 1;
  };
}

}  // namespace oilc::cli

#include <iostream>

#include "analysis/identification.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/defaults.h"
#include "reports/fixed_point_output.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_fixed_point(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    double force = defaults::kLateralForce;
    double mass = defaults::kMass;
    double sim_dt = kDefaultFixedPointSimDt;
    bool no_simulation = false;
    bool json = false, run_anyway = false;  // --force
  };
  auto o = std::make_shared<Opts>();
  o->model.waypoints = kFixedPointWaypoints;
  add_model_options(app, o->model);
  app.add_option("--force-lateral", o->force, "constant lateral force on the CoM [N]")->capture_default_str();
  app.add_option("--mass", o->mass, "robot mass [kg]")->capture_default_str();
  app.add_option("--sim-dt", o->sim_dt, "largest simulation step [s]")->capture_default_str();
  app.add_flag("--no-simulation", o->no_simulation, "skip the closed-loop route");
  app.add_flag("--json", o->json, "print one JSON object");
  add_force_option(app, o->run_anyway);
  return [o]() {
    const IterationModel m = o->model.model();
    validate_fixed_point_inputs(m, o->force, o->mass, !o->no_simulation, o->sim_dt);  // before the estimate
    require_feasible(fixed_point_cost(m, !o->no_simulation, o->sim_dt), "--waypoints", o->run_anyway,
                     std::cerr, "oilc fixed-point");
    const FixedPointComparison c = compare_fixed_points(m, o->force, o->mass, !o->no_simulation, o->sim_dt);
    // With rho >= 1, or rho = 1 within its uncertainty (marginal, as oilc eig says), there are no
    // converged offsets: exit 1 like a failed check.
    const bool converges = c.converges();
    if (o->json) {
      std::cout << fixed_point_json(m, o->force, o->mass, c).dump(2) << "\n";
    } else {
      print_fixed_points(std::cout, m, o->force, c);
    }
    return converges ? 0 : 1;
  };
}

}  // namespace oilc::cli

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
    // With rho >= 1 the learning diverges: (I - A)^-1 c is an equilibrium it never reaches, so
    // there are no converged offsets to print; exit 1 like a failed check.
    const bool converges = c.spectral_radius < 1.0;
    if (o->json) {
      nlohmann::json j = fixed_point_json(m, o->force, o->mass, c);
      j["converges"] = converges;
      if (!converges) j["note"] = "rho >= 1: the learning diverges; the offsets are an unstable equilibrium, not a limit";
      std::cout << j.dump(2) << "\n";
    } else if (converges) {
      print_fixed_points(std::cout, m, o->force, c);
    } else {
      std::cout << "oilc fixed-point: rho = " << c.spectral_radius
                << " >= 1: the learning diverges, there are no converged VRP offsets\n";
    }
    return converges ? 0 : 1;
  };
}

}  // namespace oilc::cli

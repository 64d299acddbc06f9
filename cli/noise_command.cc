#include <iostream>

#include "analysis/fixed_point.h"
#include "analysis/noise.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "reports/noise_output.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_noise(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    double sigma = 1e-3;
    double force = 0.0;
    double mass = defaults::kMass;
    double impulse_std = 0.0;
    double cop_std = 0.0;
    double noise_position = 0.0;
    double noise_velocity = 0.0;
    std::string route = "auto";
    bool json = false, run_anyway = false;  // --force
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  app.add_option("--sigma", o->sigma, "std of the white noise on the learner's error signal, per update [m]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--force-lateral", o->force, "constant lateral force on the CoM: the repetitive part [N]")
      ->check(CLI::Range(-2000.0, 2000.0))
      ->capture_default_str();
  app.add_option("--mass", o->mass, "robot mass [kg]")->check(CLI::Range(1e-3, 1e5))->capture_default_str();
  app.add_option(
         "--touchdown-impulse-std", o->impulse_std,
         "std of a random lateral impulse at every touchdown, a pulse over one waypoint interval [N s]")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option(
         "--cop-offset-std", o->cop_std,
         "std of a random lateral CoP offset drawn anew at every footstep, held over its SS phase [m]")
      ->check(CLI::Range(0.0, 0.1))
      ->capture_default_str();
  app.add_option("--noise-position", o->noise_position,
                 "dcm-model: std of a white CoM position noise per control sample, before the low-pass "
                 "filters [m] (needs --measurement dcm-model --sample-time S)")
      ->check(CLI::Range(0.0, 0.1))
      ->capture_default_str();
  app.add_option("--noise-velocity", o->noise_velocity,
                 "dcm-model: std of a white CoM velocity noise per control sample, before the low-pass "
                 "filters [m/s]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--route", o->route,
                 "Lyapunov route: auto | dense (Smith doubling) | iterative (step recursion)")
      ->check(CLI::IsMember({"auto", "dense", "iterative"}))
      ->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  add_force_option(app, o->run_anyway);
  return [o]() {
    const IterationModel m = o->model.model();
    NoiseOptions no;
    no.sigma = o->sigma;
    no.disturbance = disturbance_of_force(o->force, m.b, o->mass);
    no.touchdown_impulse_std = o->impulse_std;
    no.mass = o->mass;
    no.cop_offset_std = o->cop_std;
    no.sensor_position_std = o->noise_position;
    no.sensor_velocity_std = o->noise_velocity;
    no.method = o->route == "dense"       ? NoiseMethod::kDense
                : o->route == "iterative" ? NoiseMethod::kIterative
                                          : NoiseMethod::kAuto;
    require_feasible(noise_cost(m, no), "--waypoints", o->run_anyway, std::cerr, "oilc noise");
    const NoiseStatistics s = noise_statistics(m, no);
    if (o->json) {
      std::cout << noise_json(m, o->force, o->mass, s).dump(2) << "\n";
    } else {
      print_noise(std::cout, m, o->force, s);
    }
    return 0;
  };
}

}  // namespace oilc::cli

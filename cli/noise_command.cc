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
    // The defaults are NoiseOptions' (and no push).
    double sigma = NoiseOptions{}.sigma;
    double force = kDefaultNoiseForce;
    double mass = NoiseOptions{}.mass;
    double impulse_std = NoiseOptions{}.touchdown_impulse_std;
    double cop_std = NoiseOptions{}.cop_offset_std;
    double noise_position = NoiseOptions{}.sensor_position_std;
    double noise_velocity = NoiseOptions{}.sensor_velocity_std;
    std::string route = kNoiseRouteChoices[0];
    bool json = false, run_anyway = false;  // --force
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  app.add_option("--sigma", o->sigma, "std of the white noise on the learner's error signal, per update [m]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--force-lateral", o->force, "constant lateral force on the CoM: the repetitive part [N]")
      ->check(CLI::Range(-kMaxNoiseForce, kMaxNoiseForce))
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
      ->check(CLI::IsMember(kNoiseRouteChoices))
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
    no.method = parse_noise_method("--route", o->route);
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

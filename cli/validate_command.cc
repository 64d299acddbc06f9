// oilc validate: the prediction of the learning rate from a short log, checked against a long
// walk on the point mass or the humanoid (docs/validation.md).
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "humanoid/humanoid_config.h"
#include "humanoid/humanoid_simulation.h"
#include "io/input_file.h"
#include "model/simulation_config.h"
#include "reports/validation_output.h"
#include "sweeps/progress.h"
#include "sweeps/validation.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_validate(CLI::App& app) {
  struct Opts {
    std::string plant = "point-mass";
    std::string gains;
    std::vector<std::string> sets, gains_sets;
    ValidationSpec spec;
    bool json = false, quiet = false, force = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--plant", o->plant,
                 "point-mass, or humanoid (the multi-body robot in DART, docs/humanoid.md)")
      ->capture_default_str();
  app.add_option("--gains", o->gains, "gains file: walking timing, model, learning gains, measurement")
      ->required();
  app.add_option("--set", o->sets,
                 "KEY=VALUE of the plant's simulation keys (`oilc keys --plant P`), e.g. "
                 "humanoid.mass_errors=none or disturbance.force_lateral=30; repeatable");
  app.add_option("--gains-set", o->gains_sets,
                 "KEY=VALUE over the gains file's keys, e.g. learning.kl_lateral=0.4; repeatable");
  app.add_option("--iterations", o->spec.iterations, "iterations of the long walk the rate is measured on")
      ->capture_default_str();
  app.add_option("--log-iterations", o->spec.log_iterations,
                 "iterations of the log, from the start, that the fit reads")
      ->capture_default_str();
  app.add_option("--sigmas", o->spec.sigmas, "width of the fit's uncertainty box [standard deviations]")
      ->capture_default_str();
  app.add_option("--max-delay", o->spec.max_delay, "delays the fit tries, 0..K (K >= 1) [control samples]")
      ->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_force_option(app, o->force);
  return [o, &app]() {
    const PlantKind plant = parse_plant("--plant", o->plant);
    validate(o->spec);
    GainsFile gains = load_gains_file(app, o->gains);
    set_assignments(gains.keys, o->gains_sets, "--gains-set");
    ParameterSet sim(plant == PlantKind::kHumanoid ? humanoid::humanoid_parameters()
                                                   : simulation_parameters());
    apply_gains_to_simulation(gains.keys, sim, plant == PlantKind::kPointMass);
    refuse_gains_keys(o->sets);
    set_assignments(sim, o->sets, "--set");
    const SimulationConfig config = load_simulation_config(sim);
    const Plant runner = plant == PlantKind::kHumanoid
                             ? humanoid::humanoid_plant(humanoid::to_humanoid_settings(sim), config)
                             : point_mass_plant(config);
    SimulationConfig sized = config;
    sized.walk.iterations = o->spec.iterations;
    SimulationOptions costed;
    costed.record_trajectory = true;
    require_feasible(simulation_cost(sized, costed, plant), "--iterations", o->force, estimate_log(o->quiet),
                     "oilc validate");
    std::unique_ptr<Progress> progress;
    if (!o->quiet) {
      o->spec.progress = [&progress](long done, long total) {
        if (!progress)
          progress = std::make_unique<Progress>(std::cerr, "oilc validate (control ticks)", total, true);
        progress->set_done(done);
      };
    }
    const ValidationResult r = run_validation(gains.keys, config, runner.run, o->spec);
    if (progress) progress->finish();
    if (o->json) {
      std::cout << validation_json(r, plant, o->gains).dump(2) << "\n";
    } else {
      print_validation(std::cout, r, plant, o->gains);
    }
    return r.run.fall ? 1 : 0;
  };
}

}  // namespace oilc::cli

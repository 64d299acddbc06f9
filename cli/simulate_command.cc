#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "analysis/gain_check.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "humanoid/humanoid_config.h"
#include "humanoid/humanoid_simulation.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/errors.h"
#include "model/parameters.h"
#include "model/simulation_config.h"
#include "reports/simulation_output.h"
#include "sweeps/progress.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_simulate(CLI::App& app) {
  struct Opts {
    std::string config;
    std::vector<std::string> sets;
    bool json = false;
    std::string trajectory_csv;
    int decimation = 1;
    bool force = false;
    bool quiet = false;
    std::string plant = "point-mass";
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--plant", o->plant,
                 "point-mass, or humanoid: the multi-body robot in DART (docs/humanoid.md; its keys: "
                 "`oilc keys --plant humanoid`)")
      ->capture_default_str();
  app.add_option("--config", o->config, "YAML file of configuration keys (see `oilc keys`)");
  app.add_option("--set", o->sets, "KEY=VALUE, overrides the file; repeatable");
  app.add_flag("--json", o->json, "print one JSON object instead of the summary");
  app.add_option("--trajectory-csv", o->trajectory_csv, "write the sampled trajectories here");
  app.add_option("--decimation", o->decimation, "keep every k-th sample in the CSV")
      ->check(CLI::Range(1, 1000000));
  add_force_option(app, o->force);
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  return [o]() {
    const PlantKind plant = parse_plant("--plant", o->plant);
    ParameterSet p(plant == PlantKind::kHumanoid ? humanoid::humanoid_parameters() : simulation_parameters());
    if (!o->config.empty()) load_yaml_file(p, o->config, "--config", true);  // empty: every default
    for (const auto& s : o->sets) p.set_assignment(s);
    SimulationOptions opt;
    opt.record_trajectory = !o->trajectory_csv.empty();
    opt.trajectory_decimation = o->decimation;
    const SimulationConfig config = load_simulation_config(p);
    std::optional<humanoid::HumanoidSettings> robot;
    if (plant == PlantKind::kHumanoid) robot = humanoid::to_humanoid_settings(p);
    if (!o->trajectory_csv.empty()) {
      resolve_output_path(o->trajectory_csv, "--trajectory-csv");  // before the work
      refuse_output_over_input({o->trajectory_csv}, {o->config}, "--trajectory-csv");
    }
    require_feasible(simulation_cost(config, opt, plant), "walking.iterations", o->force,
                     estimate_log(o->quiet), "oilc simulate");
    std::unique_ptr<Progress> progress;  // made at the first call, when the run's length is known
    if (!o->quiet) {
      opt.progress = [&progress](long done, long total) {
        if (!progress)
          progress = std::make_unique<Progress>(std::cerr, "oilc simulate (control ticks)", total, true);
        progress->set_done(done);
      };
    }
    std::optional<humanoid::HumanoidRun> run;
    if (robot) run = humanoid::simulate_humanoid(config, *robot, opt);
    const SimulationResult r = run ? run->simulation : simulate(config, opt);
    if (progress) progress->finish();
    if (run && !o->quiet) humanoid::print_humanoid_timing(std::cerr, *run);
    if (!o->trajectory_csv.empty()) {
      write_file_atomically(
          o->trajectory_csv, [&](std::ostream& os) { write_trajectory_csv(os, r); }, "--trajectory-csv");
    }
    if (o->json) {
      nlohmann::json j = simulation_json(p, r, plant);
      if (run) j["humanoid"] = humanoid::humanoid_run_json(*run);
      std::cout << j.dump(2) << "\n";
    } else {
      print_simulation_summary(std::cout, p, r, plant);
      if (run) humanoid::print_humanoid_run(std::cout, *run);
    }
    return r.fall ? 1 : 0;  // a fall: the walk failed (README, exit statuses)
  };
}

Action add_keys(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  auto gains = std::make_shared<bool>(false);
  auto aliases = std::make_shared<bool>(false);
  auto plant = std::make_shared<std::string>("point-mass");
  app.add_flag("--markdown", *markdown,
               "print the table as Markdown (docs/configuration.md, docs/humanoid.md)");
  app.add_flag(
      "--gains", *gains,
      "the keys of a gains file (check, tune, robust, region --robust, validate) instead of simulate's");
  app.add_flag(
      "--aliases", *aliases,
      "the old names of keys (walk.*, ilc.*, controller.kxi), read for this release, and their keys");
  app.add_option("--plant", *plant,
                 "point-mass (every key), or humanoid: its own keys and defaults, beside those of point-mass")
      ->capture_default_str();
  return [markdown, gains, aliases, plant, &app]() {
    const bool humanoid = parse_plant("--plant", *plant) == PlantKind::kHumanoid;
    if (*aliases) {
      if (*gains || app.count("--plant") > 0)
        throw InputError("--aliases",
                         "lists the old names of every table; give it without --gains and --plant");
      print_alias_table(std::cout, simulation_parameters(), gain_file_parameters(), *markdown);
      return 0;
    }
    if (*gains) {
      if (app.count("--plant") > 0)
        throw InputError("--plant", "--gains lists the keys of a gains file, which do not depend on --plant");
      print_key_table(std::cout, gain_file_parameters(), *markdown, "gains-file key");
      return 0;
    }
    // The humanoid's own: its `humanoid.` keys and the keys whose default it changes.
    std::vector<ParameterSpec> specs;
    for (const auto& s : humanoid ? humanoid::humanoid_parameters() : simulation_parameters()) {
      const bool own =
          s.key.rfind("humanoid.", 0) == 0 || simulation_parameter(s.key).default_value != s.default_value;
      if (!humanoid || own) specs.push_back(s);
    }
    print_key_table(std::cout, specs, *markdown);
    if (humanoid && !*markdown) {
      std::cout << "and every key of `oilc keys` but these, which apply to the point mass only:";
      for (const auto& k : humanoid::point_mass_only_keys()) std::cout << " " << k.key;
      std::cout << "\n";
    }
    return 0;
  };
}

}  // namespace oilc::cli

#include "humanoid/humanoid_simulation.h"
#include "model/simulation_config.h"

#include <iomanip>

#include "humanoid/humanoid_config.h"
#include "model/errors.h"

namespace oilc::humanoid {

HumanoidRun simulate_humanoid(const SimulationConfig& config, const HumanoidSettings& settings,
                              const SimulationOptions& options) {
  if (options.start_at_oilc)
    throw InputError("start_at_oilc", "the humanoid starts standing at the plan's start");
  if (options.learn_at_first_waypoint)
    throw InputError("learn_at_first_waypoint", "needs a plant that can be copied");
  if (options.actuation_at_rest)
    throw InputError("actuation_at_rest", "applies to the point mass's lag and delay");
  const StepPlan plan(config.walk);
  HumanoidPlant plant(settings, plan, config.dt_s, config.walk.gravity, config.disturbances, config.seed);
  SimulationConfig cfg = config;
  cfg.mass = plant.model_mass();
  HumanoidRun run;
  run.robot_mass = plant.model_mass();
  run.mass_moved = plant.mass_moved();
  run.urdf = settings.robot.urdf;
  run.changed_masses = plant.changed_masses();
  for (int side = 0; side < 2; ++side) run.soles[side] = plant.robot().sole[side];
  run.standing_com_offset = plant.true_com() - plant.estimate().com;  // before the walk
  run.simulation = run_closed_loop(cfg, options, plan, plant);
  run.controller_time_per_sample = plant.controller_time_per_sample();
  run.world_time_per_sample = plant.world_time_per_sample();
  run.torque_limited_samples = plant.torque_limited_samples();
  return run;
}

Plant humanoid_plant(const HumanoidSettings& settings, const SimulationConfig& defaults) {
  return {PlantKind::kHumanoid, defaults, [settings](const SimulationConfig& c, const SimulationOptions& o) {
            return simulate_humanoid(c, settings, o).simulation;
          }};
}

Plant default_humanoid_plant() {
  const ParameterSet p(humanoid_parameters());
  return humanoid_plant(to_humanoid_settings(p), to_simulation_config(p));
}

nlohmann::json humanoid_run_json(const HumanoidRun& run) {
  nlohmann::json masses = nlohmann::json::array();
  for (const LinkMass& m : run.changed_masses)
    masses.push_back({{"link", m.link}, {"model", m.model}, {"simulated", m.simulated}});
  nlohmann::json soles = nlohmann::json::array();
  for (const Sole& sole : run.soles) {
    soles.push_back({{"length", sole.length},
                     {"width", sole.width},
                     {"centre", {sole.center.x(), sole.center.y(), sole.center.z()}}});
  }
  const Eigen::Vector3d& o = run.standing_com_offset;
  return {{"urdf", run.urdf},
          {"mass_moved", run.mass_moved},
          {"changed_masses", masses},
          {"soles", soles},
          {"standing_com_offset", {o.x(), o.y(), o.z()}},
          {"torque_limited_samples", run.torque_limited_samples},
          {"controller_time_per_sample", run.controller_time_per_sample},
          {"world_time_per_sample", run.world_time_per_sample},
          {"units",
           {{"mass_moved", "kg"},
            {"changed_masses", "kg"},
            {"soles", "m"},
            {"standing_com_offset", "m"},
            {"controller_time_per_sample", "s"},
            {"world_time_per_sample", "s"}}}};
}

void print_humanoid_run(std::ostream& out, const HumanoidRun& run) {
  const std::ios::fmtflags flags = out.flags();
  out << std::fixed << std::setprecision(2) << "  humanoid: " << run.urdf << "\n  " << run.mass_moved
      << " kg moved between links, " << run.torque_limited_samples << " samples with a torque at its limit\n";
  out.flags(flags);
}

void print_humanoid_timing(std::ostream& out, const HumanoidRun& run) {
  const std::ios::fmtflags flags = out.flags();
  out << std::fixed << std::setprecision(1) << "oilc simulate: " << run.simulation.simulated_time
      << " s simulated in " << run.simulation.wall_time << " s (" << std::setprecision(2)
      << run.real_time_factor() << " x real time; " << std::setprecision(0)
      << 1e6 * run.controller_time_per_sample << " us controller, " << 1e6 * run.world_time_per_sample
      << " us DART per sample)\n";
  out.flags(flags);
}

}  // namespace oilc::humanoid

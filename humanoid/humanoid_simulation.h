#pragma once
// `oilc simulate --plant humanoid` (docs/humanoid.md): the closed loop of model/simulator.h --
// step plan, the online learner of Algorithm 1, the DCM controller (3.3), the commanded force
// (2.5), the three VRP measurements -- with the multi-body humanoid as the plant.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "humanoid/humanoid_plant.h"
#include "model/simulator.h"

namespace oilc::humanoid {

struct HumanoidRun {
  SimulationResult simulation;             /**< as for the point mass; `fall` set if the robot fell */
  double robot_mass = 0.0;                 /**< total mass, the URDF's and the simulated robot's [kg] */
  double mass_moved = 0.0;                 /**< mass the table moved between links [kg] */
  long torque_limited_samples = 0;         /**< control samples with a joint torque at its URDF limit */
  double controller_time_per_sample = 0.0; /**< wall time of the whole-body controller [s] */
  double world_time_per_sample = 0.0;      /**< wall time of DART's world step [s] */
  std::string urdf;                        /**< the robot read */
  std::vector<LinkMass> changed_masses;    /**< the mass table as applied */
  Sole soles[2];                           /**< the contact geometry read from the URDF (kLeft, kRight) */
  /// The simulated robot's CoM minus the controller's estimate, standing at the start [m].
  Eigen::Vector3d standing_com_offset = Eigen::Vector3d::Zero();
  /// Simulated time over the closed loop's wall time [-].
  double real_time_factor() const {
    return simulation.wall_time > 0.0 ? simulation.simulated_time / simulation.wall_time : 0.0;
  }
};

/// Runs the walk of `config` on the humanoid of `settings`, standing at the plan's start. The
/// DCM controller uses the URDF's mass (config.mass is replaced by it). InputError for options
/// that need a prescribed initial state or a copy of the plant (start_at_oilc,
/// learn_at_first_waypoint, actuation_at_rest), and for the keys the plant refuses.
HumanoidRun simulate_humanoid(const SimulationConfig& config, const HumanoidSettings& settings,
                              const SimulationOptions& options = {});

/// The humanoid of `settings` as a Plant, with `defaults` as its configuration (the humanoid's
/// keys' defaults, or what the user set).
Plant humanoid_plant(const HumanoidSettings& settings, const SimulationConfig& defaults);
/// The humanoid with every key at its default (Atlas, Table A.1): the report's and the claims'.
Plant default_humanoid_plant();

/// The humanoid's own figures: urdf, mass_moved [kg], the changed link masses ({link, model,
/// simulated} [kg]), the soles (length, width, centre in the foot frame [m]), the standing CoM
/// offset [m], torque_limited_samples, and the wall time per control sample of the controller
/// and of DART's step [s].
nlohmann::json humanoid_run_json(const HumanoidRun& run);
void print_humanoid_run(std::ostream& out, const HumanoidRun& run);
/// The wall time and the real-time factor (this machine's, so on stderr: not part of the result).
void print_humanoid_timing(std::ostream& out, const HumanoidRun& run);

}  // namespace oilc::humanoid

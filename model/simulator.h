#pragma once
// Closed-loop point-mass simulation of DCM walking with an online VRP learner (docs/model.md):
// step plan -> learner (Algorithm 1) -> DCM controller (3.3) -> commanded force (2.5) ->
// contacts with model errors -> point mass with disturbances -> VRP measurement -> learner.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "model/defaults.h"
#include "model/learner.h"
#include "model/plant.h"
#include "model/step_plan.h"
#include "model/walking_plant.h"

namespace oilc {

enum class LearnerKind { kVrpOilc, kPreviousIteration };

struct SimulationConfig {
  WalkParameters walk;
  bool ilc_enabled = true;
  LearnerKind learner = LearnerKind::kVrpOilc;
  LearnerGains gains;
  ErrorSignal signal = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  int q_filter = 0; /**< Q-filter half-width w of the learner (learning.q_filter) [waypoints] */
  double dt_ilc = defaults::kIlcInterval; /**< ILC update interval [s] */
  double dt_s = defaults::kSampleTime;    /**< control and simulation sampling time [s] */
  double kxi = defaults::kDcmGain;        /**< DCM gain [1/s] */
  double mass = defaults::kMass;          /**< model mass [kg] */
  ModelErrors model_errors;
  Disturbances disturbances;
  MeasurementSettings measurement;
  unsigned seed = 1; /**< seed of every random source (noise, impulses) */
  /// Pre-learned Delta V(theta*) in the frame G_0, one per waypoint of iteration 0 (3.11);
  /// empty: V_l starts as V_d (docs/prelearning.md).
  std::vector<Eigen::Vector2d> prelearned;
};

struct SimulationOptions {
  bool record_trajectory = false;
  int trajectory_decimation = 1; /**< keep every k-th sample */
  bool record_waypoints = false;
  /// Start at the beginning of iteration 0 in a prescribed state instead of standing at t = 0.
  bool start_at_oilc = false;
  Eigen::Vector2d initial_dcm_offset = Eigen::Vector2d::Zero(); /**< xi - xi_d [m] */
  std::vector<Eigen::Vector2d> initial_deviations;              /**< v_l - v_d of waypoints 0..n-1 [m] */
  /// With a Q-filter of half-width w: the offsets of waypoints -w..-1 it reads (empty: zero) [m].
  std::vector<Eigen::Vector2d> initial_history;
  bool learn_at_first_waypoint = false;
  /// Start the actuation lag and delay line at rest rather than at the first commanded force.
  bool actuation_at_rest = false;
  /// Stop at the start of this OILC iteration (< 0: run the whole plan).
  int stop_after_iterations = -1;
  /// Called with (ticks done, ticks in the run) every `progress_ticks` control ticks and once at
  /// the end; empty: not called. For progress lines of long runs (the CLI's sweeps/progress.h).
  std::function<void(long done, long total)> progress;
  long progress_ticks = 10000;
};

struct TrajectoryRow {
  double t;                                              /**< [s] */
  Eigen::Vector3d v_d, v_l, v_c, v_m, xi_d, xi_l, xi, x; /**< [m] */
};

/// Deviations from the original reference at one waypoint instant [m].
struct WaypointRow {
  long index;                /**< waypoint counted from the start of iteration 0 */
  double t;                  /**< [s] */
  Eigen::Vector2d measured;  /**< v_m - v_d */
  Eigen::Vector2d commanded; /**< v_c - v_d */
  Eigen::Vector2d learned;   /**< v_l - v_d */
  Eigen::Vector2d dcm;       /**< xi - xi_d */
  /// v_m - v_d and v_c - v_d of the sample the learner learned from at this instant (the last
  /// one before it, t - dt_s): the left limits the lifted model's m_k and c_k stand for.
  Eigen::Vector2d measured_before;
  Eigen::Vector2d commanded_before;
};

/// Average VRP errors of one iteration, (3.14) and (3.15) [m]; 2-D norm and the components
/// along the sagittal and lateral axes of the iteration's frame.
struct IterationErrors {
  int index = 0;
  double e_m = 0, e_c = 0;
  double e_m_sagittal = 0, e_m_lateral = 0, e_c_sagittal = 0, e_c_lateral = 0;
  /// (3.14) with the VRP of the true total force, whatever the configured measurement sees.
  double e_true = 0;
};

struct SimulationResult {
  std::vector<IterationErrors> iterations;
  std::vector<TrajectoryRow> trajectory;
  std::vector<WaypointRow> waypoints;
  int waypoints_per_iteration = 0;
  long ticks = 0;
  double simulated_time = 0.0;                                /**< [s] */
  Eigen::Vector2d final_dcm_offset = Eigen::Vector2d::Zero(); /**< xi - xi_d at the end [m] */
  std::vector<Eigen::Vector2d> final_deviations;              /**< v_l - v_d of the next iteration [m] */
  /// With a Q-filter of half-width w: the offsets of its last w waypoints, which the filter
  /// reads in the next iteration (the lifted state's history, docs/lifted-model.md) [m].
  std::vector<Eigen::Vector2d> final_history;
  double max_dcm_error = 0.0; /**< max |xi - xi_ref| over the run [m] */
  /// The plant fell: the run ended then, and `iterations` holds the iterations completed before.
  std::optional<Fall> fall;
  double robot_mass = 0.0; /**< the simulated robot's total mass [kg] */
  double wall_time = 0.0;  /**< seconds the closed loop took on this machine [s] */
};

/// Validates the configuration (InputError naming the key) and runs it on the point mass.
SimulationResult simulate(const SimulationConfig& config, const SimulationOptions& options = {});

/// The closed loop of simulate() on any plant, from the plant's present state at the first
/// simulated tick (the caller puts it there): step plan -> learner -> DCM controller (3.3) ->
/// commanded force (2.5) with the model mass config.mass -> plant -> VRP measurement -> learner.
/// The loop ends early when the plant reports a fall. Options that look one sample ahead
/// (learn_at_first_waypoint) need a plant that can be copied (InputError otherwise).
SimulationResult run_closed_loop(const SimulationConfig& config, const SimulationOptions& options,
                                 const StepPlan& plan, WalkingPlant& plant);

/// Runs a walk on some plant.
using PlantRunner = std::function<SimulationResult(const SimulationConfig&, const SimulationOptions&)>;

/// A plant as the layers above the model see it (the humanoid's library stays out of them): its
/// kind, its default configuration (the defaults of its keys, e.g. the humanoid's model.b) and
/// how to run a walk on it.
struct Plant {
  PlantKind kind = PlantKind::kPointMass;
  SimulationConfig defaults;
  PlantRunner run;
};

/// The point mass as a Plant (simulate()), with `defaults` as its configuration.
Plant point_mass_plant(const SimulationConfig& defaults = {});

/// n = T_iter / dt_ILC, checked to be an integer (InputError otherwise).
int waypoints_per_iteration(const SimulationConfig& config);

}  // namespace oilc

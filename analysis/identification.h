#pragma once
// The closed-loop simulator as a third route to the lifted model: standing still (constant
// desired VRP), one learned waypoint every T_iter / n seconds, lateral axis.
//  - identified_iteration_matrix: A column by column, from one simulated iteration per unit
//    perturbation of the state (the closed loop is linear, so this is exact up to the
//    simulator's time discretisation, O(dt_s));
//  - simulated_fixed_point: the simulation run until the learned waypoints stop moving.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "analysis/fixed_point.h"
#include "model/defaults.h"
#include "model/simulator.h"

namespace oilc {

struct StandingExperiment {
  int n = 1;                /**< waypoints per iteration */
  double t_iter = 2.4;      /**< iteration duration [s] */
  double b = defaults::kTimeConstant;  /**< [s] */
  double kxi = defaults::kDcmGain;     /**< [1/s] */
  double mass = defaults::kMass;       /**< [kg] */
  double kf_ss = 1.0, kf_ds = 1.0;  /**< forgetting factor in the SS / DS part of the iteration */
  double kl = 1.0;          /**< learning gain (lateral) */
  ErrorSignal mode = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  double dt_s = 1e-3;       /**< simulation step; T_iter / n must be a multiple of it [s] */
  /// Share of DS in the iteration: T_DS = ds_share T_iter / 2 (thesis: 0.3 of 1.2 s = 0.25).
  double ds_share = 0.25;
  ModelErrors errors;              /**< the plant's errors (none: the learner's model) */
  MeasurementSettings measurement; /**< the learner's VRP measurement (noise is switched off) */
};

/// The simulation configuration of the experiment for `iterations` learning iterations.
SimulationConfig standing_configuration(const StandingExperiment& e, int iterations);

/// The per-waypoint gains the numeric builder needs for the same SS/DS pattern.
std::vector<WaypointGains> standing_gains(const StandingExperiment& e);

/// A from n+1 simulations of one iteration each, (n+1) x (n+1), state (x, u_0..u_{n-1}).
/// Each starts with the CoM at rest on its reference (only the DCM offset in its velocity)
/// and the actuation at rest; with model errors, whose further states the simulation keeps
/// internally, this is the projection of the full iteration map onto (x, u). With
/// `iterations` > 1 the simulations run that many iterations: the projection of A^iterations.
Eigen::MatrixXd identified_iteration_matrix(const StandingExperiment& e, int iterations = 1);

struct SimulatedFixedPoint {
  VrpOffsets first_waypoint;     /**< at the first waypoint of the last iteration */
  std::vector<VrpOffsets> per_waypoint;
  int iterations = 0;            /**< simulated until the change fell below the tolerance */
  double last_change = 0.0;      /**< max |change| of the waypoint offsets in the last iteration [m] */
  bool converged = false;
};

/// Runs the experiment under a constant lateral force [N] until the offsets at the waypoint
/// instants change by less than `tolerance` [m] between iterations (or max_iterations).
SimulatedFixedPoint simulated_fixed_point(const StandingExperiment& e, double force_lateral,
                                          double tolerance = 1e-10, int max_iterations = 2000);

struct IterationModel;

/// The converged lateral VRP offsets at the first waypoint instant by every route that applies.
struct FixedPointComparison {
  double d = 0.0;                          /**< VRP disturbance -b^2 F / m [m] */
  double spectral_radius = 0.0;
  std::optional<VrpOffsets> closed_form;   /**< (3.72)/(3.73): n = 1, constant gains */
  VrpOffsets lifted;                       /**< (I - A)^{-1} c */
  std::optional<VrpOffsets> sparse;        /**< periodic steady state (analysis terminal) */
  std::optional<SimulatedFixedPoint> simulated;
  double simulation_dt = 0.0;              /**< [s] */
  std::string simulation_note;
};

/// Standing still under a constant lateral force [N] on a robot of `mass` [kg]; the simulation
/// uses the largest step <= max_sim_dt that divides T_iter / n.
FixedPointComparison compare_fixed_points(const IterationModel& m, double force_lateral,
                                          double mass, bool run_simulation = true,
                                          double max_sim_dt = 1e-4);

}  // namespace oilc

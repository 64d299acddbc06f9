#pragma once
// The closed-loop simulator as a third route to the lifted model: standing still (constant
// desired VRP), one learned waypoint every T_iter / n seconds, lateral axis.
//  - identified_iteration_matrix: A column by column, from one simulated iteration per unit
//    perturbation of the state (the closed loop is linear, so this is exact up to the
//    simulator's time discretisation, O(dt_s));
//  - identified_planar_iteration_matrix: the same on both axes, with per-axis learning gains and
//    turning, standing or walking (then by differences from an unperturbed run);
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
  int n = 1;                          /**< waypoints per iteration */
  double t_iter = 2.4;                /**< iteration duration [s] */
  double b = defaults::kTimeConstant; /**< [s] */
  double kxi = defaults::kDcmGain;    /**< [1/s] */
  double mass = defaults::kMass;      /**< [kg] */
  double kf_ss = 1.0, kf_ds = 1.0;    /**< forgetting factor in the SS / DS part of the iteration */
  double kl = 1.0;                    /**< learning gain (lateral) */
  ErrorSignal mode = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  double dt_s = 1e-3; /**< simulation step; T_iter / n must be a multiple of it [s] */
  /// Share of DS in the iteration: T_DS = ds_share T_iter / 2 (thesis: 0.3 of 1.2 s = 0.25).
  double ds_share = 0.25;
  int q_filter = 0;                /**< the learner's Q-filter half-width (learning.q_filter) [waypoints] */
  ModelErrors errors;              /**< the plant's errors (none: the learner's model) */
  MeasurementSettings measurement; /**< the learner's VRP measurement (noise is switched off) */
};

/// The simulation configuration of the experiment for `iterations` learning iterations.
SimulationConfig standing_configuration(const StandingExperiment& e, int iterations);

/// The per-waypoint gains the numeric builder needs for the same SS/DS pattern.
std::vector<WaypointGains> standing_gains(const StandingExperiment& e);

/// A from n+1 simulations of one iteration each, (n+1) x (n+1), state (x, u_0..u_{n-1}); with
/// a Q-filter of half-width w, n+1+w simulations and the history u_{-w}..u_{-1} last.
/// Each starts with the CoM at rest on its reference (only the DCM offset in its velocity)
/// and the actuation at rest; with model errors, whose further states the simulation keeps
/// internally, this is the projection of the full iteration map onto (x, u). With
/// `iterations` > 1 the simulations run that many iterations: the projection of A^iterations.
Eigen::MatrixXd identified_iteration_matrix(const StandingExperiment& e, int iterations = 1);

/// Both axes: per-axis learning gains k_l,sa != k_l,la in the frame of each iteration, and
/// turning by Delta alpha per iteration. Standing still (every VRP waypoint at one point) or,
/// with a step length or a foot separation, a walk on the step plan.
struct PlanarExperiment {
  StandingExperiment base;      /**< timing, plant, k_f, mode, terminal, dt_s (its kl is unused) */
  double kl_sagittal = 1.0;     /**< learning gain along the iteration frame's x axis */
  double kl_lateral = 1.0;      /**< learning gain along its y axis */
  double turn_angle = 0.0;      /**< Delta alpha per iteration [rad] */
  double step_length = 0.0;     /**< sagittal advance per step [m]; 0 with no separation: standing */
  double foot_separation = 0.0; /**< [m] */
};

/// The simulation configuration of the planar experiment for `iterations` iterations.
SimulationConfig planar_configuration(const PlanarExperiment& e, int iterations);

/// The planar A, 2(n+1) x 2(n+1), state (x_x, x_y, u_0x, u_0y, ..., u_{n-1,x}, u_{n-1,y}),
/// from 2(n+1) + 1 simulations: one per unit perturbation of a state component (both axes of
/// the DCM offset and of every learned offset) minus an unperturbed run (the closed loop is
/// affine; on a walk the unperturbed run learns as well). The start is expressed in the frame
/// G_0 (the world), the result after `iterations` iterations in the frame of the iteration
/// reached, G_iterations: the map that is A^iterations of the lifted planar builder (which
/// maps the frame of one iteration into the next). Starts as identified_iteration_matrix.
Eigen::MatrixXd identified_planar_iteration_matrix(const PlanarExperiment& e, int iterations = 1);

struct SimulatedFixedPoint {
  VrpOffsets first_waypoint; /**< at the first waypoint of the last iteration */
  std::vector<VrpOffsets> per_waypoint;
  int iterations = 0;       /**< simulated until the change fell below the tolerance */
  double last_change = 0.0; /**< max |change| of the waypoint offsets in the last iteration [m] */
  bool converged = false;
};

/// Runs the experiment under a constant lateral force [N] until the offsets at the waypoint
/// instants change by less than `tolerance` [m] between iterations (or max_iterations).
SimulatedFixedPoint simulated_fixed_point(const StandingExperiment& e, double force_lateral,
                                          double tolerance = 1e-10, int max_iterations = 2000);

struct IterationModel;

/// The converged lateral VRP offsets at the first waypoint instant by every route that applies.
struct FixedPointComparison {
  double d = 0.0; /**< VRP disturbance -b^2 F / m [m] */
  double spectral_radius = 0.0;
  /// rho = 1 within its numerical uncertainty (spectral_radius_estimate, the rule of `oilc eig`):
  /// neither converging nor diverging, and no offsets are computed (I - A is singular or nearly so).
  bool marginal = false;
  double rho_uncertainty = 0.0; /**< of spectral_radius where it was computed (near 1), else NaN */
  /// The learning converges to the offsets: rho < 1 and not marginal.
  bool converges() const { return spectral_radius < 1.0 && !marginal; }
  std::optional<VrpOffsets> closed_form; /**< (3.72)/(3.73): n = 1, constant gains */
  VrpOffsets lifted;                     /**< (I - A)^{-1} c */
  std::optional<VrpOffsets> sparse;      /**< periodic steady state (analysis terminal) */
  std::optional<SimulatedFixedPoint> simulated;
  double simulation_dt = 0.0; /**< [s] */
  std::string simulation_note;
};

/// The defaults of `oilc fixed-point` and of the Python keywords: one waypoint per iteration (the
/// closed form's case) and the largest simulation step [s].
inline constexpr int kFixedPointWaypoints = 1;
inline constexpr double kDefaultFixedPointSimDt = 1e-4;

/// The checks of compare_fixed_points' inputs, before any work (InputError naming the flag).
void validate_fixed_point_inputs(const IterationModel& m, double force_lateral, double mass,
                                 bool run_simulation, double max_sim_dt);

/// Standing still under a constant lateral force [N] on a robot of `mass` [kg]; the simulation
/// uses the largest step <= max_sim_dt that divides T_iter / n. A marginal rho returns no offsets
/// (the fields of the routes are left empty).
FixedPointComparison compare_fixed_points(const IterationModel& m, double force_lateral, double mass,
                                          bool run_simulation = true,
                                          double max_sim_dt = kDefaultFixedPointSimDt);

}  // namespace oilc

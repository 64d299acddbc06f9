#include "analysis/identification.h"

#include <cmath>
#include <sstream>

#include "analysis/mismatch_model.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/geometry.h"
#include "model/limits.h"
#include "model/parameters.h"

namespace oilc {

SimulationConfig standing_configuration(const StandingExperiment& e, int iterations) {
  require_int_in_range("waypoints", e.n, 1, limits::kMaxIdentifiedWaypoints);
  require_positive("t_iter", e.t_iter, "s");
  require_in_range("ds_share", e.ds_share, 0.01, 0.99);
  SimulationConfig c;
  c.walk.double_support = e.ds_share * e.t_iter / 2.0;
  c.walk.single_support = e.t_iter / 2.0 - c.walk.double_support;
  c.walk.step_length = 0.0;
  c.walk.step_lateral = 0.0;
  c.walk.foot_separation = 0.0;        // every VRP waypoint at the same point: standing still
  c.walk.iterations = iterations + 2;  // learning stops four phases before the end
  c.walk.start_transfer = c.walk.double_support;
  c.walk.stand_hold = 0.0;
  c.walk.b = e.b;
  c.kxi = e.kxi;
  c.mass = e.mass;
  c.gains.kf_single_support = e.kf_ss;
  c.gains.kf_double_support = e.kf_ds;
  c.gains.kl_sagittal = e.kl;
  c.gains.kl_lateral = e.kl;
  c.signal = e.mode;
  c.terminal = e.terminal;
  c.q_filter = e.q_filter;
  c.dt_ilc = e.t_iter / e.n;
  c.dt_s = e.dt_s;
  c.model_errors = e.errors;
  c.measurement = e.measurement;
  c.measurement.noise_position = 0.0;
  c.measurement.noise_velocity = 0.0;
  return c;
}

std::vector<WaypointGains> standing_gains(const StandingExperiment& e) {
  const std::vector<bool> ss = single_support_pattern(e.n, e.t_iter, e.ds_share);
  std::vector<WaypointGains> g(static_cast<size_t>(e.n));
  for (int j = 0; j < e.n; ++j)
    g[static_cast<size_t>(j)] = {ss[static_cast<size_t>(j)] ? e.kf_ss : e.kf_ds, e.kl};
  return g;
}

namespace {

// One run of an identification: from the start of OILC with the actuation at rest, learning from
// the first waypoint, for `iterations` iterations, every learned offset zero until perturbed.
SimulationOptions perturbation_run(int n, int q_filter, int iterations) {
  SimulationOptions o;
  o.start_at_oilc = true;
  o.learn_at_first_waypoint = true;
  o.stop_after_iterations = iterations;
  o.actuation_at_rest = true;
  o.initial_deviations.assign(static_cast<size_t>(n), Eigen::Vector2d::Zero());
  o.initial_history.assign(static_cast<size_t>(q_filter), Eigen::Vector2d::Zero());
  return o;
}

// The offset of logical state block `slot` >= 1 (u_0..u_{n-1}, then the Q-filter's history).
Eigen::Vector2d& offset_entry(SimulationOptions& o, int n, int slot) {
  return slot <= n ? o.initial_deviations[static_cast<size_t>(slot - 1)]
                   : o.initial_history[static_cast<size_t>(slot - 1 - n)];
}
const Eigen::Vector2d& offset_entry(const SimulationResult& r, int n, int slot) {
  return slot <= n ? r.final_deviations[static_cast<size_t>(slot - 1)]
                   : r.final_history[static_cast<size_t>(slot - 1 - n)];
}

}  // namespace

Eigen::MatrixXd identified_iteration_matrix(const StandingExperiment& e, int iterations) {
  require_int_in_range("iterations", iterations, 1, 10000);
  const SimulationConfig c = standing_configuration(e, iterations);
  const int n = e.n, dim = n + 1 + e.q_filter;
  const double amplitude = 0.01;  // [m]; the closed loop is linear, any size gives the same A
  Eigen::MatrixXd A(dim, dim);
  for (int col = 0; col < dim; ++col) {
    SimulationOptions o = perturbation_run(n, e.q_filter, iterations);
    if (col == 0) {
      o.initial_dcm_offset = {0.0, amplitude};
    } else {
      offset_entry(o, n, col) = {0.0, amplitude};
    }
    const SimulationResult r = simulate(c, o);
    A(0, col) = r.final_dcm_offset.y() / amplitude;
    for (int slot = 1; slot < dim; ++slot) A(slot, col) = offset_entry(r, n, slot).y() / amplitude;
  }
  return A;
}

SimulationConfig planar_configuration(const PlanarExperiment& e, int iterations) {
  require_finite("turn_angle", e.turn_angle);
  require_finite("step_length", e.step_length);
  require_finite("foot_separation", e.foot_separation);
  SimulationConfig c = standing_configuration(e.base, iterations);
  c.gains.kl_sagittal = e.kl_sagittal;
  c.gains.kl_lateral = e.kl_lateral;
  c.walk.turn_angle = e.turn_angle;
  c.walk.step_length = e.step_length;
  c.walk.foot_separation = e.foot_separation;
  return c;
}

Eigen::MatrixXd identified_planar_iteration_matrix(const PlanarExperiment& e, int iterations) {
  require_int_in_range("iterations", iterations, 1, 10000);
  const SimulationConfig c = planar_configuration(e, iterations);
  const int n = e.base.n;
  const int dim = 2 * (n + 1 + e.base.q_filter);
  const double amplitude = 0.01;  // [m]; the closed loop is affine, any size gives the same A
  // The frame G_k of iteration k has heading k Delta alpha (the step plan turns by half of it
  // per step and gives every phase of an iteration its frame's heading).
  const Eigen::Matrix2d to_frame = rotation(iterations * e.turn_angle).transpose();
  auto run = [&](int component) {  // component < 0: the unperturbed run
    SimulationOptions o = perturbation_run(n, e.base.q_filter, iterations);
    if (component >= 0) {
      const int axis = component % 2, slot = component / 2;
      if (slot == 0) {
        o.initial_dcm_offset[axis] = amplitude;
      } else {
        offset_entry(o, n, slot)[axis] = amplitude;
      }
    }
    const SimulationResult r = simulate(c, o);
    Eigen::VectorXd s(dim);
    s.head<2>() = to_frame * r.final_dcm_offset;
    for (int slot = 1; 2 * slot < dim; ++slot) s.segment<2>(2 * slot) = to_frame * offset_entry(r, n, slot);
    return s;
  };
  const Eigen::VectorXd unperturbed = run(-1);
  Eigen::MatrixXd A(dim, dim);
  for (int col = 0; col < dim; ++col) A.col(col) = (run(col) - unperturbed) / amplitude;
  return A;
}

SimulatedFixedPoint simulated_fixed_point(const StandingExperiment& e, double force_lateral, double tolerance,
                                          int max_iterations) {
  require_finite("force_lateral", force_lateral);
  require_int_in_range("max_iterations", max_iterations, 2, 1000000);
  SimulatedFixedPoint out;
  // Simulate in chunks, doubling, until two successive iterations agree.
  int iterations = 16;
  while (true) {
    SimulationConfig c = standing_configuration(e, iterations);
    c.disturbances.force = {0.0, force_lateral};
    SimulationOptions o;
    o.record_waypoints = true;
    o.stop_after_iterations = iterations;
    const SimulationResult r = simulate(c, o);
    const int n = e.n;
    const size_t last = static_cast<size_t>((iterations - 1) * n);
    const size_t prev = static_cast<size_t>((iterations - 2) * n);
    out.per_waypoint.assign(static_cast<size_t>(n), {});
    out.last_change = 0.0;
    for (int k = 0; k < n; ++k) {
      const WaypointRow& a = r.waypoints[last + k];
      const WaypointRow& b = r.waypoints[prev + k];
      out.per_waypoint[static_cast<size_t>(k)] = {a.measured_before.y(), a.commanded_before.y()};
      out.last_change = std::max({out.last_change, std::abs(a.measured_before.y() - b.measured_before.y()),
                                  std::abs(a.commanded_before.y() - b.commanded_before.y())});
    }
    out.first_waypoint = out.per_waypoint.front();
    out.iterations = iterations;
    out.converged = out.last_change < tolerance;
    if (!std::isfinite(out.last_change)) throw NumericalError("simulation diverged");
    if (out.converged || iterations >= max_iterations) return out;
    iterations = std::min(2 * iterations, max_iterations);
  }
}

void validate_fixed_point_inputs(const IterationModel& m, double force_lateral, double mass,
                                 bool run_simulation, double max_sim_dt) {
  validate(m);
  require_finite("--force-lateral", force_lateral);
  // The robot's mass within the simulator's key robot.mass (the one home of that range), named
  // as the flag: the simulation would otherwise refuse it as "robot.mass".
  const ParameterSpec& mass_key = simulation_parameter("robot.mass");
  require_in_range("--mass", mass, mass_key.min, mass_key.max, mass_key.unit);
  require_in_range("--sim-dt", max_sim_dt, 1e-6, 0.01, "s");
  if (run_simulation) {
    // The simulation's ILC interval is T_iter / n: inside the range of walking.dt_ilc, named as --t-iter.
    const ParameterSpec& dt_key = simulation_parameter("walking.dt_ilc");
    const double T = m.waypoint_duration();
    if (!(T >= dt_key.min && T <= dt_key.max)) {
      std::ostringstream os;
      os.precision(12);
      os << "the closed-loop simulation needs T_iter / waypoints in " << dt_key.allowed()
         << " (the range of walking.dt_ilc), got " << m.t_iter << " s / " << m.n << " = " << T
         << " s; or pass --no-simulation";
      throw InputError("--t-iter", os.str());
    }
  }
  if (m.needs_plane()) throw InputError("kl-sagittal", "fixed points are computed for one axis");
}

FixedPointComparison compare_fixed_points(const IterationModel& m, double force_lateral, double mass,
                                          bool run_simulation, double max_sim_dt) {
  validate_fixed_point_inputs(m, force_lateral, mass, run_simulation, max_sim_dt);
  FixedPointComparison out;
  out.d = disturbance_of_force(force_lateral, m.b, mass);
  const RadiusEstimate rho = spectral_radius_estimate(m);
  out.spectral_radius = rho.rho;
  out.rho_uncertainty = rho.uncertainty;
  out.marginal = rho.marginal;
  if (out.marginal) {
    if (run_simulation) out.simulation_note = "not simulated: rho = 1 within its uncertainty (marginal)";
    return out;
  }
  const LiftedSpec s = lifted_spec(m);
  if (!m.plant.is_nominal()) {
    // The closed forms and the sparse route know the nominal plant only.
    const MismatchFixedPoint f = mismatch_fixed_point(s, m.plant, out.d);
    out.lifted = {f.measured, f.commanded};
  } else {
    if (m.n == 1 && m.constant_gains()) {
      out.closed_form = closed_form_fixed_point(s.T, m.b, m.kxi, m.kf_ss, m.kl_lateral, m.mode, out.d);
    }
    out.lifted = lifted_fixed_point(s, out.d).per_waypoint.front();
    if (m.terminal == TerminalAnchor::kAnalysis) {
      out.sparse = sparse_periodic_fixed_point(s, out.d).per_waypoint.front();
    }
  }
  if (run_simulation) {
    if (out.spectral_radius >= 1.0) {
      out.simulation_note = "not simulated: rho >= 1, the learning diverges";
    } else {
      StandingExperiment e;
      e.n = m.n;
      e.t_iter = m.t_iter;
      e.b = m.b;
      e.kxi = m.kxi;
      e.mass = mass;
      e.kf_ss = m.kf_ss;
      e.kf_ds = m.kf_ds;
      e.kl = m.kl_lateral;
      e.mode = m.mode;
      e.terminal = m.terminal;
      e.ds_share = m.ds_share;
      e.q_filter = m.q_filter;
      e.errors = {m.plant.mass_error, m.plant.height_error, m.plant.actuation_lag, m.plant.delay_samples};
      e.measurement.kind = m.plant.measurement;
      e.measurement.lowpass_cutoff = m.plant.lowpass_cutoff;
      const double T = m.waypoint_duration();
      // A sampled model is simulated at its own period (the same loop); otherwise finely.
      e.dt_s = m.plant.sample_time > 0.0 ? m.plant.sample_time : T / std::ceil(T / max_sim_dt - 1e-9);
      // Enough iterations for rho^k to fall below 1e-12, within reason.
      const int needed =
          static_cast<int>(std::ceil(std::log(1e-12) / std::log(std::max(out.spectral_radius, 1e-3)))) + 8;
      out.simulated = simulated_fixed_point(e, force_lateral, 1e-11, std::min(std::max(needed, 16), 4000));
      out.simulation_dt = e.dt_s;
      if (!out.simulated->converged) out.simulation_note = "simulation stopped before convergence";
    }
  }
  return out;
}

}  // namespace oilc

#include "model/simulator.h"

#include <cmath>
#include <memory>

#include "model/dcm_controller.h"
#include "model/errors.h"
#include "model/geometry.h"

namespace oilc {
namespace {

void validate(const SimulationConfig& c) {
  require_in_range("sim.dt", c.dt_s, 1e-6, 0.1, "s");
  require_in_range("ilc.dt", c.dt_ilc, 1e-6, 100.0, "s");
  require_in_range("controller.kxi", c.kxi, 1e-6, 1e3, "1/s");
  require_in_range("model.b", c.walk.b, 1e-3, 10.0, "s");
  require_in_range("robot.mass", c.mass, 1e-3, 1e5, "kg");
  require_in_range("ilc.kf_ss", c.gains.kf_single_support, -10.0, 10.0);
  require_in_range("ilc.kf_ds", c.gains.kf_double_support, -10.0, 10.0);
  require_in_range("ilc.kl_sagittal", c.gains.kl_sagittal, -10.0, 10.0);
  require_in_range("ilc.kl_lateral", c.gains.kl_lateral, -10.0, 10.0);
  require_finite("disturbance.force_sagittal", c.disturbances.force.x());
  require_finite("disturbance.force_lateral", c.disturbances.force.y());
  if (c.dt_s > c.dt_ilc * (1.0 + 1e-9)) {
    throw InputError("sim.dt", "must be <= ilc.dt (Definition 3.1.3: dt_ILC >= dt_s)");
  }
  require_whole_multiple("ilc.dt", c.dt_ilc, c.dt_s, "must be an integer multiple of sim.dt");
}

// Rotation into the frame of the current iteration, recomputed only when the heading changes.
class LocalFrame {
 public:
  Eigen::Vector2d to_local(double heading, const Eigen::Vector2d& v) {
    if (heading != heading_) {
      heading_ = heading;
      to_local_ = rotation(heading).transpose();
    }
    return to_local_ * v;
  }

 private:
  double heading_ = 0.0;
  Eigen::Matrix2d to_local_ = Eigen::Matrix2d::Identity();
};

}  // namespace

int waypoints_per_iteration(const SimulationConfig& c) {
  StepPlan plan(c.walk);
  return static_cast<int>(require_whole_multiple("ilc.dt", plan.iteration_duration(), c.dt_ilc,
                                        "T_iter = 2 (T_SS + T_DS) must be an integer multiple of "
                                        "ilc.dt"));
}

SimulationResult simulate(const SimulationConfig& cfg, const SimulationOptions& opt) {
  validate(cfg);
  const StepPlan plan(cfg.walk);
  const double dt = cfg.dt_s;
  const double t_iter = plan.iteration_duration();
  const int n = waypoints_per_iteration(cfg);
  const long tpw = require_whole_multiple("ilc.dt", cfg.dt_ilc, dt, "must be an integer multiple of sim.dt");
  const long ticks_per_iteration = tpw * n;
  const long j_oilc = require_whole_multiple("walk.start_transfer", plan.oilc_start(), dt,
                                    "start transfer + T_DS must be a multiple of sim.dt");
  const double t_end = opt.stop_after_iterations >= 0
                           ? plan.oilc_start() + opt.stop_after_iterations * t_iter
                           : plan.end_time();
  const long j_begin = opt.start_at_oilc ? j_oilc : 0;
  const long j_end = std::lround(t_end / dt);

  const DcmController controller{cfg.walk.b, cfg.kxi};
  PointMassPlant plant(cfg.mass, cfg.walk.b, cfg.walk.gravity, plan.vrp_height(),
                       cfg.model_errors, cfg.disturbances, cfg.seed);
  if (opt.actuation_at_rest) plant.start_actuation_at_rest();
  VrpSensor sensor(cfg.measurement, cfg.mass, cfg.walk.b, cfg.walk.gravity, dt, cfg.seed + 7919u);

  LearnerSettings ls;
  ls.waypoints = n;
  ls.ticks_per_waypoint = static_cast<int>(tpw);
  ls.dt_ilc = cfg.dt_ilc;
  ls.dt_s = dt;
  ls.b = cfg.walk.b;
  ls.turn_angle = cfg.walk.turn_angle;
  ls.gains = cfg.gains;
  ls.signal = cfg.signal;
  ls.terminal = cfg.terminal;

  std::unique_ptr<VrpOilcLearner> oilc;
  std::unique_ptr<PreviousIterationLearner> previous;
  Learner* learner = nullptr;
  if (cfg.ilc_enabled) {
    if (cfg.learner == LearnerKind::kVrpOilc) {
      const long horizon = (j_end - j_oilc) / tpw + n + 4;
      oilc = std::make_unique<VrpOilcLearner>(ls, plan.waypoint_samples(cfg.dt_ilc, horizon));
      oilc->set_learn_at_first_waypoint(opt.learn_at_first_waypoint);
      if (!opt.initial_deviations.empty()) {
        if (static_cast<int>(opt.initial_deviations.size()) != n) {
          throw InputError("initial deviations", "need exactly n = " + std::to_string(n));
        }
        for (int m = 0; m < n; ++m) oilc->set_initial_deviation(m, opt.initial_deviations[m]);
      }
      if (!cfg.prelearned.empty() && opt.initial_deviations.empty()) {
        // (3.11): V_l = V_d,0 + R_0 Delta V(theta*).
        if (static_cast<int>(cfg.prelearned.size()) != n) throw InputError("ilc.prelearn", "need n = " + std::to_string(n) + " waypoints");
        const Eigen::Matrix2d r0 = rotation(plan.phase_at(plan.oilc_start()).heading);
        for (int m = 0; m < n; ++m) oilc->set_initial_deviation(m, r0 * cfg.prelearned[m]);
      }
      learner = oilc.get();
    } else {
      previous = std::make_unique<PreviousIterationLearner>(ls, plan);
      learner = previous.get();
    }
  }

  // Initial state: standing at the start, or the prescribed DCM offset at iteration 0.
  {
    const double t0 = static_cast<double>(j_begin) * dt;
    const PlanSample d = plan.evaluate(t0);
    PointMassState s;
    s.com = d.com;
    Eigen::Vector3d xi = d.dcm;
    if (opt.start_at_oilc) xi.head<2>() += opt.initial_dcm_offset;
    s.velocity = (xi - s.com) / cfg.walk.b;  // xi = x + b x_dot (2.1)
    plant.set_state(s);
    sensor.reset(s);
  }

  SimulationResult out;
  out.waypoints_per_iteration = n;
  const int iterations = opt.stop_after_iterations >= 0 ? opt.stop_after_iterations
                                                        : cfg.walk.iterations;
  out.iterations.resize(static_cast<size_t>(std::max(iterations, 0)));
  for (int i = 0; i < iterations; ++i) out.iterations[static_cast<size_t>(i)].index = i;
  if (opt.record_trajectory) {
    out.trajectory.reserve(static_cast<size_t>((j_end - j_begin) / std::max(1, opt.trajectory_decimation) + 1));
  }

  ErrorSample last;
  LocalFrame frame;
  size_t phase_index = 0;  // advanced monotonically with t inside the loop
  const double b = cfg.walk.b;
  for (long j = j_begin; j < j_end; ++j) {
    const double t = static_cast<double>(j) * dt;
    const PointMassState& st = plant.state();
    const Eigen::Vector3d xi = st.com + b * st.velocity;
    while (phase_index + 1 < plan.phases().size() &&
           t + kPhaseTimeTolerance >= plan.phases()[phase_index + 1].t_start) {
      ++phase_index;  // phases advance monotonically: no search per tick
    }
    const Phase& phase = plan.phase_at(t, phase_index);
    const bool learning = learner != nullptr && j >= j_oilc;
    // With VRP-OILC running, the plan's DCM is needed only for the records.
    const PlanSample desired =
        plan.evaluate(t, phase, opt.record_trajectory,
                      !learning || !oilc || opt.record_trajectory || opt.record_waypoints);
    LearnedReference ref{desired.vrp, desired.dcm};
    if (learning) {
      const long lt = j - j_oilc;
      if (lt == 0 && oilc && opt.learn_at_first_waypoint) {
        // No earlier sample exists: take the errors the pre-update reference gives now.
        const LearnedReference pre = oilc->preview(0);
        const Eigen::Vector3d vc = controller.commanded_vrp(pre.vrp, pre.dcm, xi);
        PointMassPlant probe = plant;
        const ForceBreakdown f =
            probe.forces(t, dt, controller.commanded_force(cfg.mass, st.com, vc), phase);
        VrpSensor probe_sensor = sensor;
        const Eigen::Vector3d vm = probe_sensor.measure(st, f, plant.true_mass());
        last.measured = (desired.vrp - vm).head<2>();
        last.commanded = (desired.vrp - vc).head<2>();
      }
      ref = learner->update(lt, desired, last);
    }
    const ErrorSample used = last;  // what the learner saw at this tick
    const Eigen::Vector3d v_c = controller.commanded_vrp(ref.vrp, ref.dcm, xi);
    const ForceBreakdown forces =
        plant.forces(t, dt, controller.commanded_force(cfg.mass, st.com, v_c), phase);
    const Eigen::Vector3d v_m = sensor.measure(st, forces, plant.true_mass());
    last.measured = (desired.vrp - v_m).head<2>();
    last.commanded = (desired.vrp - v_c).head<2>();
    out.max_dcm_error = std::max(out.max_dcm_error, (xi - ref.dcm).norm());

    const long lt = j - j_oilc;
    if (lt >= 0) {
      const long i = lt / ticks_per_iteration;
      if (i < iterations) {
        IterationErrors& e = out.iterations[static_cast<size_t>(i)];
        const Eigen::Vector2d em = frame.to_local(phase.heading, last.measured);
        const Eigen::Vector2d ec = frame.to_local(phase.heading, last.commanded);
        const double w = dt / t_iter;  // (3.14), (3.15)
        e.e_m += w * em.norm();
        e.e_c += w * ec.norm();
        e.e_m_sagittal += w * std::abs(em.x());
        e.e_m_lateral += w * std::abs(em.y());
        e.e_c_sagittal += w * std::abs(ec.x());
        e.e_c_lateral += w * std::abs(ec.y());
        const Eigen::Vector3d v_true = st.com - b * b * forces.total / plant.true_mass();
        e.e_true += w * (desired.vrp - v_true).head<2>().norm();
      }
      if (opt.record_waypoints && lt % tpw == 0) {
        out.waypoints.push_back({lt / tpw, t, -last.measured, -last.commanded,
                                 (ref.vrp - desired.vrp).head<2>(), (xi - desired.dcm).head<2>(),
                                 -used.measured, -used.commanded});
      }
    }
    if (opt.record_trajectory && (j - j_begin) % std::max(1, opt.trajectory_decimation) == 0) {
      out.trajectory.push_back({t, desired.vrp, ref.vrp, v_c, v_m, desired.dcm, ref.dcm, xi, st.com});
    }
    plant.integrate(forces.total, dt);
    if (!std::isfinite(plant.state().com.squaredNorm()) ||
        !std::isfinite(plant.state().velocity.squaredNorm())) {
      throw NumericalError("simulation diverged to a non-finite state at t = " + std::to_string(t) +
                           " s");
    }
  }
  out.ticks = j_end - j_begin;
  out.simulated_time = static_cast<double>(out.ticks) * dt;
  {
    const PointMassState& st = plant.state();
    const PlanSample d = plan.evaluate(static_cast<double>(j_end) * dt);
    out.final_dcm_offset = (st.com + b * st.velocity - d.dcm).head<2>();
  }
  if (oilc && opt.stop_after_iterations >= 0) {
    const long first = static_cast<long>(opt.stop_after_iterations) * n;
    out.final_deviations.resize(static_cast<size_t>(n));
    for (int m = 0; m < n; ++m) out.final_deviations[static_cast<size_t>(m)] = oilc->deviation(first + m);
  }
  return out;
}

}  // namespace oilc

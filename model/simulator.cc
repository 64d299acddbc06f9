#include "model/simulator.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "model/dcm_controller.h"
#include "model/errors.h"
#include "model/geometry.h"
#include "model/limits.h"

namespace oilc {
namespace {

void validate(const SimulationConfig& c) {
  require_in_range("sim.dt", c.dt_s, 1e-6, 0.1, "s");
  require_in_range("walking.dt_ilc", c.dt_ilc, 1e-6, 100.0, "s");
  require_in_range("model.kxi", c.kxi, 1e-6, 1e3, "1/s");
  require_in_range("model.b", c.walk.b, 1e-3, 10.0, "s");
  require_in_range("robot.mass", c.mass, 1e-3, 1e5, "kg");
  require_in_range("learning.kf_ss", c.gains.kf_single_support, -limits::kSimulatorGain,
                   limits::kSimulatorGain);
  require_in_range("learning.kf_ds", c.gains.kf_double_support, -limits::kSimulatorGain,
                   limits::kSimulatorGain);
  require_in_range("learning.kl_sagittal", c.gains.kl_sagittal, -limits::kSimulatorGain,
                   limits::kSimulatorGain);
  require_in_range("learning.kl_lateral", c.gains.kl_lateral, -limits::kSimulatorGain,
                   limits::kSimulatorGain);
  require_int_in_range("learning.q_filter", c.q_filter, 0, limits::kMaxQFilter);
  require_finite("disturbance.force_sagittal", c.disturbances.force.x());
  require_finite("disturbance.force_lateral", c.disturbances.force.y());
  require_in_range("disturbance.error_noise", c.disturbances.error_noise, 0.0, 1.0, "m");
  if (c.dt_s > c.dt_ilc * (1.0 + 1e-9)) {
    throw InputError("sim.dt", "must be <= walking.dt_ilc (Definition 3.1.3: dt_ILC >= dt_s)");
  }
  require_whole_multiple("walking.dt_ilc", c.dt_ilc, c.dt_s, "must be an integer multiple of sim.dt");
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

// The sensor's random stream is seeded apart from the plant's (which uses the seed itself): a
// prime offset, so that no small seed of one equals the other's.
constexpr unsigned kSensorSeedOffset = 7919u;
// The white noise on the learner's error signal (disturbance.error_noise) draws from its own stream,
// so that adding it leaves the sensor's noise sequence unchanged.
constexpr unsigned kErrorNoiseSeedOffset = 104729u;

// The run's clock: sampling time, waypoints and the tick ranges of the whole run and of OILC.
struct Timing {
  double dt = 0.0;     /**< dt_s [s] */
  double t_iter = 0.0; /**< [s] */
  int n = 0;           /**< waypoints per iteration */
  long tpw = 0;        /**< control ticks per waypoint */
  long ticks_per_iteration = 0;
  long j_oilc = 0;             /**< first tick of OILC iteration 0 */
  long j_begin = 0, j_end = 0; /**< the simulated ticks [j_begin, j_end) */
  int iterations = 0;          /**< iterations whose errors are recorded */
};

Timing simulation_timing(const SimulationConfig& cfg, const SimulationOptions& opt, const StepPlan& plan) {
  Timing tm;
  tm.dt = cfg.dt_s;
  tm.t_iter = plan.iteration_duration();
  tm.n = waypoints_per_iteration(cfg);
  tm.tpw =
      require_whole_multiple("walking.dt_ilc", cfg.dt_ilc, tm.dt, "must be an integer multiple of sim.dt");
  tm.ticks_per_iteration = tm.tpw * tm.n;
  tm.j_oilc = require_whole_multiple("walking.start_transfer", plan.oilc_start(), tm.dt,
                                     "start transfer + T_DS must be a multiple of sim.dt");
  const double t_end = opt.stop_after_iterations >= 0
                           ? plan.oilc_start() + opt.stop_after_iterations * tm.t_iter
                           : plan.end_time();
  tm.j_begin = opt.start_at_oilc ? tm.j_oilc : 0;
  tm.j_end = std::lround(t_end / tm.dt);
  tm.iterations = opt.stop_after_iterations >= 0 ? opt.stop_after_iterations : cfg.walk.iterations;
  return tm;
}

// The learner the configuration asks for (none without learning); `active` points at it.
struct Learners {
  std::unique_ptr<VrpOilcLearner> oilc;
  std::unique_ptr<PreviousIterationLearner> previous;
  Learner* active = nullptr;
};

Learners make_learner(const SimulationConfig& cfg, const SimulationOptions& opt, const StepPlan& plan,
                      const Timing& tm) {
  LearnerSettings ls;
  ls.waypoints = tm.n;
  ls.ticks_per_waypoint = static_cast<int>(tm.tpw);
  ls.dt_ilc = cfg.dt_ilc;
  ls.dt_s = tm.dt;
  ls.b = cfg.walk.b;
  ls.turn_angle = cfg.walk.turn_angle;
  ls.gains = cfg.gains;
  ls.signal = cfg.signal;
  ls.terminal = cfg.terminal;
  ls.q_filter = cfg.q_filter;

  Learners l;
  if (!cfg.ilc_enabled) return l;
  if (cfg.learner == LearnerKind::kVrpOilc) {
    const long horizon = (tm.j_end - tm.j_oilc) / tm.tpw + tm.n + 4;
    l.oilc = std::make_unique<VrpOilcLearner>(ls, plan.waypoint_samples(cfg.dt_ilc, horizon));
    l.oilc->set_learn_at_first_waypoint(opt.learn_at_first_waypoint);
    if (!opt.initial_deviations.empty()) {
      if (static_cast<int>(opt.initial_deviations.size()) != tm.n) {
        throw InputError("initial deviations", "need exactly n = " + std::to_string(tm.n));
      }
      for (int m = 0; m < tm.n; ++m) l.oilc->set_initial_deviation(m, opt.initial_deviations[m]);
    }
    if (!opt.initial_history.empty()) {
      if (static_cast<int>(opt.initial_history.size()) != cfg.q_filter) {
        throw InputError("initial history",
                         "needs exactly learning.q_filter = " + std::to_string(cfg.q_filter));
      }
      for (int j = 0; j < cfg.q_filter; ++j) {
        l.oilc->set_initial_deviation(j - cfg.q_filter, opt.initial_history[static_cast<size_t>(j)]);
      }
    }
    if (!cfg.prelearned.empty() && opt.initial_deviations.empty()) {
      // (3.11): V_l = V_d,0 + R_0 Delta V(theta*), the pre-learned list (docs/prelearning.md).
      if (static_cast<int>(cfg.prelearned.size()) != tm.n) {
        throw InputError("learning.prelearn", "need n = " + std::to_string(tm.n) + " waypoints");
      }
      const Eigen::Matrix2d r0 = rotation(plan.phase_at(plan.oilc_start()).heading);
      for (int m = 0; m < tm.n; ++m) l.oilc->set_initial_deviation(m, r0 * cfg.prelearned[m]);
    }
    l.active = l.oilc.get();
  } else {
    if (cfg.q_filter != 0) {
      throw InputError("learning.q_filter",
                       "the Q-filter is part of the vrp-oilc learner only (learning.learner)");
    }
    l.previous = std::make_unique<PreviousIterationLearner>(ls, plan);
    l.active = l.previous.get();
  }
  return l;
}

// Initial state: standing at the start, or the prescribed DCM offset at iteration 0.
void set_initial_state(const SimulationConfig& cfg, const SimulationOptions& opt, const StepPlan& plan,
                       const Timing& tm, PointMassPlant& plant) {
  const double t0 = static_cast<double>(tm.j_begin) * tm.dt;
  const PlanSample d = plan.evaluate(t0);
  PointMassState s;
  s.com = d.com;
  Eigen::Vector3d xi = d.dcm;
  if (opt.start_at_oilc) xi.head<2>() += opt.initial_dcm_offset;
  s.velocity = (xi - s.com) / cfg.walk.b;  // xi = x + b x_dot (2.1)
  plant.set_state(s);
}

// The result before the run: one zeroed IterationErrors per recorded iteration.
SimulationResult empty_result(const SimulationOptions& opt, const Timing& tm) {
  SimulationResult out;
  out.waypoints_per_iteration = tm.n;
  out.iterations.resize(static_cast<size_t>(std::max(tm.iterations, 0)));
  for (int i = 0; i < tm.iterations; ++i) out.iterations[static_cast<size_t>(i)].index = i;
  if (opt.record_trajectory) {
    out.trajectory.reserve(
        static_cast<size_t>((tm.j_end - tm.j_begin) / std::max(1, opt.trajectory_decimation) + 1));
  }
  return out;
}

// At the very first waypoint no earlier sample exists: the errors the pre-update reference
// gives now, from copies of the plant and the sensor (the run itself is not advanced).
ErrorSample first_waypoint_errors(const SimulationConfig& cfg, const VrpOilcLearner& oilc,
                                  const DcmController& controller, const WalkingPlant& plant,
                                  const VrpSensor& sensor, const PlanSample& desired, const Phase& phase,
                                  const Eigen::Vector3d& xi, double t, double dt) {
  const std::unique_ptr<WalkingPlant> probe = plant.clone();
  if (!probe)
    throw InputError("learn_at_first_waypoint", "needs a plant that can be copied (the point mass)");
  const PointMassState st = plant.estimate();
  const LearnedReference pre = oilc.preview(0);
  const Eigen::Vector3d vc = controller.commanded_vrp(pre.vrp, pre.dcm, xi);
  const ForceBreakdown f = probe->advance(t, dt, controller.commanded_force(cfg.mass, st.com, vc), phase);
  VrpSensor probe_sensor = sensor;
  const Eigen::Vector3d vm = probe_sensor.measure(st, f, plant.true_mass());
  ErrorSample e;
  e.measured = (desired.vrp - vm).head<2>();
  e.commanded = (desired.vrp - vc).head<2>();
  return e;
}

// One tick's share of the iteration's average errors (3.14), (3.15), in the iteration's frame,
// and of the error of the VRP of the true total force.
void accumulate_errors(IterationErrors& e, const Eigen::Vector2d& em, const Eigen::Vector2d& ec,
                       const Eigen::Vector2d& e_true, double w) {
  e.e_m += w * em.norm();
  e.e_c += w * ec.norm();
  e.e_m_sagittal += w * std::abs(em.x());
  e.e_m_lateral += w * std::abs(em.y());
  e.e_c_sagittal += w * std::abs(ec.x());
  e.e_c_lateral += w * std::abs(ec.y());
  e.e_true += w * e_true.norm();
}

// After the run (ended at tick j_stop): its length, the final DCM offset and (stopped runs) the
// learned deviations of the next iteration.
void finish_result(SimulationResult& out, const SimulationOptions& opt, const StepPlan& plan,
                   const Timing& tm, long j_stop, const WalkingPlant& plant, const VrpOilcLearner* oilc,
                   double b) {
  out.ticks = j_stop - tm.j_begin;
  out.simulated_time = static_cast<double>(out.ticks) * tm.dt;
  const PointMassState st = plant.estimate();
  const PlanSample d = plan.evaluate(static_cast<double>(j_stop) * tm.dt);
  out.final_dcm_offset = (st.com + b * st.velocity - d.dcm).head<2>();
  if (oilc && opt.stop_after_iterations >= 0 && !out.fall) {
    const long first = static_cast<long>(opt.stop_after_iterations) * tm.n;
    out.final_deviations.resize(static_cast<size_t>(tm.n));
    for (int m = 0; m < tm.n; ++m) out.final_deviations[static_cast<size_t>(m)] = oilc->deviation(first + m);
    const int w = oilc->q_filter();
    out.final_history.resize(static_cast<size_t>(w));
    for (int j = 0; j < w; ++j)
      out.final_history[static_cast<size_t>(j)] = oilc->history_deviation(first - w + j);
  }
  if (out.fall) {
    // Only the iterations the plant completed before it fell.
    const long done = std::max(0L, (j_stop - tm.j_oilc) / tm.ticks_per_iteration);
    if (static_cast<long>(out.iterations.size()) > done) out.iterations.resize(static_cast<size_t>(done));
  }
}

}  // namespace

Plant point_mass_plant(const SimulationConfig& defaults) {
  return {PlantKind::kPointMass, defaults,
          [](const SimulationConfig& c, const SimulationOptions& o) { return simulate(c, o); }};
}

const char* plant_name(PlantKind kind) { return kind == PlantKind::kPointMass ? "point-mass" : "humanoid"; }

PlantKind parse_plant(const std::string& option, const std::string& text) {
  for (PlantKind k : {PlantKind::kPointMass, PlantKind::kHumanoid})
    if (text == plant_name(k)) return k;
  throw InputError(option, "must be point-mass | humanoid, got '" + text + "'");
}

int waypoints_per_iteration(const SimulationConfig& c) {
  StepPlan plan(c.walk);
  return static_cast<int>(require_whole_multiple("walking.dt_ilc", plan.iteration_duration(), c.dt_ilc,
                                                 "T_iter = 2 (T_SS + T_DS) must be an integer multiple of "
                                                 "walking.dt_ilc"));
}

SimulationResult simulate(const SimulationConfig& cfg, const SimulationOptions& opt) {
  validate(cfg);
  const StepPlan plan(cfg.walk);
  const Timing tm = simulation_timing(cfg, opt, plan);
  PointMassPlant point_mass(cfg.mass, cfg.walk.b, cfg.walk.gravity, plan.vrp_height(), cfg.model_errors,
                            cfg.disturbances, cfg.seed);
  if (opt.actuation_at_rest) point_mass.start_actuation_at_rest();
  set_initial_state(cfg, opt, plan, tm, point_mass);
  PointMassWalkingPlant plant(std::move(point_mass));
  return run_closed_loop(cfg, opt, plan, plant);
}

SimulationResult run_closed_loop(const SimulationConfig& cfg, const SimulationOptions& opt,
                                 const StepPlan& plan, WalkingPlant& plant) {
  validate(cfg);
  const Timing tm = simulation_timing(cfg, opt, plan);
  const double dt = tm.dt;

  const DcmController controller{cfg.walk.b, cfg.kxi};
  VrpSensor sensor(cfg.measurement, cfg.mass, cfg.walk.b, cfg.walk.gravity, dt, cfg.seed + kSensorSeedOffset);
  sensor.reset(plant.estimate());
  std::mt19937_64 error_rng(cfg.seed + kErrorNoiseSeedOffset);
  std::normal_distribution<double> error_noise(0.0, std::max(cfg.disturbances.error_noise, 1e-300));
  const Learners learners = make_learner(cfg, opt, plan, tm);
  const VrpOilcLearner* oilc = learners.oilc.get();
  SimulationResult out = empty_result(opt, tm);

  ErrorSample last;
  LocalFrame frame;
  size_t phase_index = 0;  // advanced monotonically with t inside the loop
  const double b = cfg.walk.b;
  const long total_ticks = tm.j_end - tm.j_begin;
  const long progress_ticks = std::max(1L, opt.progress_ticks);
  const auto wall_start = std::chrono::steady_clock::now();
  long j = tm.j_begin;
  for (; j < tm.j_end; ++j) {
    if (opt.progress && (j - tm.j_begin) % progress_ticks == 0) opt.progress(j - tm.j_begin, total_ticks);
    const double t = static_cast<double>(j) * dt;
    const PointMassState st = plant.estimate();
    const Eigen::Vector3d xi = st.com + b * st.velocity;
    while (phase_index + 1 < plan.phases().size() &&
           t + kPhaseTimeTolerance >= plan.phases()[phase_index + 1].t_start) {
      ++phase_index;  // phases advance monotonically: no search per tick
    }
    const Phase& phase = plan.phase_at(t, phase_index);
    const bool learning = learners.active != nullptr && j >= tm.j_oilc;
    // With VRP-OILC running, the plan's DCM is needed only for the records.
    const PlanSample desired = plan.evaluate(
        t, phase, opt.record_trajectory, !learning || !oilc || opt.record_trajectory || opt.record_waypoints);
    LearnedReference ref{desired.vrp, desired.dcm};
    const long lt = j - tm.j_oilc;  // ticks since the start of OILC iteration 0
    if (learning) {
      if (lt == 0 && oilc && opt.learn_at_first_waypoint) {
        last = first_waypoint_errors(cfg, *oilc, controller, plant, sensor, desired, phase, xi, t, dt);
      }
      ErrorSample read = last;  // what the learner reads: with disturbance.error_noise added
      if (cfg.disturbances.error_noise > 0.0 && lt % tm.tpw == 0) {
        const Eigen::Vector2d eta(error_noise(error_rng), error_noise(error_rng));
        read.measured += eta;
        read.commanded += eta;
      }
      ref = learners.active->update(lt, desired, read);
    }
    const ErrorSample used = last;  // what the learner saw at this tick
    const Eigen::Vector3d v_c = controller.commanded_vrp(ref.vrp, ref.dcm, xi);
    // The VRP of the true total force is taken about the true CoM (the point mass: the same).
    const Eigen::Vector3d true_com = plant.true_com();
    const ForceBreakdown forces =
        plant.advance(t, dt, controller.commanded_force(cfg.mass, st.com, v_c), phase);
    const PointMassState sensed =
        cfg.measurement.kind == MeasurementKind::kIdeal ? PointMassState{true_com, st.velocity} : st;
    const Eigen::Vector3d v_m = sensor.measure(sensed, forces, plant.true_mass());
    last.measured = (desired.vrp - v_m).head<2>();
    last.commanded = (desired.vrp - v_c).head<2>();
    out.max_dcm_error = std::max(out.max_dcm_error, (xi - ref.dcm).norm());

    if (lt >= 0) {
      const long i = lt / tm.ticks_per_iteration;
      if (i < tm.iterations) {
        const Eigen::Vector3d v_true = true_com - b * b * forces.total / plant.true_mass();
        accumulate_errors(
            out.iterations[static_cast<size_t>(i)], frame.to_local(phase.heading, last.measured),
            frame.to_local(phase.heading, last.commanded), (desired.vrp - v_true).head<2>(), dt / tm.t_iter);
      }
      if (opt.record_waypoints && lt % tm.tpw == 0) {
        out.waypoints.push_back({lt / tm.tpw, t, -last.measured, -last.commanded,
                                 (ref.vrp - desired.vrp).head<2>(), (xi - desired.dcm).head<2>(),
                                 -used.measured, -used.commanded});
      }
    }
    if (opt.record_trajectory && (j - tm.j_begin) % std::max(1, opt.trajectory_decimation) == 0) {
      out.trajectory.push_back({t, desired.vrp, ref.vrp, v_c, v_m, desired.dcm, ref.dcm, xi, st.com});
    }
    const PointMassState next = plant.estimate();
    if (!std::isfinite(next.com.squaredNorm()) || !std::isfinite(next.velocity.squaredNorm())) {
      throw NumericalError("simulation diverged to a non-finite state at t = " + std::to_string(t) + " s");
    }
    if ((out.fall = plant.fall())) {
      ++j;  // the sample that ended in the fall was simulated
      break;
    }
  }
  if (opt.progress) opt.progress(out.fall ? j - tm.j_begin : total_ticks, total_ticks);
  finish_result(out, opt, plan, tm, j, plant, oilc, b);
  out.robot_mass = plant.true_mass();
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace oilc

#include "sweeps/validation.h"

#include <cmath>
#include <limits>

#include "analysis/gain_check.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/limits.h"

namespace oilc {
namespace {

// The keys a gains file and the simulation share (one vocabulary: the same key, the same quantity).
constexpr const char* kSameQuantity[] = {
    "walking.t_ss",        "walking.t_ds",
    "walking.dt_ilc",      "model.b",
    "model.kxi",           "learning.kf_ss",
    "learning.kf_ds",      "learning.kl_sagittal",
    "learning.kl_lateral", "learning.mode",
    "walking.turn_angle",  "learning.q_filter",
    "measurement",         "measurement.lowpass_cutoff",
};
constexpr const char* kPlantErrors[] = {"model.mass_error", "model.height_error", "model.actuation_lag",
                                        "model.delay_samples"};

DcmLog log_of(const SimulationResult& run, double until) {
  DcmLog log;
  log.source = "the walk's log";
  log.has_com = true;
  log.has_vrp = true;
  for (const TrajectoryRow& r : run.trajectory) {
    if (r.t > until + 1e-9) break;
    LogSample s;
    s.t = r.t;
    s.v_c = r.v_c.head<2>();
    s.xi = r.xi.head<2>();
    s.x = r.x.head<2>();
    s.v_m = r.v_m.head<2>();
    log.samples.push_back(s);
  }
  return log;
}

// One axis of `m`: both gains set to that axis's, no plane.
IterationModel axis_model(IterationModel m, bool sagittal) {
  const double kl = sagittal ? m.kl_sagittal : m.kl_lateral;
  m.kl_sagittal = m.kl_lateral = kl;
  m.planar = false;
  return m;
}

AxisRadii radii(const IterationModel& m) {
  return {spectral_radius_of(axis_model(m, true)), spectral_radius_of(axis_model(m, false))};
}

}  // namespace

void apply_gains_to_simulation(const ParameterSet& gains, ParameterSet& simulation, bool with_plant_errors) {
  for (const char* key : kSameQuantity) simulation.set(key, gains.text(key));
  for (const char* key : kPlantErrors) {
    if (with_plant_errors) {
      simulation.set(key, gains.text(key));
    } else if (!gains.is_default(key)) {
      throw InputError(key, "the plant has its own errors: a gains file for it keeps this at 0");
    }
  }
  const double dt = gains.real("control.sample_time");
  if (dt > 0.0) simulation.set("sim.dt", gains.text("control.sample_time"));
}

void refuse_gains_keys(const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const std::string typed = a.substr(0, a.find('='));
    const std::string key = canonical_key(typed, simulation_parameters());
    for (const char* shared : kSameQuantity) {
      if (key == shared) {
        throw InputError("--set", "'" + typed + "' comes from the gains file: give it as --gains-set " + key +
                                      "=VALUE, so that the walk and the predictions see the same value");
      }
    }
    for (const char* fixed : {"learning.learner", "learning.enabled", "walking.iterations", "sim.dt"}) {
      if (key == fixed) {
        throw InputError("--set",
                         "'" + typed + "' is set by validate (VRP-OILC learning from the start, " +
                             "--iterations, the gains file's control.sample_time): it may not be given");
      }
    }
  }
}

void validate(const ValidationSpec& s) {
  require_int_in_range("--iterations", s.iterations, kMinValidationIterations, limits::kMaxWalkIterations);
  require_int_in_range("--log-iterations", s.log_iterations, 1, s.iterations);
  require_in_range("--sigmas", s.sigmas, 0.0, kMaxUncertaintySigmas);
  // As the fit refuses them (analysis/log_fit.cc), but before the walk.
  const ParameterSpec& delay = simulation_parameter("model.delay_samples");
  require_int_in_range("--max-delay", s.max_delay, std::max(1L, static_cast<long>(delay.min)),
                       static_cast<long>(delay.max));
  validate(s.robust);
}

ValidationResult run_validation(const ParameterSet& gains, const SimulationConfig& config,
                                const PlantRunner& plant, const ValidationSpec& spec) {
  validate(spec);
  if (gains.real("walking.turn_angle") != 0.0) {
    throw InputError("walking.turn_angle", "validate measures the rate on a straight walk: it must be 0");
  }
  const IterationModel file_model = gain_file_model(gains);
  ValidationResult out;
  IterationModel nominal = file_model;
  nominal.plant = PlantMismatch{};
  out.nominal = radii(nominal);

  SimulationConfig walk = config;
  walk.walk.iterations = spec.iterations;
  walk.ilc_enabled = true;
  SimulationOptions opt;
  opt.record_waypoints = true;
  opt.record_trajectory = true;
  opt.progress = spec.progress;
  SimulationResult run = plant(walk, opt);
  const StepPlan plan(walk.walk);
  out.log_end = plan.oilc_start() + spec.log_iterations * plan.iteration_duration();
  const int completed = static_cast<int>(run.iterations.size());  // the walking iterations done
  if (!run.fall || completed >= 4) out.measured = measure_learning_rate(run);
  if (!run.fall || (run.fall->time > out.log_end)) {
    PlantFitOptions po;
    po.b = walk.walk.b;
    po.to = out.log_end;
    po.max_delay = spec.max_delay;
    const DcmLog log = log_of(run, out.log_end);
    try {
      out.fit = fit_plant_model(log, po);
    } catch (const InputError& e) {
      // The fit names its own options (--log, --from/--to); here the log is the walk's first
      // --log-iterations iterations.
      if (e.parameter() == "--max-delay") throw;
      throw InputError("--log-iterations", "the fit of the walk's first " +
                                               std::to_string(spec.log_iterations) +
                                               " iterations: " + e.reason());
    }
    out.box = uncertainty_from_fit(out.fit, spec.sigmas);
    IterationModel sampled = file_model;
    sampled.plant = PlantMismatch{};
    sampled.plant.mass_error = out.fit.mass_error_equivalent();
    if (walk.measurement.kind == MeasurementKind::kForceSensor) {
      // The force sensors see the contact force the robot realises: kappa splits into that force
      // scale h (a height error of the mismatch model) and a mass error (analysis/log_fit.h).
      out.force_scale =
          measured_force_scale(log, out.fit, -std::numeric_limits<double>::infinity(), out.log_end);
      const double dz = walk.walk.b * walk.walk.b * walk.walk.gravity;
      const double h = out.force_scale->scale, h_std = out.force_scale->scale_std, k = spec.sigmas;
      sampled.plant.height_error = (h - 1.0) * dz;
      sampled.plant.mass_error = h / out.fit.kappa - 1.0;
      out.box.height_error = {(h - k * h_std - 1.0) * dz, (h + k * h_std - 1.0) * dz};
      out.box.mass_error = {(h - k * h_std) / (out.fit.kappa + k * out.fit.kappa_std) - 1.0,
                            (h + k * h_std) / (out.fit.kappa - k * out.fit.kappa_std) - 1.0};
    }
    sampled.plant.actuation_lag = out.fit.actuation_lag;
    sampled.plant.delay_samples = out.fit.delay_samples;
    sampled.plant.measurement = walk.measurement.kind;
    sampled.plant.lowpass_cutoff = walk.measurement.lowpass_cutoff;
    sampled.plant.sample_time = out.fit.dt;
    out.fitted_sampled = radii(sampled);
    IterationModel continuous = sampled;
    continuous.plant.sample_time = 0.0;
    continuous.plant.delay_samples = 0;
    continuous.plant.actuation_lag = out.fit.actuation_lag + out.fit.delay_samples * out.fit.dt;
    if (continuous.plant.actuation_lag < kShortestContinuousLag) continuous.plant.actuation_lag = 0.0;
    out.fitted = radii(continuous);
    out.fitted_plant = sampled.plant;
    out.robust = worst_case(sampled, out.box, spec.robust);
  }
  run.trajectory.clear();
  run.trajectory.shrink_to_fit();
  out.run = std::move(run);
  return out;
}

}  // namespace oilc

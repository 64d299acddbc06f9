#include "analysis/gain_check.h"

#include <algorithm>
#include <cmath>

#include "analysis/spectrum_routes.h"
#include "model/choice_names.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/limits.h"

namespace oilc {

const std::vector<ParameterSpec>& gain_file_parameters() {
  namespace d = defaults;
  using T = ParameterSpec::Type;
  using parameter_specs::choice;
  using parameter_specs::real;
  auto from_simulation = [](const std::string& key) { return simulation_parameter(key); };
  auto interval = [](std::string key, const std::string& of, bool whole) {
    const ParameterSpec& s = simulation_parameter(of);
    return ParameterSpec{std::move(key),
                         T::kInterval,
                         "",
                         s.min,
                         s.max,
                         {},
                         s.unit,
                         "uncertainty box: range of " + of + " (not given: the nominal value)",
                         whole};
  };
  static const std::vector<ParameterSpec> specs = {
      real("walking.t_ss", d::kSingleSupport, 0.01, 10.0, "s", "single support duration T_SS"),
      real("walking.t_ds", d::kDoubleSupport, 0.01, 10.0, "s", "double support duration T_DS"),
      real("walking.dt_ilc", d::kIlcInterval, 1e-5, 10.0, "s", "ILC update interval dt_ILC"),
      real("walking.turn_angle", 0.0, -90.0, 90.0, "deg", "heading change per iteration Delta alpha"),
      real("model.b", d::kTimeConstant, 0.05, 2.0, "s", "DCM time constant b"),
      real("model.kxi", d::kDcmGain, 0.1, 100.0, "1/s", "DCM controller gain k_xi"),
      real("learning.kf_ss", d::kForgettingFactor, -limits::kConfiguredForgettingFactor,
           limits::kConfiguredForgettingFactor, "", "forgetting factor in SS"),
      real("learning.kf_ds", d::kForgettingFactor, -limits::kConfiguredForgettingFactor,
           limits::kConfiguredForgettingFactor, "", "forgetting factor in DS"),
      real("learning.kl_sagittal", d::kLearningGain, -limits::kConfiguredLearningGain,
           limits::kConfiguredLearningGain, "", "learning gain, sagittal"),
      real("learning.kl_lateral", d::kLearningGain, -limits::kConfiguredLearningGain,
           limits::kConfiguredLearningGain, "", "learning gain, lateral"),
      choice("learning.mode", error_signal_names(),
             "error signal (the homogeneous matrix is the same for both)"),
      [&] {  // the simulator's learning.q_filter under the file's name
        ParameterSpec s = from_simulation("learning.q_filter");
        s.key = "learning.q_filter";
        return s;
      }(),
      // The robot where it is not the model (the simulator's keys, docs/robustness.md).
      from_simulation("model.mass_error"),
      from_simulation("model.height_error"),
      from_simulation("model.actuation_lag"),
      [&] {  // in samples of the file's control period, not of the simulator's sim.dt
        ParameterSpec s = from_simulation("model.delay_samples");
        s.description = "pure delay of the realised contact force, in control samples of control.sample_time";
        return s;
      }(),
      from_simulation("measurement"),
      from_simulation("measurement.lowpass_cutoff"),
      real("control.sample_time", 0.0, 0.0, simulation_parameter("sim.dt").max, "s",
           "control period dt_s of the sampled loop; 0 = continuous time"),
      interval("uncertainty.mass_error", "model.mass_error", false),
      interval("uncertainty.height_error", "model.height_error", false),
      interval("uncertainty.actuation_lag", "model.actuation_lag", false),
      interval("uncertainty.delay_samples", "model.delay_samples", true),
  };
  return specs;
}

const std::vector<std::pair<std::string, std::string>>& gain_file_plant_keys() {
  static const std::vector<std::pair<std::string, std::string>> k = {
      {"mass_error", "model.mass_error"},       {"height_error", "model.height_error"},
      {"actuation_lag", "model.actuation_lag"}, {"delay_samples", "model.delay_samples"},
      {"measurement", "measurement"},           {"lowpass_cutoff", "measurement.lowpass_cutoff"},
      {"sample_time", "control.sample_time"}};
  return k;
}

std::map<std::string, std::string> set_plant_keys(ParameterSet& p, const std::vector<PlantKeyValue>& values) {
  std::map<std::string, std::string> renamed;
  for (const PlantKeyValue& v : values) {
    renamed[v.key] = v.name;
    try {
      p.set(v.key, v.text);
    } catch (const InputError& e) {
      if (e.parameter() != v.key) throw;
      throw InputError(v.name, e.reason());
    }
  }
  if (const auto it = renamed.find("measurement.lowpass_cutoff");
      it != renamed.end() && p.text("measurement") != "dcm-model") {
    throw InputError(it->second, "sets the filters of the dcm-model measurement; the measurement is " +
                                     p.text("measurement"));
  }
  return renamed;
}

IterationModel gain_file_model(const ParameterSet& p) {
  const double tss = p.real("walking.t_ss"), tds = p.real("walking.t_ds"), dt = p.real("walking.dt_ilc");
  const double t_iter = 2.0 * (tss + tds);
  const long n = require_whole_multiple(
      "walking.dt_ilc", t_iter, dt,
      "2 (T_SS + T_DS) = " + std::to_string(t_iter) + " s must be a whole multiple of it");
  IterationModel m;
  m.n = static_cast<int>(n);
  m.t_iter = t_iter;
  m.ds_share = tds / (tss + tds);
  m.b = p.real("model.b");
  m.kxi = p.real("model.kxi");
  m.kf_ss = p.real("learning.kf_ss");
  m.kf_ds = p.real("learning.kf_ds");
  m.kl_sagittal = p.real("learning.kl_sagittal");
  m.kl_lateral = p.real("learning.kl_lateral");
  m.turn_angle = p.real("walking.turn_angle") * M_PI / 180.0;
  m.q_filter = static_cast<int>(p.integer("learning.q_filter"));
  if (m.q_filter >= m.n) {
    throw InputError("learning.q_filter", "the Q-filter half-width must be below the " + std::to_string(m.n) +
                                              " waypoints per iteration 2 (T_SS + T_DS) / dt_ILC");
  }
  m.mode = parse_error_signal("learning.mode", p.text("learning.mode"));
  m.plant.mass_error = p.real("model.mass_error");
  m.plant.height_error = p.real("model.height_error");
  m.plant.actuation_lag = p.real("model.actuation_lag");
  m.plant.delay_samples = static_cast<int>(p.integer("model.delay_samples"));
  m.plant.measurement = parse_measurement("measurement", p.text("measurement"));
  m.plant.lowpass_cutoff = p.real("measurement.lowpass_cutoff");
  m.plant.sample_time = p.real("control.sample_time");
  // The cross-key conditions, named as the file's keys (validate() names the flags).
  if (m.plant.sample_time > 0.0) {
    const ParameterSpec& dt = simulation_parameter("sim.dt");
    if (m.plant.sample_time < dt.min) {
      throw InputError("control.sample_time", "must be 0 (continuous time) or lie in " + dt.allowed());
    }
    require_whole_multiple("control.sample_time", m.waypoint_duration(), m.plant.sample_time,
                           "walking.dt_ilc must be a whole multiple of it");
  } else if (m.plant.delay_samples > 0) {
    throw InputError("model.delay_samples", "a delay in control samples needs control.sample_time > 0");
  }
  validate(m);
  return m;
}

std::optional<UncertaintyBox> gain_file_uncertainty(const ParameterSet& p, const PlantMismatch& nominal,
                                                    bool with_file_model) {
  const auto mass = p.interval("uncertainty.mass_error"), height = p.interval("uncertainty.height_error"),
             lag = p.interval("uncertainty.actuation_lag"), delay = p.interval("uncertainty.delay_samples");
  if (!mass && !height && !lag && !delay) return std::nullopt;
  // A range that is not given holds its error at the nominal plant's value.
  auto or_nominal = [](const std::optional<std::pair<double, double>>& r, double nominal_value) {
    return r ? *r : std::make_pair(nominal_value, nominal_value);
  };
  UncertaintyBox box;
  box.mass_error = or_nominal(mass, nominal.mass_error);
  box.height_error = or_nominal(height, nominal.height_error);
  box.actuation_lag = or_nominal(lag, nominal.actuation_lag);
  const auto k = or_nominal(delay, nominal.delay_samples);
  box.delay_samples = {static_cast<int>(k.first), static_cast<int>(k.second)};
  if (with_file_model && box.delay_samples.second > 0 && !(p.real("control.sample_time") > 0.0)) {
    throw InputError("uncertainty.delay_samples", "a delay in control samples needs control.sample_time > 0");
  }
  return box;
}

GainVerdict check_gains(const ParameterSet& p, const CheckOptions& options) {
  const double margin = options.margin;
  require_in_range("--margin", margin, 0.0, 1.0);
  require_int_in_range("--max-power", options.max_power, 1, kMaxPowerLimit);
  GainVerdict v;
  v.model = gain_file_model(p);
  v.margin = margin;
  const std::optional<UncertaintyBox> box = gain_file_uncertainty(p, v.model.plant);
  SpectrumOptions o;
  o.max_power = options.max_power;
  o.norms = options.norms;
  o.method = options.method;
  try {
    v.spectrum = analyse_spectrum(v.model, o);
    v.axes = axis_radii(v.model);
  } catch (const InputError& e) {
    // The library names the model's waypoint count; a gains file sets it with walking.dt_ilc.
    if (e.parameter() != "waypoints") throw;
    throw InputError("walking.dt_ilc",
                     "n = 2 (T_SS + T_DS) / dt_ILC = " + std::to_string(v.model.n) +
                         " waypoints: " + std::string(e.what()).substr(e.parameter().size() + 2));
  } catch (const ResourceLimitError& e) {
    throw ResourceLimitError("walking.dt_ilc", "n = 2 (T_SS + T_DS) / dt_ILC = " + std::to_string(v.model.n) +
                                                   " waypoints: " + e.reason());
  }
  v.marginal = v.spectrum.marginal;
  v.pass = !v.marginal && v.spectrum.spectral_radius <= 1.0 - margin;
  if (box) {  // every given range, also one of zero width, is where the robot may be
    v.box = *box;
    v.robust = worst_case(v.model, v.box, options.robust);
    v.pass = v.pass && v.robust->spectral_radius <= 1.0 - margin;
  }
  double deciding = -1.0;
  for (const AxisRadius& a : v.axes) {
    double rho = a.spectral_radius;
    if (v.robust) {
      for (const AxisWorstCase& w : v.robust->axes) {
        if (w.axis == a.axis) rho = std::max(rho, w.spectral_radius);
      }
    }
    if (rho > deciding) {
      deciding = rho;
      v.deciding_axis = a.axis;
    }
  }
  v.rule_says_stable = true;
  for (double kf : {v.model.kf_ss, v.model.kf_ds}) {
    for (double kl : {v.model.kl_sagittal, v.model.kl_lateral}) {
      v.rule_says_stable = v.rule_says_stable && std::abs(kf - kl) < 1.0;
    }
  }
  return v;
}

}  // namespace oilc

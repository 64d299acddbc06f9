#include "model/simulation_config.h"

#include <stdexcept>

#include "model/choice_names.h"
#include "model/prelearn_config.h"

namespace oilc {

SimulationConfig to_simulation_config(const ParameterSet& p, const PrelearnDatabase* prelearn) {
  SimulationConfig c;
  WalkParameters& w = c.walk;
  w.single_support = p.real("walking.t_ss");
  w.double_support = p.real("walking.t_ds");
  w.step_length = p.real("walking.step_length");
  w.step_lateral = p.real("walking.step_lateral");
  w.foot_separation = p.real("walking.foot_separation");
  w.turn_angle = p.real("walking.turn_angle") * M_PI / 180.0;
  w.iterations = static_cast<int>(p.integer("walking.iterations"));
  const std::string& order = p.text("walking.polynomial_order");
  w.order = order == "1"   ? PolynomialOrder::kLinear
            : order == "3" ? PolynomialOrder::kCubic
                           : PolynomialOrder::kQuintic;
  w.start_transfer = p.real("walking.start_transfer");
  w.stand_hold = p.real("walking.stand_hold");
  w.b = p.real("model.b");
  w.gravity = p.real("model.gravity");
  c.ilc_enabled = p.boolean("learning.enabled");
  c.learner =
      p.text("learning.learner") == "vrp-oilc" ? LearnerKind::kVrpOilc : LearnerKind::kPreviousIteration;
  c.signal = parse_error_signal("learning.mode", p.text("learning.mode"));
  c.terminal = parse_terminal_anchor("learning.terminal", p.text("learning.terminal"));
  c.gains.kf_single_support = p.real("learning.kf_ss");
  c.gains.kf_double_support = p.real("learning.kf_ds");
  c.gains.kl_sagittal = p.real("learning.kl_sagittal");
  c.gains.kl_lateral = p.real("learning.kl_lateral");
  c.q_filter = static_cast<int>(p.integer("learning.q_filter"));
  c.dt_ilc = p.real("walking.dt_ilc");
  c.dt_s = p.real("sim.dt");
  c.seed = static_cast<unsigned>(p.integer("sim.seed"));
  c.kxi = p.real("model.kxi");
  c.mass = p.real("robot.mass");
  c.model_errors.mass_error = p.real("model.mass_error");
  c.model_errors.height_error = p.real("model.height_error");
  c.model_errors.actuation_lag = p.real("model.actuation_lag");
  c.model_errors.delay_samples = static_cast<int>(p.integer("model.delay_samples"));
  c.disturbances.force = {p.real("disturbance.force_sagittal"), p.real("disturbance.force_lateral")};
  c.disturbances.force_start = p.real("disturbance.force_start");
  c.disturbances.cop_offset_lateral = p.real("disturbance.cop_offset_lateral");
  c.disturbances.cop_offset_sagittal = p.real("disturbance.cop_offset_sagittal");
  c.disturbances.cop_offset_std = p.real("disturbance.cop_offset_std");
  c.disturbances.touchdown_impulse = p.real("disturbance.touchdown_impulse");
  c.disturbances.touchdown_impulse_std = p.real("disturbance.touchdown_impulse_std");
  c.disturbances.error_noise = p.real("disturbance.error_noise");
  c.measurement.kind = parse_measurement("measurement", p.text("measurement"));
  c.measurement.noise_position = p.real("measurement.noise_position");
  c.measurement.noise_velocity = p.real("measurement.noise_velocity");
  c.measurement.lowpass_cutoff = p.real("measurement.lowpass_cutoff");
  if (!p.text("learning.prelearn").empty()) {  // Delta V(theta*) for (3.11)
    if (prelearn == nullptr) {
      throw std::logic_error(
          "to_simulation_config: learning.prelearn names a database the caller did not read");
    }
    c.prelearned = prelearned_offsets(p, *prelearn);
  }
  return c;
}

}  // namespace oilc

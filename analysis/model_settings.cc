#include "analysis/model_settings.h"

#include <cmath>

#include "model/choice_names.h"
#include "model/errors.h"

namespace oilc {
IterationModel to_iteration_model(const ModelSettings& s) {
  // In degrees, as typed (validate() checks the radians).
  require_in_range("turn_angle", s.turn_angle_deg, -180.0, 180.0, "deg");
  IterationModel m;
  m.n = s.waypoints;
  m.t_iter = s.t_iter;
  m.b = s.b;
  m.kxi = s.kxi;
  m.kf_ss = s.kf;
  m.kf_ds = s.kf_ds.value_or(s.kf);
  m.kl_lateral = s.kl;
  m.kl_sagittal = s.kl_sagittal.value_or(s.kl);
  m.turn_angle = s.turn_angle_deg * M_PI / 180.0;
  m.ds_share = s.ds_share;
  m.planar = s.planar;
  m.q_filter = s.q_filter;
  m.mode = parse_error_signal("mode", s.mode);
  m.terminal = parse_terminal_anchor("terminal", s.terminal);
  m.plant.mass_error = s.mass_error;
  m.plant.height_error = s.height_error;
  m.plant.actuation_lag = s.actuation_lag;
  m.plant.delay_samples = s.delay_samples;
  m.plant.measurement = parse_measurement("measurement", s.measurement);
  m.plant.lowpass_cutoff = s.lowpass_cutoff;
  m.plant.sample_time = s.sample_time;
  return m;
}

}  // namespace oilc

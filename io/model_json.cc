#include "io/model_json.h"
#include "model/choice_names.h"

#include <cmath>

namespace oilc {

nlohmann::json model_json(const IterationModel& m) {
  return {{"waypoints", m.n},
          {"t_iter", m.t_iter},
          {"waypoint_duration", m.waypoint_duration()},
          {"ds_share", m.ds_share},
          {"b", m.b},
          {"kxi", m.kxi},
          {"kf_ss", m.kf_ss},
          {"kf_ds", m.kf_ds},
          {"kl_sagittal", m.kl_sagittal},
          {"kl_lateral", m.kl_lateral},
          {"turn_angle_deg", m.turn_angle * 180.0 / M_PI},
          {"mode", error_signal_name(m.mode)},
          {"terminal", terminal_anchor_name(m.terminal)},
          {"planar", m.needs_plane()},
          {"q_filter", m.q_filter},
          {"mass_error", m.plant.mass_error},
          {"height_error", m.plant.height_error},
          {"actuation_lag", m.plant.actuation_lag},
          {"delay_samples", m.plant.delay_samples},
          {"measurement", measurement_name(m.plant.measurement)},
          {"lowpass_cutoff", m.plant.lowpass_cutoff},
          {"sample_time", m.plant.sample_time}};
}

nlohmann::json plant_errors_json(const PlantMismatch& p) {
  return {{"mass_error", p.mass_error},
          {"height_error", p.height_error},
          {"actuation_lag", p.actuation_lag},
          {"delay_samples", p.delay_samples}};
}

nlohmann::json box_json(const UncertaintyBox& box) {
  return {{"mass_error", {box.mass_error.first, box.mass_error.second}},
          {"height_error", {box.height_error.first, box.height_error.second}},
          {"actuation_lag", {box.actuation_lag.first, box.actuation_lag.second}},
          {"delay_samples", {box.delay_samples.first, box.delay_samples.second}}};
}

}  // namespace oilc

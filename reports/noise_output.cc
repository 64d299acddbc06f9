#include "reports/noise_output.h"

#include <iomanip>

#include "io/model_json.h"
#include "model/choice_names.h"
#include "oilc_version.h"

namespace oilc {

nlohmann::json noise_json(const IterationModel& m, double force, double mass, const NoiseStatistics& s) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(m);       // the key of every command's JSON (check, tune, locus, region)
  j["parameters"] = model_json(m);  // the same, the key these commands had first
  j["sigma"] = s.sigma;
  j["force_lateral"] = force;
  j["mass"] = mass;
  j["disturbance"] = s.disturbance;
  j["touchdown_impulse_std"] = s.touchdown_impulse_std;
  j["cop_offset_std"] = s.cop_offset_std;
  j["noise_position"] = s.sensor_position_std;
  j["noise_velocity"] = s.sensor_velocity_std;
  j["method"] = s.method;
  j["route_iterations"] = s.route_iterations;
  j["spectral_radius"] = s.spectral_radius ? nlohmann::json(*s.spectral_radius) : nlohmann::json(nullptr);
  j["rms_offset"] = s.rms_offset;
  j["rms_commanded_error"] = s.rms_commanded_error;
  j["rms_measured_error"] = s.rms_measured_error;
  j["repetitive_residual"] = s.repetitive_residual;
  j["stochastic_rms"] = s.rms_measured_error;
  j["expected_e_m_lateral"] = s.expected_e_m_lateral;
  j["periodicity_residual"] = s.periodicity_residual;
  nlohmann::json per = nlohmann::json::array();
  for (size_t k = 0; k < s.rms_offset_per_waypoint.size(); ++k) {
    per.push_back({{"waypoint", k},
                   {"rms_offset", s.rms_offset_per_waypoint[k]},
                   {"rms_commanded_error", s.rms_commanded_per_waypoint[k]},
                   {"rms_measured_error", s.rms_measured_per_waypoint[k]},
                   {"mean_offset", s.mean_offset_per_waypoint[k]},
                   {"mean_commanded_error", s.mean_commanded_per_waypoint[k]},
                   {"mean_measured_error", s.mean_measured_per_waypoint[k]}});
  }
  j["per_waypoint"] = per;
  j["units"] = {{"sigma", "m"},
                {"force_lateral", "N"},
                {"mass", "kg"},
                {"disturbance", "m"},
                {"touchdown_impulse_std", "N s"},
                {"cop_offset_std", "m"},
                {"noise_position", "m"},
                {"noise_velocity", "m/s"},
                {"rms_offset", "m"},
                {"rms_commanded_error", "m"},
                {"rms_measured_error", "m"},
                {"repetitive_residual", "m"},
                {"stochastic_rms", "m"},
                {"expected_e_m_lateral", "m"}};
  return j;
}

void print_noise(std::ostream& out, const IterationModel& m, double force, const NoiseStatistics& s) {
  out << "oilc noise: n = " << m.n << " waypoints, T_iter = " << m.t_iter << " s, k_f = " << m.kf_ss;
  if (!m.constant_gains()) out << " (SS) / " << m.kf_ds << " (DS)";
  out << ", k_l = " << m.kl_lateral << ", " << error_signal_name(m.mode)
      << " error, sigma = " << s.sigma * 1e3 << " mm, lateral force " << force << " N";
  if (s.touchdown_impulse_std > 0.0)
    out << ", touchdown impulses " << s.touchdown_impulse_std << " N s (std)";
  if (s.cop_offset_std > 0.0) out << ", CoP offsets " << s.cop_offset_std * 1e3 << " mm (std, per footstep)";
  if (s.sensor_position_std > 0.0 || s.sensor_velocity_std > 0.0) {
    out << ", sensor noise " << s.sensor_position_std * 1e3 << " mm / " << s.sensor_velocity_std * 1e3
        << " mm/s (std, per sample, before the filters)";
  }
  out << "\n";
  out << "  route: " << s.method << " (" << s.route_iterations << ")";
  if (s.spectral_radius) out << ", rho = " << std::setprecision(6) << *s.spectral_radius;
  out << "\n" << std::fixed << std::setprecision(4);
  out << "  stationary RMS [mm]:  u = v_l - v_d " << s.rms_offset * 1e3 << "   v_c - v_d "
      << s.rms_commanded_error * 1e3 << "   v_m - v_d " << s.rms_measured_error * 1e3 << "\n";
  out << "  e_m (lateral) [mm]:   repetitive " << s.repetitive_residual * 1e3 << "   stochastic RMS "
      << s.rms_measured_error * 1e3 << "   expected " << s.expected_e_m_lateral * 1e3 << "\n";
  out.unsetf(std::ios::floatfield);
}

nlohmann::json transient_metrics_json(const TransientMetrics& t) {
  nlohmann::json j;
  j["offset_amplification"] = t.offset_amplification;
  j["offset_peak_iteration"] = t.offset_peak_iteration;
  j["dcm_response"] = t.dcm_response;
  j["iterations_to_10x"] =
      t.iterations_to_10x ? nlohmann::json(*t.iterations_to_10x) : nlohmann::json(nullptr);
  j["iterations_examined"] = t.iterations_examined;
  j["units"] = {
      {"offset_amplification", "m/m"}, {"dcm_response", "m/m"}, {"iterations_to_10x", "iterations"}};
  return j;
}

}  // namespace oilc

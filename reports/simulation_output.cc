#include "reports/simulation_output.h"

#include <iomanip>

#include "oilc_version.h"

namespace oilc {

nlohmann::json parameters_json(const ParameterSet& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : p.specs()) {
    switch (s.type) {
      case ParameterSpec::Type::kReal:
        j[s.key] = p.real(s.key);
        break;
      case ParameterSpec::Type::kInteger:
        j[s.key] = p.integer(s.key);
        break;
      case ParameterSpec::Type::kBoolean:
        j[s.key] = p.boolean(s.key);
        break;
      case ParameterSpec::Type::kChoice:
      case ParameterSpec::Type::kPath:
        j[s.key] = p.text(s.key);
        break;
      case ParameterSpec::Type::kInterval: {
        const auto range = p.interval(s.key);
        j[s.key] = range ? nlohmann::json{range->first, range->second} : nlohmann::json(nullptr);
        break;
      }
    }
  }
  return j;
}

nlohmann::json simulation_json(const ParameterSet& p, const SimulationResult& r) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["parameters"] = parameters_json(p);
  j["units"] = {{"e_m", "m"}, {"e_c", "m"}, {"t", "s"}};
  j["waypoints_per_iteration"] = r.waypoints_per_iteration;
  j["simulated_time"] = r.simulated_time;
  j["ticks"] = r.ticks;
  j["max_dcm_tracking_error"] = r.max_dcm_error;
  nlohmann::json its = nlohmann::json::array();
  for (const auto& e : r.iterations) {
    its.push_back({{"index", e.index},
                   {"e_m", e.e_m},
                   {"e_c", e.e_c},
                   {"e_m_sagittal", e.e_m_sagittal},
                   {"e_m_lateral", e.e_m_lateral},
                   {"e_c_sagittal", e.e_c_sagittal},
                   {"e_c_lateral", e.e_c_lateral},
                   {"e_true", e.e_true}});
  }
  j["iterations"] = its;
  return j;
}

void write_trajectory_csv(std::ostream& out, const SimulationResult& r) {
  out << "t";
  for (const char* name : {"v_d", "v_l", "v_c", "v_m", "xi_d", "xi_l", "xi", "x"}) {
    for (const char* axis : {"x", "y", "z"}) out << ',' << name << '_' << axis;
  }
  out << '\n' << std::setprecision(10);
  for (const auto& row : r.trajectory) {
    out << row.t;
    for (const Eigen::Vector3d* v :
         {&row.v_d, &row.v_l, &row.v_c, &row.v_m, &row.xi_d, &row.xi_l, &row.xi, &row.x}) {
      out << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
    }
    out << '\n';
  }
}

void print_simulation_summary(std::ostream& out, const ParameterSet& p, const SimulationResult& r) {
  out << "oilc simulate: " << p.text("ilc.learner") << (p.boolean("ilc.enabled") ? "" : " (disabled)")
      << ", mode " << p.text("ilc.mode") << ", measurement " << p.text("measurement") << ", k_f SS/DS "
      << p.real("ilc.kf_ss") << "/" << p.real("ilc.kf_ds") << ", k_l sa/la " << p.real("ilc.kl_sagittal")
      << "/" << p.real("ilc.kl_lateral") << "\n";
  out << "  " << r.iterations.size() << " iterations of " << r.waypoints_per_iteration << " waypoints, "
      << std::fixed << std::setprecision(3) << r.simulated_time << " s simulated\n";
  out << "  iteration   e_m [mm]   e_c [mm]   e_m lateral [mm]\n";
  for (const auto& e : r.iterations) {
    out << "  " << std::setw(9) << e.index << std::setw(11) << std::setprecision(3) << 1e3 * e.e_m
        << std::setw(11) << 1e3 * e.e_c << std::setw(19) << 1e3 * e.e_m_lateral << "\n";
  }
  out.unsetf(std::ios::fixed);
}

}  // namespace oilc

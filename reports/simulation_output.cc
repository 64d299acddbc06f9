#include "reports/simulation_output.h"

#include <cstdio>
#include <iomanip>

#include "io/atomic_file.h"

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
      case ParameterSpec::Type::kText:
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

nlohmann::json simulation_json(const ParameterSet& p, const SimulationResult& r, PlantKind plant) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["plant"] = plant_name(plant);
  j["parameters"] = parameters_json(p);
  j["units"] = {{"e_m", "m"}, {"e_c", "m"}, {"t", "s"}, {"robot_mass", "kg"}, {"wall_time", "s"}};
  j["robot_mass"] = r.robot_mass;
  j["fell"] = r.fall.has_value();
  j["fall"] =
      r.fall ? nlohmann::json{{"time", r.fall->time}, {"cause", r.fall->cause}} : nlohmann::json(nullptr);
  j["wall_time"] = r.wall_time;
  j["real_time_factor"] = r.wall_time > 0.0 ? r.simulated_time / r.wall_time : 0.0;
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

void write_iteration_errors_csv(const std::string& path,
                                const std::vector<std::pair<std::string, SimulationResult>>& runs) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "run,iteration,e_m,e_c,e_true\n";
    char buf[256];
    for (const auto& [label, r] : runs) {
      for (const auto& e : r.iterations) {
        std::snprintf(buf, sizeof buf, "%s,%d,%.10g,%.10g,%.10g\n", label.c_str(), e.index, e.e_m, e.e_c,
                      e.e_true);
        os << buf;
      }
    }
  });
}

double mean_of_last_iterations(const SimulationResult& r, int k, bool true_error) {
  double s = 0.0;
  for (int i = static_cast<int>(r.iterations.size()) - k; i < static_cast<int>(r.iterations.size()); ++i) {
    s += true_error ? r.iterations[static_cast<size_t>(i)].e_true : r.iterations[static_cast<size_t>(i)].e_m;
  }
  return s / k;
}

void print_simulation_summary(std::ostream& out, const ParameterSet& p, const SimulationResult& r,
                              PlantKind plant) {
  out << "oilc simulate (" << plant_name(plant) << ", " << r.robot_mass
      << " kg): " << p.text("learning.learner") << (p.boolean("learning.enabled") ? "" : " (disabled)")
      << ", mode " << p.text("learning.mode") << ", measurement " << p.text("measurement") << ", k_f SS/DS "
      << p.real("learning.kf_ss") << "/" << p.real("learning.kf_ds") << ", k_l sa/la "
      << p.real("learning.kl_sagittal") << "/" << p.real("learning.kl_lateral") << "\n";
  out << "  " << r.iterations.size() << " iterations of " << r.waypoints_per_iteration << " waypoints, "
      << std::fixed << std::setprecision(3) << r.simulated_time << " s simulated\n";
  if (r.fall) {
    out << "  FELL at t = " << std::setprecision(3) << r.fall->time << " s: " << r.fall->cause
        << " (the iterations completed before are listed)\n";
  }
  out << "  iteration   e_m [mm]   e_c [mm]   e_m lateral [mm]\n";
  for (const auto& e : r.iterations) {
    out << "  " << std::setw(9) << e.index << std::setw(11) << std::setprecision(3) << 1e3 * e.e_m
        << std::setw(11) << 1e3 * e.e_c << std::setw(19) << 1e3 * e.e_m_lateral << "\n";
  }
  out.unsetf(std::ios::fixed);
}

namespace {

// The default with its unit; a key with no default (an uncertainty range) is "not set".
std::string default_text(const ParameterSpec& s) {
  if (s.default_value.empty()) return "not set";
  return s.default_value + (s.unit.empty() ? "" : " " + s.unit);
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void print_key_table(std::ostream& out, const std::vector<ParameterSpec>& specs, bool markdown,
                     const std::string& first_column) {
  if (markdown) {
    out << "| " << first_column << " | default | allowed | meaning |\n|---|---|---|---|\n";
    for (const auto& s : specs) {
      out << "| `" << s.key << "` | " << markdown_cell(default_text(s)) << " | " << markdown_cell(s.allowed())
          << " | " << markdown_cell(s.description) << " |\n";
    }
    return;
  }
  for (const auto& s : specs) {
    out << s.key << " = " << default_text(s) << "   (" << s.allowed() << ")  " << s.description << "\n";
  }
}

void print_alias_table(std::ostream& out, const std::vector<ParameterSpec>& simulation,
                       const std::vector<ParameterSpec>& gains, bool markdown) {
  if (markdown) out << "| old name | key | read in |\n|---|---|---|\n";
  for (const KeyAlias& a : key_aliases()) {
    const bool sim = canonical_key(a.alias, simulation) == a.key,
               gain = canonical_key(a.alias, gains) == a.key;
    const std::string where = sim && gain ? "configuration, gains file"
                              : sim       ? "configuration"
                                          : "gains file";
    if (markdown) {
      out << "| `" << a.alias << "` | `" << a.key << "` | " << where << " |\n";
    } else {
      out << a.alias << " -> " << a.key << "   (" << where << ")\n";
    }
  }
}

}  // namespace oilc

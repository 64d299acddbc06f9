#include "reports/validation_output.h"

#include <iomanip>
#include <sstream>

#include "oilc_version.h"
#include "reports/fit_output.h"

namespace oilc {
namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json axis_json(const AxisRate& a) {
  return {{"rate", optional_number(a.rate)},
          {"settled", a.settled},
          {"upper_bound", a.rate ? nlohmann::json(nullptr) : nlohmann::json(a.upper_bound)},
          {"window", {a.first, a.last}},
          {"floor", a.floor},
          {"difference_norms", a.norms}};
}

nlohmann::json radii_json(const AxisRadii& r) {
  return {{"sagittal", r.sagittal}, {"lateral", r.lateral}, {"overall", r.overall()}};
}

std::string rate_text(const AxisRate& a) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(4);
  if (a.rate) {
    os << *a.rate << " (differences " << a.first << " to " << a.last
       << (a.settled ? "" : ", not settled: a lower bound") << ")";
  } else {
    os << "< " << a.upper_bound << " (not resolved: at its floor within an iteration)";
  }
  return os.str();
}

}  // namespace

nlohmann::json validation_json(const ValidationResult& r, PlantKind plant, const std::string& gains_path) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["plant"] = plant_name(plant);
  j["gains"] = gains_path;
  j["iterations"] = r.measured ? r.measured->iterations : 0;
  j["robot_mass"] = r.run.robot_mass;
  j["fell"] = r.run.fall.has_value();
  j["fall"] = r.run.fall ? nlohmann::json{{"time", r.run.fall->time}, {"cause", r.run.fall->cause}}
                         : nlohmann::json(nullptr);
  if (r.measured) {
    j["measured_rate"] = {{"sagittal", axis_json(r.measured->sagittal)},
                          {"lateral", axis_json(r.measured->lateral)},
                          {"overall", optional_number(r.measured->rate)}};
  } else {
    j["measured_rate"] = nullptr;
  }
  j["nominal_spectral_radius"] = radii_json(r.nominal);
  const bool fitted = r.fit.samples > 0;
  j["fitted_spectral_radius"] = fitted ? radii_json(r.fitted) : nlohmann::json(nullptr);
  j["fitted_sampled_spectral_radius"] = fitted ? radii_json(r.fitted_sampled) : nlohmann::json(nullptr);
  if (fitted) {
    const nlohmann::json f = fit_json(std::nullopt, r.fit);
    nlohmann::json plant_fit;
    for (const char* k : {"kappa", "kappa_std", "mass_error_equivalent", "mass_error_equivalent_std",
                          "actuation_lag", "actuation_lag_std", "delay_samples", "plant_d", "plant_d_std",
                          "plant_rms", "dt", "model_b", "samples"})
      plant_fit[k] = f[k];
    j["fitted_plant"] = plant_fit;
  } else {
    j["fitted_plant"] = nullptr;
  }
  j["log_end"] = r.log_end;
  j["fitted_errors"] =
      fitted ? nlohmann::json{{"mass_error", r.fitted_plant.mass_error},
                              {"height_error", r.fitted_plant.height_error},
                              {"actuation_lag", r.fitted_plant.actuation_lag},
                              {"delay_samples", r.fitted_plant.delay_samples},
                              {"measured_force_scale", r.force_scale ? nlohmann::json(r.force_scale->scale)
                                                                     : nlohmann::json(nullptr)}}
             : nlohmann::json(nullptr);
  j["uncertainty_box"] =
      fitted ? nlohmann::json{{"mass_error", {r.box.mass_error.first, r.box.mass_error.second}},
                              {"height_error", {r.box.height_error.first, r.box.height_error.second}},
                              {"actuation_lag", {r.box.actuation_lag.first, r.box.actuation_lag.second}},
                              {"delay_samples", {r.box.delay_samples.first, r.box.delay_samples.second}}}
             : nlohmann::json(nullptr);
  j["robust_worst_case"] = fitted ? nlohmann::json{{"spectral_radius", r.robust.spectral_radius},
                                                   {"mass_error", r.robust.point.mass_error},
                                                   {"actuation_lag", r.robust.point.actuation_lag},
                                                   {"delay_samples", r.robust.point.delay_samples}}
                                  : nlohmann::json(nullptr);
  j["units"] = {{"rate", "per iteration"}, {"floor", "m"},         {"difference_norms", "m"},
                {"log_end", "s"},          {"actuation_lag", "s"}, {"delay_samples", "control samples"},
                {"robot_mass", "kg"}};
  return j;
}

void print_validation(std::ostream& out, const ValidationResult& r, PlantKind plant,
                      const std::string& gains_path) {
  const std::ios::fmtflags flags = out.flags();
  out << "oilc validate (" << plant_name(plant) << ", " << std::fixed << std::setprecision(2)
      << r.run.robot_mass << " kg): gains " << gains_path << "\n";
  if (r.run.fall) {
    out << "  FELL at t = " << std::setprecision(3) << r.run.fall->time << " s: " << r.run.fall->cause
        << "\n";
  }
  out << std::setprecision(4);
  if (r.measured) {
    out << "  measured rate      sagittal " << rate_text(r.measured->sagittal) << "\n"
        << "                     lateral  " << rate_text(r.measured->lateral) << "\n";
  }
  out << "  nominal rho        sagittal " << r.nominal.sagittal << ", lateral " << r.nominal.lateral
      << "  (the thesis's model of the gains file)\n";
  if (r.fit.samples > 0) {
    out << "  fitted plant       kappa " << r.fit.kappa << " +- " << r.fit.kappa_std << ", lag "
        << std::setprecision(2) << 1e3 * r.fit.actuation_lag << " ms, delay " << r.fit.delay_samples
        << " samples, d = (" << 1e3 * r.fit.d.x() << ", " << 1e3 * r.fit.d.y()
        << ") mm  [log t <= " << r.log_end << " s]\n";
    if (r.force_scale) {
      out << "  force sensors see  h " << std::setprecision(4) << r.force_scale->scale << " +- "
          << r.force_scale->scale_std << ": mass error " << r.fitted_plant.mass_error << ", height error "
          << std::setprecision(2) << 1e3 * r.fitted_plant.height_error << " mm\n";
    }
    out << std::setprecision(4) << "  fitted rho         sagittal " << r.fitted.sagittal << ", lateral "
        << r.fitted.lateral << "  (continuous time: the rate of smooth offsets)\n"
        << "  fitted rho, sampled sagittal " << r.fitted_sampled.sagittal << ", lateral "
        << r.fitted_sampled.lateral << "  (every mode of the loop at " << 1e3 * r.fit.dt << " ms)\n"
        << "  robust worst rho   " << r.robust.spectral_radius << " over the fit's box (sampled)\n";
  }
  if (r.measured && r.measured->rate) {
    out << "  |rho - measured|   nominal " << std::abs(r.nominal.overall() - *r.measured->rate);
    if (r.fit.samples > 0) out << ", fitted " << std::abs(r.fitted.overall() - *r.measured->rate);
    out << "\n";
  }
  out.flags(flags);
}

}  // namespace oilc

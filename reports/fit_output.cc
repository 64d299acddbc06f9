#include "reports/fit_output.h"

#include <cmath>
#include <iomanip>
#include <limits>

#include "io/atomic_file.h"

namespace oilc {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json pair(const Eigen::Vector2d& v) { return {number(v.x()), number(v.y())}; }

}  // namespace

nlohmann::json fit_json(const std::optional<DcmFit>& dcm, const std::optional<PlantFit>& plant) {
  nlohmann::json j;
  j["b"] = dcm ? number(dcm->b) : nullptr;
  j["b_std"] = dcm ? number(dcm->b_std) : nullptr;
  j["d"] = dcm ? pair(dcm->d) : nullptr;
  j["d_std"] = dcm ? pair(dcm->d_std) : nullptr;
  j["rms"] = dcm ? number(dcm->rms) : nullptr;
  j["iterations"] = dcm ? nlohmann::json(dcm->iterations) : nullptr;
  j["samples"] = dcm ? dcm->samples : plant ? plant->samples : 0;
  j["model_b"] = plant ? number(plant->model_b) : nullptr;
  j["dt"] = plant ? number(plant->dt) : nullptr;
  j["kappa"] = plant ? number(plant->kappa) : nullptr;
  j["kappa_std"] = plant ? number(plant->kappa_std) : nullptr;
  j["actuation_lag"] = plant ? number(plant->actuation_lag) : nullptr;
  j["actuation_lag_std"] = plant ? number(plant->actuation_lag_std) : nullptr;
  j["delay_samples"] = plant ? nlohmann::json(plant->delay_samples) : nullptr;
  j["mass_error_equivalent"] = plant ? number(plant->mass_error_equivalent()) : nullptr;
  j["mass_error_equivalent_std"] = plant ? number(plant->mass_error_equivalent_std()) : nullptr;
  j["plant_d"] = plant ? pair(plant->d) : nullptr;
  j["plant_d_std"] = plant ? pair(plant->d_std) : nullptr;
  j["plant_rms"] = plant ? number(plant->rms) : nullptr;
  if (plant) {
    nlohmann::json per = nlohmann::json::array();
    for (double r : plant->rms_per_delay) per.push_back(number(r));  // null: no convergence at that delay
    j["rms_per_delay"] = per;
  } else {
    j["rms_per_delay"] = nullptr;
  }
  j["units"] = {{"b", "s"},
                {"b_std", "s"},
                {"d", "m"},
                {"d_std", "m"},
                {"rms", "m"},
                {"model_b", "s"},
                {"dt", "s"},
                {"kappa", "-"},
                {"kappa_std", "-"},
                {"actuation_lag", "s"},
                {"actuation_lag_std", "s"},
                {"delay_samples", "control samples"},
                {"mass_error_equivalent", "-"},
                {"mass_error_equivalent_std", "-"},
                {"plant_d", "m"},
                {"plant_d_std", "m"},
                {"plant_rms", "m"},
                {"rms_per_delay", "m"}};
  return j;
}

void print_fit(std::ostream& out, const std::optional<DcmFit>& dcm, const std::optional<PlantFit>& plant) {
  out << "oilc fit (Ceres, " << (dcm ? dcm->samples : plant ? plant->samples : 0) << " samples)\n";
  if (dcm) {
    out << "  DCM stage: b = " << dcm->b << " +- " << dcm->b_std << " s, d = (" << dcm->d.x() << ", "
        << dcm->d.y() << ") +- (" << dcm->d_std.x() << ", " << dcm->d_std.y() << ") m, one-step residual RMS "
        << dcm->rms << " m\n    " << dcm->summary << "\n";
  }
  if (plant) {
    out << "  plant stage (model b = " << plant->model_b << " s, dt = " << plant->dt
        << " s): kappa = " << plant->kappa << " +- " << plant->kappa_std << " (mass_error equivalent "
        << plant->mass_error_equivalent() << " +- " << plant->mass_error_equivalent_std()
        << "), actuation lag = " << plant->actuation_lag << " +- " << plant->actuation_lag_std
        << " s, delay = " << plant->delay_samples << " samples, d = (" << plant->d.x() << ", " << plant->d.y()
        << ") +- (" << plant->d_std.x() << ", " << plant->d_std.y() << ") m, one-step residual RMS "
        << plant->rms << " m\n";
    out << "    RMS per delay [m]:";
    for (size_t k = 0; k < plant->rms_per_delay.size(); ++k) {
      out << " " << k << ": ";
      if (std::isfinite(plant->rms_per_delay[k]))
        out << plant->rms_per_delay[k];
      else
        out << "no convergence";
    }
    out << "\n    " << plant->summary << "\n";
  }
}

void write_uncertainty_yaml(std::ostream& out, const UncertaintyBox& box, const PlantFit& fit,
                            const std::string& log, double sigmas) {
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "# From `oilc fit --log " << log << "`: each estimate +- " << sigmas
      << " standard deviations, clipped to the key's range.\n"
      << "# kappa = " << fit.kappa << " +- " << fit.kappa_std
      << " is written as a mass error (1 / kappa - 1) with height_error 0: to the learning they are\n"
      << "# one force scale. Paste this map into the gains file of `oilc check --gains`.\n"
      << "uncertainty:\n"
      << "  mass_error: [" << box.mass_error.first << ", " << box.mass_error.second << "]\n"
      << "  height_error: [" << box.height_error.first << ", " << box.height_error.second << "]   # m\n"
      << "  actuation_lag: [" << box.actuation_lag.first << ", " << box.actuation_lag.second << "]   # s\n"
      << "  delay_samples: [" << box.delay_samples.first << ", " << box.delay_samples.second << "]\n";
  if (box.delay_samples.second > 0) {
    // The delay counts control samples of the log: the analysis must sample at that period.
    out << "# The delay is counted in samples of the log's period; keep one control: key in the file.\n"
        << "control:\n"
        << "  sample_time: " << fit.dt << "   # s\n";
  }
}

void write_fit_uncertainty(const FitRequest& q, const FitRun& run) {
  if (q.uncertainty_out.empty() || !run.box || !run.plant) return;
  write_file_atomically(
      q.uncertainty_out,
      [&](std::ostream& os) { write_uncertainty_yaml(os, *run.box, *run.plant, q.log, q.sigmas); },
      option_name(q.front_end, "uncertainty_out"));
}

}  // namespace oilc

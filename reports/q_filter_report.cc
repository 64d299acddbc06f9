#include "reports/q_filter_report.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/fixed_point.h"
#include "analysis/noise.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "oilc_version.h"

namespace oilc {

QFilterStudy q_filter_study() {
  QFilterStudy s;
  IterationModel& m = s.base;
  // dt_ILC = 0.02 s (n = 120), twice the thesis's 0.01 s: the dense spectra of the robust search
  // and the per-waypoint covariances of the noise analysis cost O(n^3) each, and every figure
  // here is one of the smoothing time, which refining dt_ILC leaves unchanged (the section's
  // test checks the 20 ms row against n = 240, w = 8).
  m.n = defaults::kWaypointsPerIteration / 2;
  m.t_iter = defaults::kIterationDuration;
  m.kf_ss = defaults::kForgettingFactor;
  m.kf_ds = defaults::kForgettingFactorDs;
  m.kl_lateral = m.kl_sagittal = defaults::kLearningGainLateral;
  m.mode = ErrorSignal::kMeasured;
  s.section41 = constant_gain_model(m.n, m.t_iter, defaults::kForgettingFactor, defaults::kLearningGain);
  s.box.mass_error = {-0.1, 0.3};
  s.box.actuation_lag = {0.0, 0.06};
  s.noise_sigma = 2e-3;
  s.push_force = 10.0;
  s.noise_mass_error = 0.1;
  s.noise_sample_time = 1e-3;
  // w = 0, 2, 8, 18 at dt_ILC = 0.02 s.
  s.smoothing_ms = {0.0, 20.0, 40.0, 60.0};
  return s;
}

int q_filter_width_for(double smoothing, double dt_ilc) {
  require_positive("dt_ILC", dt_ilc, "s");
  if (!(smoothing >= 0.0) || !std::isfinite(smoothing)) {
    throw InputError("smoothing time", "must be a finite number >= 0 [s]");
  }
  const double w = 2.0 * (smoothing / dt_ilc) * (smoothing / dt_ilc);  // sigma = dt_ILC sqrt(w / 2)
  const double r = std::round(w);
  if (std::abs(w - r) > 1e-9 * std::max(1.0, w) || r > 1e8) {
    throw InputError("smoothing time", "2 (smoothing / dt_ILC)^2 = " + std::to_string(w) +
                                           " is not a whole number of waypoints");
  }
  return static_cast<int>(r);
}

std::vector<QFilterRow> q_filter_rows(const QFilterStudy& s) {
  const double dt = s.base.waypoint_duration();
  std::vector<QFilterRow> rows(s.smoothing_ms.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i].smoothing_ms = s.smoothing_ms[i];
    rows[i].q_filter = q_filter_width_for(s.smoothing_ms[i] * 1e-3, dt);
  }
  // Three independent quantities per row: robust search, nominal spectra, noise statistics.
  tbb::parallel_for(size_t{0}, 3 * rows.size(), [&](size_t job) {
    QFilterRow& r = rows[job / 3];
    IterationModel m = s.base;
    m.q_filter = r.q_filter;
    switch (job % 3) {
      case 0: {
        const WorstCase wc = worst_case(m, s.box, RobustOptions{});
        r.worst_spectral_radius = wc.spectral_radius;
        r.worst_plant = wc.point;
        break;
      }
      case 1: {
        r.nominal_spectral_radius = spectral_radius_of(m);
        IterationModel k = s.section41;
        k.q_filter = r.q_filter;
        r.nominal_spectral_radius_section41 = spectral_radius_of(k);
        break;
      }
      default: {
        m.plant.mass_error = s.noise_mass_error;
        m.plant.sample_time = s.noise_sample_time;
        NoiseOptions o;
        o.sigma = s.noise_sigma;
        o.disturbance = disturbance_of_force(s.push_force, m.b, defaults::kMass);
        const NoiseStatistics st = noise_statistics(m, o);
        r.repetitive_residual = st.repetitive_residual;
        r.stochastic_rms = st.rms_measured_error;
        r.rms_offset = st.rms_offset;
      }
    }
  });
  for (const QFilterRow& r : rows) {
    for (double v : {r.worst_spectral_radius, r.nominal_spectral_radius, r.nominal_spectral_radius_section41,
                     r.repetitive_residual, r.stochastic_rms, r.rms_offset}) {
      if (!std::isfinite(v)) throw NumericalError("Q-filter report: a non-finite result");
    }
  }
  return rows;
}

std::vector<std::string> write_q_filter_data(const std::string& folder) {
  const QFilterStudy s = q_filter_study();
  const std::vector<QFilterRow> rows = q_filter_rows(s);
  std::string csv =
      "smoothing_ms,q_filter,worst_spectral_radius,worst_mass_error,worst_actuation_lag,"
      "nominal_spectral_radius,"
      "nominal_spectral_radius_section41,repetitive_residual,stochastic_rms,rms_offset\n";
  char line[512];
  for (const QFilterRow& r : rows) {
    std::snprintf(line, sizeof line, "%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  r.smoothing_ms, r.q_filter, r.worst_spectral_radius, r.worst_plant.mass_error,
                  r.worst_plant.actuation_lag, r.nominal_spectral_radius, r.nominal_spectral_radius_section41,
                  r.repetitive_residual, r.stochastic_rms, r.rms_offset);
    csv += line;
  }
  const IterationModel& m = s.base;
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["what"] =
      "the Q-filter over its smoothing time dt_ILC sqrt(w/2): what it buys (the worst spectral radius "
      "over a box of plant errors, as oilc robust searches it) and what it costs (the nominal spectral "
      "radius as oilc eig gives it; the repetitive residual and stochastic RMS of v_m - v_d as oilc "
      "noise gives them)";
  j["parameters"] = {{"waypoints", m.n},
                     {"t_iter", m.t_iter},
                     {"dt_ilc", m.waypoint_duration()},
                     {"kf_ss", m.kf_ss},
                     {"kf_ds", m.kf_ds},
                     {"kl", m.kl_lateral},
                     {"section41_kf", s.section41.kf_ss},
                     {"section41_kl", s.section41.kl_lateral},
                     {"mode", "measured"},
                     {"box",
                      {{"mass_error", {s.box.mass_error.first, s.box.mass_error.second}},
                       {"actuation_lag", {s.box.actuation_lag.first, s.box.actuation_lag.second}}}},
                     {"noise_sigma", s.noise_sigma},
                     {"push_force_lateral", s.push_force},
                     {"noise_mass_error", s.noise_mass_error},
                     {"noise_sample_time", s.noise_sample_time}};
  j["units"] = {{"smoothing_ms", "ms"},
                {"q_filter", "waypoints (half-width w)"},
                {"spectral_radius", "-"},
                {"repetitive_residual", "m"},
                {"stochastic_rms", "m"},
                {"rms_offset", "m"},
                {"t_iter", "s"},
                {"dt_ilc", "s"},
                {"noise_sigma", "m"},
                {"push_force_lateral", "N"},
                {"noise_sample_time", "s"},
                {"actuation_lag", "s"},
                {"worst_mass_error", "-"},
                {"worst_actuation_lag", "s"}};
  j["columns"] = {"smoothing_ms",
                  "q_filter",
                  "worst_spectral_radius",
                  "worst_mass_error",
                  "worst_actuation_lag",
                  "nominal_spectral_radius",
                  "nominal_spectral_radius_section41",
                  "repetitive_residual",
                  "stochastic_rms",
                  "rms_offset"};
  AtomicFileSet files("--output");
  files.add(folder + "/q_filter.csv", [&](std::ostream& os) { os << csv; });
  files.add(folder + "/q_filter.csv.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  files.commit();
  return {"q_filter.csv", "q_filter.csv.json"};
}

}  // namespace oilc

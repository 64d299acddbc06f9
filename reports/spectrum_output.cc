#include "reports/spectrum_output.h"

#include <cmath>
#include <iomanip>

#include "analysis/spectrum_routes.h"
#include "io/model_json.h"
#include "model/choice_names.h"
#include "oilc_version.h"
#include "reports/noise_output.h"

namespace oilc {

nlohmann::json spectrum_json(const IterationModel& m, const SpectrumReport& r) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(m);       // the key of every command's JSON (check, tune, locus, region)
  j["parameters"] = model_json(m);  // the same, the key these commands had first
  j["units"] = {{"t_iter", "s"}, {"waypoint_duration", "s"}, {"b", "s"}, {"kxi", "1/s"}};
  j["method"] = r.method;
  j["method_reason"] = r.reason;
  j["spectral_radius"] = r.spectral_radius;
  j["spectral_radius_uncertainty"] = r.rho_uncertainty;
  // Marginal (rho = 1 within its uncertainty) is neither stable nor unstable
  // (docs/lifted-model.md): the verdict must not depend on the route.
  j["marginal"] = r.marginal;
  j["stable"] = r.spectral_radius < 1.0 && !r.marginal;
  j["rule_kf_minus_kl_below_one"] = std::abs(m.kf_ss - m.kl_lateral) < 1.0;
  nlohmann::json ev = nlohmann::json::array();
  for (const Complex& z : r.eigenvalues) ev.push_back({z.real(), z.imag()});
  j["eigenvalues"] = ev;
  if (r.norm2) {
    j["norm2"] = *r.norm2;
  } else {
    j["norm2"] = nullptr;
    j["norm2_note"] =
        "not computed: not asked for (--no-norms), or the iteration matrix is too large to build";
  }
  if (r.transient) {
    j["transient_peak"] = r.transient->peak;
    j["transient_peak_power"] = r.transient->at;
    j["transient_powers_searched"] = r.transient->searched;
    j["transient_peak_complete"] = r.transient->complete;
  } else {
    j["transient_peak"] = nullptr;
    if (r.spectral_radius >= 1.0) j["transient_peak_note"] = "unbounded: rho >= 1";
  }
  return j;
}

EigenExtras eigen_extras(const IterationModel& m, const SpectrumReport& r, bool from_learned_reference) {
  EigenExtras x;
  if (r.norm2 && r.spectral_radius < 1.0 && m.turn_angle == 0.0 && m.n <= 2000) {
    x.transient = transient_metrics(m);
    if (from_learned_reference) {
      TransientMetricOptions learned;
      learned.start_on_learned_reference = true;
      x.transient_on_learned = transient_metrics(m, learned);
    }
  }
  if (polynomial_route_applies(m) && !m.needs_plane() && m.kf_ss != m.kl_lateral) {
    x.first_order_rho = first_order_spectral_radius(m.n, m.t_iter, m.b, m.kxi, m.kf_ss, m.kl_lateral);
    x.continuum_rho = continuum_spectral_radius(m.t_iter, m.b, m.kxi, m.kf_ss, m.kl_lateral);
    x.shift_parameter = rho_shift_parameter(m.t_iter, m.b, m.kxi, m.kf_ss, m.kl_lateral);
  }
  return x;
}

nlohmann::json eig_json(const IterationModel& m, const SpectrumReport& r, const EigenExtras& x) {
  nlohmann::json j = spectrum_json(m, r);
  j["transient_metrics"] = x.transient ? transient_metrics_json(*x.transient) : nlohmann::json(nullptr);
  j["transient_metrics_on_learned_reference"] =
      x.transient_on_learned ? transient_metrics_json(*x.transient_on_learned) : nlohmann::json(nullptr);
  j["rho_shift"] = x.first_order_rho ? nlohmann::json{{"first_order_spectral_radius", *x.first_order_rho},
                                                      {"continuum_spectral_radius", *x.continuum_rho},
                                                      {"shift_parameter", *x.shift_parameter}}
                                     : nlohmann::json(nullptr);
  return j;
}

void print_spectrum(std::ostream& out, const IterationModel& m, const SpectrumReport& r, int max_listed,
                    const EigenExtras& x) {
  out << "oilc eig: n = " << m.n << " waypoints, T_iter = " << m.t_iter << " s (T = " << m.waypoint_duration()
      << " s), k_f = " << m.kf_ss;
  if (!m.constant_gains()) out << " (SS) / " << m.kf_ds << " (DS)";
  out << ", k_l = " << m.kl_lateral;
  if (m.needs_plane())
    out << " (lateral) / " << m.kl_sagittal << " (sagittal), turn " << m.turn_angle * 180 / M_PI << " deg";
  if (!m.plant.is_nominal()) {
    const PlantMismatch& p = m.plant;
    out << "\n  plant: mass_error " << p.mass_error << ", height_error " << p.height_error
        << " m, actuation_lag " << p.actuation_lag << " s, delay " << p.delay_samples
        << " samples, measurement " << measurement_name(p.measurement);
    if (p.measurement == MeasurementKind::kDcmModel) out << " (" << p.lowpass_cutoff << " Hz)";
    out << (p.sample_time > 0.0 ? ", sampled at " + std::to_string(p.sample_time) + " s"
                                : std::string(", continuous time"));
  }
  out << "\n  method: " << r.method << " (" << r.reason << ")\n";
  out << std::setprecision(10);
  out << "  spectral radius rho = " << r.spectral_radius
      << (r.marginal ? "  (marginal: 1 within its uncertainty)"
                     : (r.spectral_radius < 1 ? "  (stable)" : "  (UNSTABLE)"))
      << "\n";
  out << "  rule |k_f - k_l| < 1: " << (std::abs(m.kf_ss - m.kl_lateral) < 1 ? "holds" : "violated") << "\n";
  if (r.norm2) {
    out << "  ||A||_2 = " << *r.norm2 << (*r.norm2 < 1 ? "  (monotonic in the 2-norm)" : "") << "\n";
  } else {
    out << "  ||A||_2 and transient peak: not computed (--no-norms, or the matrix is too large to build)\n";
  }
  if (r.transient) {
    out << "  transient peak max_k ||A^k||_2 = " << r.transient->peak << " at k = " << r.transient->at
        << (r.transient->complete ? ""
                                  : " (search stopped at k = " + std::to_string(r.transient->searched) + ")")
        << "\n";
  } else if (r.spectral_radius >= 1.0) {
    out << "  transient peak: unbounded (rho >= 1)\n";
  }
  if (x.transient) {
    const TransientMetrics& t = *x.transient;
    out << "  transient (lateral, m per m; converges as dt_ILC -> 0): a VRP offset profile grows up to "
        << t.offset_amplification << " x its largest deviation (iteration " << t.offset_peak_iteration
        << "), DCM error up to " << t.dcm_response << " m per m of offset; 10-fold reduction "
        << (t.iterations_to_10x ? "after " + std::to_string(*t.iterations_to_10x) + " iterations"
                                : "not within " + std::to_string(t.iterations_examined) + " iterations")
        << "\n";
  }
  out << "  largest eigenvalues (|lambda|, re, im):\n";
  for (int i = 0; i < std::min<int>(max_listed, static_cast<int>(r.eigenvalues.size())); ++i) {
    const Complex& z = r.eigenvalues[static_cast<size_t>(i)];
    out << "    " << std::abs(z) << "  " << z.real() << "  " << z.imag() << "\n";
  }
}

}  // namespace oilc

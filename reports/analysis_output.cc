#include "reports/analysis_output.h"

#include <cmath>
#include <iomanip>

#include "analysis/spectrum_routes.h"
#include "io/model_json.h"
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

namespace {
nlohmann::json offsets(const VrpOffsets& o) { return {{"v_m", o.measured}, {"v_c", o.commanded}}; }
}  // namespace

nlohmann::json fixed_point_json(const IterationModel& m, double force, double mass,
                                const FixedPointComparison& c) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(m);       // the key of every command's JSON (check, tune, locus, region)
  j["parameters"] = model_json(m);  // the same, the key these commands had first
  j["parameters"]["force_lateral"] = force;
  j["parameters"]["mass"] = mass;
  j["units"] = {{"v_m", "m"}, {"v_c", "m"}, {"force_lateral", "N"}, {"mass", "kg"}, {"d", "m"}};
  j["description"] = "converged lateral VRP minus desired VRP at the first waypoint instant";
  j["d"] = c.d;
  j["spectral_radius"] = c.spectral_radius;
  j["spectral_radius_uncertainty"] =
      std::isfinite(c.rho_uncertainty) ? nlohmann::json(c.rho_uncertainty) : nlohmann::json(nullptr);
  j["marginal"] = c.marginal;
  j["closed_form"] = c.closed_form ? offsets(*c.closed_form) : nlohmann::json(nullptr);
  j["lifted"] = c.marginal ? nlohmann::json(nullptr) : offsets(c.lifted);
  j["sparse"] = c.sparse ? offsets(*c.sparse) : nlohmann::json(nullptr);
  if (c.simulated) {
    j["simulated"] = offsets(c.simulated->first_waypoint);
    j["simulated"]["iterations"] = c.simulated->iterations;
    j["simulated"]["converged"] = c.simulated->converged;
    j["simulated"]["dt_s"] = c.simulation_dt;
  } else {
    j["simulated"] = nullptr;
  }
  if (!c.simulation_note.empty()) j["simulation_note"] = c.simulation_note;
  nlohmann::json diff;
  if (c.closed_form)
    diff["closed_form_minus_lifted"] =
        offsets({c.closed_form->measured - c.lifted.measured, c.closed_form->commanded - c.lifted.commanded});
  if (c.sparse)
    diff["sparse_minus_lifted"] =
        offsets({c.sparse->measured - c.lifted.measured, c.sparse->commanded - c.lifted.commanded});
  if (c.simulated)
    diff["simulated_minus_lifted"] = offsets({c.simulated->first_waypoint.measured - c.lifted.measured,
                                              c.simulated->first_waypoint.commanded - c.lifted.commanded});
  j["differences"] = diff;
  // With rho >= 1 the learning diverges: (I - A)^-1 c is an equilibrium it never reaches. A
  // marginal rho (1 within its uncertainty, as oilc eig calls it) has no offsets at all.
  j["converges"] = c.converges();
  if (c.marginal) {
    j["note"] =
        "rho = 1 within its uncertainty (marginal): the learning neither converges nor diverges; "
        "no offsets";
  } else if (!(c.spectral_radius < 1.0)) {
    j["note"] = "rho >= 1: the learning diverges; the offsets are an unstable equilibrium, not a limit";
  }
  return j;
}

void print_fixed_points(std::ostream& out, const IterationModel& m, double force,
                        const FixedPointComparison& c) {
  if (c.marginal) {
    out << "oilc fixed-point: rho = " << c.spectral_radius
        << " (marginal: 1 within its uncertainty): the learning does not converge, there are no converged "
           "VRP offsets\n";
    return;
  }
  if (!(c.spectral_radius < 1.0)) {
    out << "oilc fixed-point: rho = " << c.spectral_radius
        << " >= 1: the learning diverges, there are no converged VRP offsets\n";
    return;
  }
  out << "oilc fixed-point: standing, n = " << m.n << ", T_iter = " << m.t_iter << " s, k_f = " << m.kf_ss
      << ", k_l = " << m.kl_lateral << ", " << (m.mode == ErrorSignal::kMeasured ? "measured" : "commanded")
      << " mode, lateral force " << force << " N (d = " << c.d * 1e3 << " mm), rho = " << c.spectral_radius
      << "\n";
  out << "  converged VRP offsets at the first waypoint [mm]:    v_m - v_d      v_c - v_d\n"
      << std::fixed << std::setprecision(6);
  auto row = [&](const char* name, const VrpOffsets& o) {
    out << "  " << std::left << std::setw(44) << name << std::right << std::setw(14) << 1e3 * o.measured
        << std::setw(15) << 1e3 * o.commanded << "\n";
  };
  if (c.closed_form) row("closed form (3.72)/(3.73)", *c.closed_form);
  row("lifted (I - A)^-1 c", c.lifted);
  if (c.sparse) row("sparse periodic steady state (UMFPACK)", *c.sparse);
  if (c.simulated) row("closed-loop simulation", c.simulated->first_waypoint);
  if (!c.simulation_note.empty()) out << "  " << c.simulation_note << "\n";
  out.unsetf(std::ios::fixed);
}

}  // namespace oilc

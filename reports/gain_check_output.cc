#include "reports/gain_check_output.h"

#include <iomanip>
#include <sstream>

#include "io/model_json.h"

namespace oilc {
namespace {

// Enough digits to show why a value next to 1 passes or fails.
std::string exact(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

}  // namespace

std::string errors_text(const PlantMismatch& p) {
  std::ostringstream os;
  os << "mass_error " << p.mass_error << ", height_error " << p.height_error << " m, actuation_lag "
     << p.actuation_lag << " s, delay " << p.delay_samples << " samples";
  return os.str();
}

nlohmann::json check_json(const GainVerdict& v) {
  const SpectrumReport& s = v.spectrum;
  nlohmann::json j;
  j["pass"] = v.pass;
  j["spectral_radius"] = s.spectral_radius;
  j["spectral_radius_uncertainty"] = s.rho_uncertainty;
  j["marginal"] = v.marginal;
  j["margin"] = v.margin;
  j["norm2"] = s.norm2 ? nlohmann::json(*s.norm2) : nlohmann::json(nullptr);
  j["transient_peak"] = s.transient ? nlohmann::json(s.transient->peak) : nlohmann::json(nullptr);
  j["rule_kf_minus_kl_below_one"] = v.rule_says_stable;
  j["method"] = s.method;
  j["model"] = model_json(v.model);
  if (v.robust) {
    j["uncertainty"] = box_json(v.box);
    j["worst_spectral_radius"] = v.robust->spectral_radius;
    j["worst_point"] = plant_errors_json(v.robust->point);
    j["robust_evaluations"] = v.robust->evaluations;
  } else {
    j["uncertainty"] = nullptr;
    j["worst_spectral_radius"] = nullptr;
    j["worst_point"] = nullptr;
  }
  return j;
}

void print_check(std::ostream& out, const GainVerdict& v) {
  const SpectrumReport& s = v.spectrum;
  const double bound = 1.0 - v.margin;
  const double decisive =
      v.robust ? std::max(v.robust->spectral_radius, s.spectral_radius) : s.spectral_radius;
  if (v.marginal) {
    out << "FAIL (marginal)  rho = " << exact(s.spectral_radius) << " lies within its numerical uncertainty "
        << s.rho_uncertainty << " of 1: the spectrum cannot tell stable from unstable (no learning "
        << "contraction, at best bounded powers)  [n = " << v.model.n << ", T_iter = " << v.model.t_iter
        << " s, " << s.method << "]\n";
    if (v.robust) {
      out << "  worst case over the uncertainty box: rho = " << v.robust->spectral_radius << " at "
          << errors_text(v.robust->point) << "\n";
    }
    return;  // no "diverges" note: rho = 1 within the arithmetic is not divergence
  }
  out << (v.pass ? "PASS" : "FAIL") << "  rho = " << s.spectral_radius;
  if (v.robust) out << " nominal, worst case over the uncertainty box " << v.robust->spectral_radius;
  out << (v.pass ? " <= " : " > ") << bound << " (margin " << v.margin << ")";
  if (!v.pass && decisive <= bound * (1.0 + 1e-9)) out << " [rho = " << exact(decisive) << "]";
  if (s.norm2) out << "  ||A||_2 = " << *s.norm2;
  if (s.transient) out << "  transient peak = " << s.transient->peak << " (k = " << s.transient->at << ")";
  out << "  [n = " << v.model.n << ", T_iter = " << v.model.t_iter << " s, " << s.method << "]\n";
  if (v.robust) {
    out << "  worst plant in the box: " << errors_text(v.robust->point) << " (" << v.robust->grid_points
        << " grid points + refinement, " << v.robust->evaluations << " spectra)\n";
  }
  if (v.rule_says_stable && decisive >= 1.0) {
    out << "note: the thesis's rule |k_f - k_l| < 1 accepts these gains, but rho >= 1"
        << (s.spectral_radius < 1.0 ? " for a plant in the uncertainty box" : "")
        << ": the learning diverges\n";
  }
}

nlohmann::json robust_json(const IterationModel& m, const RobustReport& r) {
  nlohmann::json j;
  j["worst_spectral_radius"] = r.worst.spectral_radius;
  j["worst_point"] = plant_errors_json(r.worst.point);
  j["nominal_spectral_radius"] = r.nominal_spectral_radius;
  j["margin_scale"] = r.margin_scale_defined ? nlohmann::json(r.margin_scale) : nlohmann::json(nullptr);
  j["margin_scale_capped"] = r.margin_scale_capped;
  j["margin_scale_cap"] = r.options.scale_cap;
  // What the margin scale stands for: the scaled box clipped to the keys' ranges.
  j["margin_scale_box"] = r.margin_scale_defined ? box_json(r.margin_box) : nlohmann::json(nullptr);
  j["margin_scale_box_clipped"] = r.margin_box_clipped;
  nlohmann::json sens = nlohmann::json::object(), units = nlohmann::json::object(),
                 sides = nlohmann::json::object();
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  for (const Sensitivity& s : r.sensitivities) {
    sens[s.error] = s.available ? nlohmann::json(s.value) : nlohmann::json(nullptr);
    units[s.error] = "1/" + (s.unit.empty() ? std::string("(-)") : s.unit);
    sides[s.error] = {{"up", opt(s.up)}, {"down", opt(s.down)}, {"smooth", s.smooth}};
  }
  j["sensitivities"] = sens;
  j["sensitivities_one_sided"] = sides;
  j["sensitivity_units"] = units;
  j["uncertainty"] = box_json(r.box);
  j["search"] = {{"grid_per_range", r.options.grid},
                 {"delay_points", r.options.delay_points},
                 {"delay_values_searched", r.worst.delays_searched},
                 {"all_delay_values_searched", r.worst.all_delays},
                 {"grid_points", r.worst.grid_points},
                 {"refine_starts", r.options.refine_starts},
                 {"refine_evaluations", r.options.refine_evaluations},
                 {"quick_grid_per_range", r.options.quick_grid},
                 {"scale_tolerance", r.options.scale_tolerance},
                 {"evaluations", r.evaluations}};
  j["model"] = model_json(m);
  return j;
}

void print_robust(std::ostream& out, const IterationModel& m, const RobustReport& r) {
  out << "oilc robust: n = " << m.n << " waypoints, T_iter = " << m.t_iter << " s, "
      << (m.plant.sample_time > 0.0 ? "sampled at " + std::to_string(m.plant.sample_time) + " s"
                                    : std::string("continuous time"))
      << ", measurement " << measurement_name(m.plant.measurement) << "\n";
  out << "  nominal plant: rho = " << r.nominal_spectral_radius << "\n";
  out << "  worst case over the box: rho = " << r.worst.spectral_radius << " at "
      << errors_text(r.worst.point)
      << (r.worst.spectral_radius < 1.0 ? "  (stable throughout)" : "  (UNSTABLE)") << "\n";
  out << "    searched: " << r.worst.grid_points << " grid points (" << r.options.grid << " per range, "
      << (r.worst.all_delays
              ? "every delay value"
              : std::to_string(r.worst.delays_searched) + " delay values: the worst may lie between them")
      << "), then BOBYQA from the best " << r.options.refine_starts << "\n";
  if (!r.margin_scale_defined) {
    out << "  margin scale: not defined (the nominal errors do not lie in the box, or the box is a point)\n";
  } else if (r.margin_scale_capped) {
    out << "  margin scale: stable up to " << r.options.scale_cap << " times the box (the cap)\n";
  } else {
    out << "  margin scale: the box scaled by up to " << r.margin_scale
        << " about the nominal plant is stable (bisection to " << r.options.scale_tolerance << ")\n";
  }
  if (r.margin_scale_defined && !r.margin_box_clipped.empty()) {
    // The scaled box reaches beyond a key's range: say what was searched, not the scaled box.
    const nlohmann::json searched = box_json(r.margin_box), given = box_json(r.box);
    out << "    clipped to the keys' ranges at that scale, so what was searched is";
    for (const std::string& e : r.margin_box_clipped) {
      out << " " << e << " [" << searched[e][0].get<double>() << ", " << searched[e][1].get<double>() << "]";
    }
    out << " (the box given: ";
    for (size_t i = 0; i < r.margin_box_clipped.size(); ++i) {
      const std::string& e = r.margin_box_clipped[i];
      out << (i ? ", " : "") << e << " [" << given[e][0].get<double>() << ", " << given[e][1].get<double>()
          << "]";
    }
    out << ")\n";
  }
  out << "  sensitivities d rho / d error at the nominal plant:";
  for (const Sensitivity& s : r.sensitivities) {
    out << "  " << s.error << " ";
    if (s.available)
      out << s.value << (s.unit.empty() ? "" : " /" + s.unit);
    else
      out << "n/a (continuous time)";
    if (!s.smooth) out << " (kink: up " << *s.up << ", down " << *s.down << ")";
  }
  out << "\n  " << r.evaluations << " spectra computed\n";
}

nlohmann::json tune_json(const TuningSpec& s, const TuningResult& r) {
  return {{"kl", r.kl},
          {"kf_ds", r.kf_ds},
          {"worst_spectral_radius", r.worst_rho},
          {"converges", r.converges},
          {"marginal", r.marginal},
          {"t_iter", s.t_iters},
          {"spectral_radius_per_t_iter", r.rho_per_t_iter},
          {"evaluations", r.evaluations},
          {"algorithm", r.algorithm},
          {"over_uncertainty_box", s.box.has_value()},
          {"model", model_json(s.base)}};
}

void print_tune(std::ostream& out, const TuningSpec& s, const TuningResult& r) {
  out << "oilc tune (" << r.algorithm << ", " << r.evaluations << " evaluations): k_l = " << r.kl
      << ", k_f in DS = " << r.kf_ds << ", k_f in SS = " << s.base.kf_ss << "\n";
  for (size_t i = 0; i < s.t_iters.size(); ++i) {
    out << "  T_iter = " << s.t_iters[i] << " s: rho = " << r.rho_per_t_iter[i] << "\n";
  }
  out << "  worst-case rho = " << r.worst_rho
      << (s.box ? " (over the timings and the gains file's uncertainty box)" : "") << "\n";
  if (!r.converges) {
    out << "  DOES NOT CONVERGE: "
        << (r.marginal ? "rho = 1 within its uncertainty (marginal)" : "worst-case rho >= 1")
        << "; no gain of the search range converges at these timings (widen --kl-range or change "
           "--t-iter)\n";
  }
  if (!s.base.plant.is_nominal()) out << "  plant: " << errors_text(s.base.plant) << "\n";
}

}  // namespace oilc

#include "reports/gain_check_output.h"

#include <iomanip>
#include <sstream>

#include "analysis/gain_tuning.h"
#include "analysis/spectrum_routes.h"
#include "io/model_json.h"
#include "model/choice_names.h"

namespace oilc {

std::string errors_text(const PlantMismatch& p) {
  std::ostringstream os;
  os << "mass_error " << p.mass_error << ", height_error " << p.height_error << " m, actuation_lag "
     << p.actuation_lag << " s, delay " << p.delay_samples << " samples";
  return os.str();
}

namespace {

// Enough digits to show why a value next to 1 passes or fails.
std::string exact(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

// The per-axis lines of check and robust: each axis's nominal rho and worst case, and which sets
// the answer.
void print_axis_lines(std::ostream& out, const std::vector<AxisRadius>& nominal,
                      const std::vector<AxisWorstCase>* worst, const std::string& deciding,
                      const char* mark) {
  if (nominal.empty()) {
    out << "  axes: turning couples the sagittal and the lateral loop: one answer for the plane\n";
    return;
  }
  if (nominal.size() == 1) return;  // alike axes: the line above is each axis's
  for (const AxisRadius& a : nominal) {
    out << "  " << a.axis << " (k_l = " << a.kl << "): rho = " << a.spectral_radius;
    if (worst) {
      for (const AxisWorstCase& w : *worst) {
        if (w.axis == a.axis) out << ", worst case " << w.spectral_radius << " at " << errors_text(w.point);
      }
    }
    out << (a.axis == deciding ? mark : "") << "\n";
  }
}

nlohmann::json axes_json(const std::vector<AxisRadius>& nominal, const std::vector<AxisWorstCase>* worst) {
  nlohmann::json axes = nlohmann::json::array();
  for (const AxisRadius& a : nominal) {
    nlohmann::json x = {{"axis", a.axis}, {"kl", a.kl}, {"spectral_radius", a.spectral_radius}};
    x["worst_spectral_radius"] = nullptr;
    x["worst_point"] = nullptr;
    if (worst) {
      for (const AxisWorstCase& w : *worst) {
        if (w.axis != a.axis) continue;
        x["worst_spectral_radius"] = w.spectral_radius;
        x["worst_point"] = plant_errors_json(w.point);
      }
    }
    axes.push_back(x);
  }
  return axes;  // empty: turning couples the axes
}

}  // namespace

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
  j["axes"] = axes_json(v.axes, v.robust ? &v.robust->axes : nullptr);
  j["deciding_axis"] = v.deciding_axis.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.deciding_axis);
  if (v.robust) {
    j["uncertainty"] = box_json(v.box);
    j["worst_spectral_radius"] = v.robust->spectral_radius;
    j["worst_point"] = plant_errors_json(v.robust->point);
    j["robust_evaluations"] = v.robust->evaluations;
    j["robust_delay_values_searched"] = v.robust->delays_searched;
    j["robust_all_delay_values_searched"] = v.robust->all_delays;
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
    print_axis_lines(out, v.axes, v.robust ? &v.robust->axes : nullptr, v.deciding_axis,
                     "  <- this axis decides the verdict");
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
        << (v.robust->grid_points == 1 ? " grid point" : " grid points")
        << (v.axes.size() > 1 ? " per axis" : "") << " + refinement, " << v.robust->evaluations
        << " spectra)\n";
    if (!v.robust->all_delays) {
      out << "  delay: " << v.robust->delays_searched << " of the box's "
          << v.box.delay_samples.second - v.box.delay_samples.first + 1
          << " values searched: the worst may lie between them\n";
    }
  }
  print_axis_lines(out, v.axes, v.robust ? &v.robust->axes : nullptr, v.deciding_axis,
                   "  <- this axis decides the verdict");
  if (v.model.mode == ErrorSignal::kCommanded) {
    out << "note: commanded-error learning converges the commanded VRP to the plan (e_c); what separates the "
           "measured VRP from the commanded one (a push, the contact-force lag, a model error) stays in e_m "
           "(docs/gain-selection.md, \"Measured or commanded error\")\n";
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
  j["axes"] = axes_json(r.nominal_axes, &r.worst.axes);
  j["deciding_axis"] =
      r.worst.deciding_axis.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.worst.deciding_axis);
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
      << "), then BOBYQA from the best " << r.options.refine_starts
      << (r.nominal_axes.size() > 1 ? ", on each axis" : "") << "\n";
  print_axis_lines(out, r.nominal_axes, &r.worst.axes, r.worst.deciding_axis, "  <- the worst case's axis");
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

namespace {

// Its name in kTunedAxisChoices.
const char* tuned_axes_name(TunedAxes a) {
  const size_t i = a == TunedAxes::kBoth ? 0 : a == TunedAxes::kSagittal ? 1 : 2;
  return kTunedAxisChoices[i].c_str();
}

// The gains-file keys the result sets, with their values as printed (kPastedDigits).
std::vector<std::pair<std::string, double>> tuned_keys(const TuningSpec& s, const TuningResult& r) {
  std::vector<std::pair<std::string, double>> keys;
  if (s.tune_kl && s.axes != TunedAxes::kLateral) keys.emplace_back("kl_sagittal", r.kl);
  if (s.tune_kl && s.axes != TunedAxes::kSagittal) keys.emplace_back("kl_lateral", r.kl);
  if (s.tune_kf_ds) keys.emplace_back("kf_ds", r.kf_ds);
  return keys;
}

}  // namespace

nlohmann::json tune_json(const TuningSpec& s, const TuningResult& r) {
  nlohmann::json lines = nlohmann::json::object();
  for (const auto& [key, value] : tuned_keys(s, r)) lines["learning." + key] = value;
  nlohmann::json axes = nlohmann::json::array();
  for (const AxisRadius& a : r.axes) {
    axes.push_back({{"axis", a.axis}, {"kl", a.kl}, {"worst_spectral_radius", a.spectral_radius}});
  }
  const std::string objective = objective_axis(s);
  return {
      {"kl", s.tune_kl ? nlohmann::json(r.kl) : nlohmann::json(nullptr)},
      {"kf_ds", r.kf_ds},
      {"tuned_axes", tuned_axes_name(s.axes)},
      {"objective_axis", objective.empty() ? nlohmann::json(nullptr) : nlohmann::json(objective)},
      {"worst_spectral_radius", r.worst_rho},
      {"converges", r.converges},
      {"marginal", r.marginal},
      {"t_iter", s.t_iters},
      {"spectral_radius_per_t_iter", r.rho_per_t_iter},
      {"axes", axes},
      {"all_axes_worst_spectral_radius", r.all_axes_rho},
      {"deciding_axis", r.deciding_axis.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.deciding_axis)},
      {"gains_file", lines},
      {"evaluations", r.evaluations},
      {"algorithm", r.algorithm},
      {"over_uncertainty_box", s.box.has_value()},
      {"model", model_json(s.base)}};
}

void print_tune(std::ostream& out, const TuningSpec& s, const TuningResult& r) {
  out << "oilc tune (" << r.algorithm << ", " << r.evaluations << " evaluations): ";
  if (!s.tune_kl) {
    out << "k_l as in the gains file (sagittal " << s.base.kl_sagittal << ", lateral " << s.base.kl_lateral
        << ")";
  } else if (s.axes == TunedAxes::kBoth) {
    out << "k_l = " << r.kl << " on both axes";
  } else {
    out << "k_l," << tuned_axes_name(s.axes) << " = " << r.kl << " (the "
        << (s.axes == TunedAxes::kSagittal ? "lateral" : "sagittal") << " axis keeps the gains file's "
        << (s.axes == TunedAxes::kSagittal ? s.base.kl_lateral : s.base.kl_sagittal) << ")";
  }
  out << ", k_f in DS = " << r.kf_ds << ", k_f in SS = " << s.base.kf_ss << "\n";
  const std::string objective = objective_axis(s);
  if (!objective.empty()) out << "  the objective: the " << objective << " axis alone (rho below is its)\n";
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
  if (r.axes.size() > 1) {
    for (const AxisRadius& a : r.axes) {
      const bool tuned = s.tune_kl && (s.axes == TunedAxes::kBoth || a.axis == tuned_axes_name(s.axes));
      out << "  " << a.axis << " (k_l = " << a.kl << (tuned ? ", tuned" : ", the gains file's")
          << "): worst-case rho = " << a.spectral_radius
          << (a.axis == r.deciding_axis ? "  <- the largest" : "") << "\n";
    }
  } else if (r.axes.empty()) {
    out << "  axes: turning couples the sagittal and the lateral loop: one answer for the plane\n";
  }
  const std::string tuned = tuned_axes_name(s.axes);
  if (objective.empty() && s.tune_kl && s.axes != TunedAxes::kBoth && r.axes.size() > 1 &&
      r.deciding_axis != tuned) {
    out << "  note: the objective covers both axes (k_f in DS moves both) and the " << r.deciding_axis
        << " axis, which keeps the gains file's k_l, sets it: k_l," << tuned
        << " is only one of the gains that keep its axis below that (--tune kl tunes it alone)\n";
  }
  if (r.all_axes_rho >= 1.0 && r.converges) {
    out << "  note: with these gains the " << r.deciding_axis
        << " axis does not converge (rho = " << r.all_axes_rho
        << "): oilc check fails the gains file until that axis changes too\n";
  }
  out << "  gains-file lines (they replace those keys of the learning: block):\n";
  out << "    learning:\n";
  std::ostringstream v;
  v.precision(kPastedDigits);
  for (const auto& [key, value] : tuned_keys(s, r)) {
    v.str("");
    v << value;
    out << "      " << key << ": " << v.str() << "\n";
  }
}

}  // namespace oilc

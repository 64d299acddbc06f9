#include "reports/pareto_output.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "analysis/gain_tuning.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/model_json.h"
#include "model/errors.h"
#include "oilc_version.h"
#include "reports/gain_check_output.h"

namespace oilc {

namespace {

// Its name in kTunedGainChoices.
const char* tuned_name(const TuningSpec& t) {
  const size_t i = t.tune_kl && t.tune_kf_ds ? 2 : t.tune_kl ? 0 : 1;
  return kTunedGainChoices[i].c_str();
}

void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) throw NumericalError("tune --objective pareto: a non-finite value in the CSV");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  s += buf;
}

}  // namespace

nlohmann::json pareto_point_json(const ParetoPoint& p) {
  nlohmann::json j = {{"kl", p.kl},
                      {"kf_ds", p.kf_ds},
                      {"converges", p.converges},
                      {"worst_spectral_radius", p.worst_spectral_radius},
                      {"spectral_radius_per_t_iter", p.spectral_radius_per_t_iter},
                      {"iterations_to_10x", nullptr},
                      {"stochastic_rms", nullptr},
                      {"stochastic_rms_per_t_iter", p.stochastic_rms_per_t_iter},
                      {"on_front", p.on_front},
                      {"round", p.round}};
  if (p.iterations_to_10x) j["iterations_to_10x"] = *p.iterations_to_10x;
  if (p.stochastic_rms) j["stochastic_rms"] = *p.stochastic_rms;
  return j;
}

nlohmann::json pareto_json(const ParetoSpec& s, const ParetoResult& r) {
  const TuningSpec& t = s.tuning;
  nlohmann::json front = nlohmann::json::array();
  for (size_t i : r.front) front.push_back(pareto_point_json(r.points[i]));
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["objective"] = "pareto";
  j["convergence"] = convergence_name(s.convergence);
  j["noise_sigma"] = s.noise_sigma;
  j["t_iter"] = t.t_iters;
  j["tune"] = tuned_name(t);
  j["points"] = s.points;
  j["refine"] = s.refine;
  j["kl_range"] = {t.kl_lo, t.kl_hi};
  j["kf_ds_range"] = {t.kf_ds_lo, t.kf_ds_hi};
  j["kl_spacing"] = r.kl_spacing;
  j["kf_ds_spacing"] = r.kf_ds_spacing;
  j["over_uncertainty_box"] = t.box.has_value();
  j["evaluated"] = r.points.size();
  j["front"] = front;
  j["units"] = {{"worst_spectral_radius", "-"},
                {"iterations_to_10x", "iterations"},
                {"stochastic_rms", "m"},
                {"noise_sigma", "m"},
                {"t_iter", "s"}};
  j["model"] = model_json(t.base);
  return j;
}

void print_pareto(std::ostream& out, const ParetoSpec& s, const ParetoResult& r) {
  const TuningSpec& t = s.tuning;
  out << "oilc tune --objective pareto: " << r.front.size() << " of " << r.points.size()
      << " gains on the front of " << convergence_name(s.convergence)
      << " against the stochastic RMS of v_m - v_d"
      << " (noise sigma " << s.noise_sigma << " m on the error signal; worst over T_iter";
  for (size_t i = 0; i < t.t_iters.size(); ++i) out << (i ? ", " : " ") << t.t_iters[i];
  out << " s" << (t.box ? ", rho also over the gains file's uncertainty box" : "") << ")\n";
  out << "       k_l   k_f in DS   worst rho   iterations to 10x   stochastic RMS [m]   RMS / sigma\n";
  for (size_t i : r.front) {
    const ParetoPoint& p = r.points[i];
    std::ostringstream line;
    line << std::setprecision(6) << std::setw(10) << p.kl << std::setw(12) << p.kf_ds << std::setw(12)
         << p.worst_spectral_radius << std::setw(20)
         << (p.iterations_to_10x ? std::to_string(*p.iterations_to_10x) : std::string("not reached"))
         << std::setw(21) << *p.stochastic_rms << std::setw(14) << *p.stochastic_rms / s.noise_sigma;
    out << line.str() << "\n";
  }
  long diverging = 0;
  for (const ParetoPoint& p : r.points) diverging += p.converges ? 0 : 1;
  if (diverging > 0)
    out << "  " << diverging << " gains evaluated do not converge (rho >= 1): never on the front\n";
  if (!t.base.plant.is_nominal()) out << "  plant: " << errors_text(t.base.plant) << "\n";
}

void write_pareto_csv(const ParetoSpec& s, const ParetoResult& r, const std::string& path,
                      const nlohmann::json& extra) {
  std::string csv =
      "kl,kf_ds,converges,worst_spectral_radius,iterations_to_10x,stochastic_rms,on_front,round\n";
  for (const ParetoPoint& p : r.points) {
    append_number(csv, p.kl);
    csv += ',';
    append_number(csv, p.kf_ds);
    csv += p.converges ? ",1," : ",0,";
    append_number(csv, p.worst_spectral_radius);
    csv += ',';
    if (p.iterations_to_10x) csv += std::to_string(*p.iterations_to_10x);
    csv += ',';
    if (p.stochastic_rms) append_number(csv, *p.stochastic_rms);
    csv += p.on_front ? ",1," : ",0,";
    csv += std::to_string(p.round) + "\n";
  }
  Fnv1a64 checksum;
  checksum.update(csv);
  nlohmann::json j = pareto_json(s, r);
  j["command"] = "tune --objective pareto";
  j["csv"] = {{"rows", r.points.size()}, {"bytes", checksum.bytes()}, {"fnv1a64", checksum.hex()}};
  for (const auto& [key, value] : extra.items()) j[key] = value;
  AtomicFileSet files;  // the CSV and its sidecar replace the old pair together, or neither does
  files.add(path, [&](std::ostream& os) { os << csv; });
  files.add(path + ".json", [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  files.commit();
}

}  // namespace oilc

#include "reports/frequency_output.h"

#include <cmath>
#include <cstdio>

#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/model_json.h"
#include "oilc_version.h"

namespace oilc {
namespace {

nlohmann::json coefficients(const std::vector<long double>& c) {
  nlohmann::json a = nlohmann::json::array();
  for (long double x : c) a.push_back(static_cast<double>(x));
  return a;
}

}  // namespace

nlohmann::json frequency_json(const IterationModel& m, const FrequencyResponse& r,
                              const RadiusEstimate& rho) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["parameters"] = model_json(m);
  j["what"] =
      "H = Q / P with p(lambda) = lambda^n P(lambda) - Q(lambda), lambda the step-map eigenvalue; "
      "certificate: H stable and max |H(e^{i theta})| < 1 imply rho < 1 (sufficient, not necessary)";
  j["source"] = r.h.source;
  j["dt_ilc"] = r.h.dt;
  j["P"] = coefficients(r.h.P);
  j["Q"] = coefficients(r.h.Q);
  j["max_gain"] = r.maximum.gain;
  j["theta_at_max"] = r.maximum.theta;
  j["frequency_at_max"] = r.maximum.frequency;
  // max |H| < max_gain_upper_bound, proved without sampling error (analysis/frequency.h); null
  // where the bound could not be resolved.
  j["max_gain_upper_bound"] = r.bound.resolved ? nlohmann::json(r.bound.upper) : nlohmann::json(nullptr);
  j["nyquist_frequency"] = 1.0 / (2.0 * r.h.dt);
  nlohmann::json poles = nlohmann::json::array();
  for (Complex p : r.poles) poles.push_back({p.real(), p.imag()});
  j["poles"] = poles;
  j["poles_outside"] = r.poles_outside;
  j["poles_allowed_outside"] = r.h.spurious;
  j["h_stable"] = r.h_stable;
  j["certified"] = r.certified;
  j["spectral_radius"] = rho.rho;
  // 1 within its uncertainty: neither stable nor unstable, as oilc eig says (docs/lifted-model.md).
  j["marginal"] = rho.marginal;
  j["stable"] = rho.rho < 1.0 && !rho.marginal;
  // The closed-form upper k_l edge near lambda = 1 (nominal plant only; docs/thesis-claims.md).
  const bool nominal = r.h.source == "four-term";
  j["same_waypoint_weight_ratio"] =
      nominal ? nlohmann::json(same_waypoint_weight_ratio(m)) : nlohmann::json(nullptr);
  j["approximate_upper_kl_edge"] =
      nominal ? nlohmann::json(approximate_upper_learning_gain_edge(m)) : nlohmann::json(nullptr);
  j["certified_upper_kl_edge"] =
      nominal ? nlohmann::json(certified_upper_learning_gain_edge(m)) : nlohmann::json(nullptr);
  j["points"] = r.points.size();
  j["units"] = {{"theta", "rad per waypoint (dt_ILC)"},
                {"frequency", "Hz, theta / (2 pi dt_ILC)"},
                {"dt_ilc", "s"},
                {"magnitude", "-"},
                {"phase", "rad, arg H in (-pi, pi]"},
                {"coefficients", "ascending powers of lambda"}};
  return j;
}

void print_frequency(std::ostream& out, const IterationModel& m, const FrequencyResponse& r,
                     const RadiusEstimate& rho) {
  char line[512];
  std::snprintf(line, sizeof line, "loop transfer H = Q/P (%s polynomial), n = %d, dt_ILC = %.6g s\n",
                r.h.source.c_str(), m.n, r.h.dt);
  out << line;
  std::snprintf(line, sizeof line,
                "max |H(e^{i theta})| = %.12g at theta = %.9g rad per waypoint (%.9g Hz; Nyquist %.6g Hz)\n",
                r.maximum.gain, r.maximum.theta, r.maximum.frequency, 1.0 / (2.0 * r.h.dt));
  out << line;
  if (r.bound.resolved) {
    std::snprintf(line, sizeof line, "max |H| < %.9g on the whole circle (proved by branch and bound)\n",
                  r.bound.upper);
  } else {
    std::snprintf(line, sizeof line, "max |H|: no upper bound resolved (branch and bound unfinished)\n");
  }
  out << line;
  std::snprintf(line, sizeof line,
                "H stable: %s (%d of %zu poles on or outside the unit circle, %d allowed%s)\n",
                r.h_stable ? "yes" : "no", r.poles_outside, r.poles.size(), r.h.spurious,
                r.h.spurious ? ": the factor (1 - gamma lambda)" : "");
  out << line;
  out << "certificate (H stable and max |H| < 1 => rho < 1): "
      << (r.certified ? "holds: stable" : "does not hold (says nothing: the condition is only sufficient)")
      << "\n";
  std::snprintf(line, sizeof line, "exact spectral radius rho = %.12g (%s)\n", rho.rho,
                rho.marginal    ? "marginal: 1 within its uncertainty"
                : rho.rho < 1.0 ? "stable"
                                : "unstable");
  out << line;
  if (r.h.source == "four-term") {
    std::snprintf(line, sizeof line,
                  "upper k_l edge: approximation %.10g, certified (1 + k_f) / (1 + r) = %.10g, r = zeta E "
                  "w_n / (1 - E) = %.6g\n",
                  approximate_upper_learning_gain_edge(m), certified_upper_learning_gain_edge(m),
                  same_waypoint_weight_ratio(m));
    out << line;
  }
}

void write_frequency_csv(const std::string& path, const IterationModel& m, const FrequencyResponse& r,
                         const RadiusEstimate& rho) {
  std::string csv = "theta,frequency_hz,magnitude,phase,re,im\n";
  char line[512];
  for (const FrequencyPoint& p : r.points) {
    // No dB column: H = 0 (k_f = k_l on the nominal plant) would print -inf.
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.theta, p.frequency,
                  p.magnitude, p.phase, p.H.real(), p.H.imag());
    csv += line;
  }
  nlohmann::json j = frequency_json(m, r, rho);
  j["csv"] = {{"columns", {"theta", "frequency_hz", "magnitude", "phase", "re", "im"}},
              {"rows", r.points.size()},
              {"nyquist_note", "theta in [0, pi]; H(e^{-i theta}) is the conjugate (real coefficients)"}};
  AtomicFileSet files("--output");
  files.add(path, [&](std::ostream& os) { os << csv; });
  files.add(path + ".json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  files.commit();
}

nlohmann::json certified_intervals_json(const std::vector<CertifiedInterval>& intervals) {
  nlohmann::json a = nlohmann::json::array();
  for (const CertifiedInterval& c : intervals) a.push_back({c.lo, c.hi});
  return a;
}

void print_certified_intervals(std::ostream& out, const std::vector<CertifiedInterval>& intervals) {
  out << "certified (max |H| < 1, H stable) k_l intervals:";
  if (intervals.empty()) out << " none";
  char line[128];
  for (const CertifiedInterval& c : intervals) {
    std::snprintf(line, sizeof line, " [%.10g, %.10g]", c.lo, c.hi);
    out << line;
  }
  out << "\n";
}

}  // namespace oilc

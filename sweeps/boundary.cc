#include "sweeps/boundary.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>

#include "analysis/spectrum_routes.h"
#include "model/errors.h"

namespace oilc {
namespace {

using Cx = std::complex<double>;

double rho_with_gain(const IterationModel& base, FreeGain free, double g, SpectrumMethod method) {
  return spectral_radius_of(with_free_gain(base, free, g), method);
}

}  // namespace

double bisect_sign_change(const std::function<double(double)>& f, double a, double b, double tol) {
  double fa = f(a);
  // Halve until the bracket is within tol or no double lies strictly inside it; a fixed count
  // of halvings (it was 200) leaves a wide bracket [1e-3, 1e60] wider than 0.1.
  for (int it = 0; it < 4400 && std::abs(b - a) > tol; ++it) {
    const double mid = 0.5 * (a + b);
    if (!(mid > std::min(a, b) && mid < std::max(a, b))) break;
    const double fm = f(mid);
    if ((fm < 0) == (fa < 0)) {
      a = mid;
      fa = fm;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

namespace {

// Real crossings of the free gain from the unit-circle condition (theta route).
std::vector<double> theta_crossings(const IterationModel& m, FreeGain free) {
  const int n = m.n;
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  const double E = w.E, kappa = w.zeta * w.E * w.weight(n);
  const double kf = m.kf_ss, kl = m.kl_lateral;
  auto gain = [&](double theta) -> Cx {
    const Cx z = std::polar(1.0, theta), Z = std::polar(1.0, n * theta);
    if (free == FreeGain::kLearningGain) return (z - E) * (kf - Z) / ((z - E) - kappa * Z);
    return Z + kl - kl * kappa * Z / (z - E);
  };
  std::vector<double> out;
  auto keep = [&](double theta) {
    const Cx g = gain(theta);
    // A real gain (relative to its size) is a crossing; a sign change of Im through a pole is not.
    if (std::isfinite(g.real()) && std::abs(g.imag()) <= 1e-9 * std::max(1.0, std::abs(g)) &&
        std::abs(g.real()) < 1e7) {
      out.push_back(g.real());
    }
  };
  keep(0.0);
  keep(M_PI);
  const long M = 32L * (n + 1);
  double t0 = 0.0, f0 = gain(0.0).imag();
  for (long j = 1; j <= M; ++j) {
    const double t1 = M_PI * static_cast<double>(j) / static_cast<double>(M);
    const double f1 = gain(t1).imag();
    if (j < M && f1 == 0.0) keep(t1);
    if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0)) {
      const double root = bisect_sign_change([&](double t) { return gain(t).imag(); }, t0, t1, 1e-15);
      keep(root);
    }
    t0 = t1;
    f0 = f1;
  }
  std::sort(out.begin(), out.end());
  out.erase(
      std::unique(out.begin(), out.end(),
                  [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }),
      out.end());
  return out;
}

}  // namespace

IterationModel with_free_gain(const IterationModel& base, FreeGain free, double g) {
  IterationModel m = base;
  if (free == FreeGain::kLearningGain) {
    m.kl_lateral = g;
    m.kl_sagittal = base.kl_sagittal == base.kl_lateral ? g : base.kl_sagittal;
  } else {
    // Constant gains stay constant: kf_ds + (g - kf_ss) rounds to a value next to g, which
    // would turn the model into a varying-gain one (dense route, no polynomial).
    m.kf_ds = base.constant_gains() ? g : base.kf_ds + (g - base.kf_ss);
    m.kf_ss = g;
  }
  return m;
}

StabilityIntervals stability_intervals(const IterationModel& m, FreeGain free, double lo, double hi,
                                       double tolerance, int scan_points, bool force_scan,
                                       SpectrumMethod method) {
  validate(m);
  require_finite("range start", lo);
  require_finite("range end", hi);
  if (!(hi > lo)) throw InputError("range", "needs FROM < TO");
  require_in_range("tolerance", tolerance, 1e-14, 1e-2);
  if (scan_points == 0) {
    scan_points = polynomial_route_applies(m) && method != SpectrumMethod::kDense ? 4000 : 200;
  }
  require_int_in_range("scan points", scan_points, 10, 100000000);
  StabilityIntervals out;
  out.search_lo = lo;
  out.search_hi = hi;
  out.tolerance = tolerance;
  auto f = [&](double g) { return rho_with_gain(m, free, g, method) - 1.0; };

  std::vector<double> candidates;
  if (!force_scan && polynomial_route_applies(m) && !m.needs_plane()) {
    out.route = "theta";
    for (double g : theta_crossings(m, free)) {
      if (g > lo && g < hi) candidates.push_back(g);
    }
  } else {
    out.route = "scan";
    double g0 = lo, f0 = f(lo);
    for (int j = 1; j <= scan_points; ++j) {
      const double g1 = lo + (hi - lo) * j / scan_points;
      const double f1 = f(g1);
      if ((f0 < 0) != (f1 < 0)) candidates.push_back(bisect_sign_change(f, g0, g1, 0.1 * tolerance));
      g0 = g1;
      f0 = f1;
    }
  }
  out.crossings = candidates;
  // Stable pieces between consecutive candidate points, decided at their midpoints.
  std::vector<double> pts = {lo};
  pts.insert(pts.end(), candidates.begin(), candidates.end());
  pts.push_back(hi);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double a = pts[i], b = pts[i + 1];
    if (b - a <= 0.0) continue;
    // A stretch is stable when rho < 1 beyond doubt at its midpoint: a marginal midpoint (rho = 1
    // within its uncertainty, e.g. k_l = 0 with |k_f| = 1 along a whole stretch) is not.
    const RadiusEstimate mid = spectral_radius_estimate(with_free_gain(m, free, 0.5 * (a + b)), method);
    if (mid.marginal || mid.rho >= 1.0) continue;
    if (!out.intervals.empty() && out.intervals.back().hi == a) {
      out.intervals.back().hi = b;  // a tangency inside a stable stretch
    } else {
      out.intervals.push_back({a, b, i == 0, false});
    }
  }
  for (auto& iv : out.intervals) {
    iv.hi_open = iv.hi == hi;
    iv.lo_open = iv.lo == lo;
    // Confirm each finite end: rho - 1 must change sign across [end - tol, end + tol]. The theta
    // route's value (accurate to rounding) is kept; otherwise the bracket is bisected.
    auto polish = [&](double end) {
      const double d = std::max(tolerance, 1e-12 * std::max(1.0, std::abs(end)));
      const bool below = f(end - d) < 0, above = f(end + d) < 0;
      if (below == above) {
        throw NumericalError("boundary: rho - 1 does not change sign across the end " + std::to_string(end) +
                             " +- " + std::to_string(d));
      }
      return out.route == "theta" ? end : bisect_sign_change(f, end - d, end + d, 0.5 * tolerance);
    };
    if (!iv.lo_open) iv.lo = polish(iv.lo);
    if (!iv.hi_open) iv.hi = polish(iv.hi);
  }
  return out;
}

namespace {

const CertifiedInterval* first_outside(const std::vector<CertifiedInterval>& certified,
                                       const StabilityIntervals& s) {
  for (const CertifiedInterval& c : certified) {
    bool inside = false;
    for (const GainInterval& e : s.intervals) {
      const double slack_lo = s.tolerance + 1e-12 * std::max(1.0, std::abs(e.lo));
      const double slack_hi = s.tolerance + 1e-12 * std::max(1.0, std::abs(e.hi));
      if (c.lo >= e.lo - slack_lo && c.hi <= e.hi + slack_hi) inside = true;
    }
    if (!inside) return &c;
  }
  return nullptr;
}

}  // namespace

bool certified_inside_exact(const std::vector<CertifiedInterval>& certified, const StabilityIntervals& s) {
  return first_outside(certified, s) == nullptr;
}

void require_certified_inside_exact(const std::vector<CertifiedInterval>& certified,
                                    const StabilityIntervals& s) {
  if (const CertifiedInterval* c = first_outside(certified, s)) {
    throw NumericalError("boundary: the certified interval [" + std::to_string(c->lo) + ", " +
                         std::to_string(c->hi) + "] is not inside an exact stable interval");
  }
}

CriticalDuration critical_iteration_duration(const IterationModel& m, double t_lo, double t_hi, int samples,
                                             double tolerance) {
  validate(m);
  require_positive("t-iter range start", t_lo, "s");
  if (!(t_hi > t_lo)) throw InputError("t-iter range", "needs FROM < TO");
  require_int_in_range("samples", samples, 10, 10000000);
  CriticalDuration out;
  out.search_lo = t_lo;
  out.search_hi = t_hi;
  auto f = [&](double t) {
    IterationModel x = m;
    x.t_iter = t;
    return spectral_radius_of(x) - 1.0;
  };
  double a = t_lo, fa = f(t_lo);
  for (int j = 1; j <= samples; ++j) {
    const double b = t_lo * std::pow(t_hi / t_lo, static_cast<double>(j) / samples);
    const double fb = f(b);
    if ((fa < 0) != (fb < 0)) out.crossings.push_back(bisect_sign_change(f, a, b, tolerance));
    a = b;
    fa = fb;
  }
  out.stable_at_upper_end = fa < 0;
  out.critical = out.crossings.empty() ? (out.stable_at_upper_end ? t_lo : t_hi) : out.crossings.back();
  return out;
}

}  // namespace oilc

#include "analysis/frequency.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/characteristic_polynomial.h"
#include "analysis/mismatch_model.h"
#include "analysis/mismatch_polynomial.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/limits.h"

namespace oilc {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
using LComplex = std::complex<long double>;

LComplex horner(const std::vector<long double>& c, LComplex z) {
  LComplex s(0.0L, 0.0L);
  for (size_t k = c.size(); k-- > 0;) s = s * z + c[k];
  return s;
}

// Drops exact zero leading coefficients.
std::vector<long double> trimmed(std::vector<long double> c) {
  while (c.size() > 1 && c.back() == 0.0L) c.pop_back();
  return c;
}

// Roots of a polynomial with real coefficients (ascending) by its companion matrix.
std::vector<Complex> polynomial_roots(const std::vector<long double>& c0) {
  const std::vector<long double> c = trimmed(c0);
  const int d = static_cast<int>(c.size()) - 1;
  if (d < 1) return {};
  using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  LMatrix C = LMatrix::Zero(d, d);
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0L;
  for (int i = 0; i < d; ++i) C(i, d - 1) = -c[static_cast<size_t>(i)] / c.back();
  const Eigen::EigenSolver<LMatrix> es(C, false);
  if (es.info() != Eigen::Success) throw NumericalError("frequency: the poles of H could not be computed");
  std::vector<Complex> out;
  for (int i = 0; i < d; ++i) {
    const LComplex r = es.eigenvalues()(i);
    out.emplace_back(static_cast<double>(r.real()), static_cast<double>(r.imag()));
  }
  return out;
}

double gain_at(const LoopTransfer& h, double theta) {
  const LComplex z = std::polar(1.0L, static_cast<long double>(theta));
  const LComplex p = horner(h.P, z), q = horner(h.Q, z);
  const long double ap = std::abs(p);
  if (ap == 0.0L) return std::numeric_limits<double>::infinity();
  return static_cast<double>(std::abs(q) / ap);
}

}  // namespace

Complex LoopTransfer::operator()(Complex lambda) const {
  const LComplex z(lambda.real(), lambda.imag());
  const LComplex r = horner(Q, z) / horner(P, z);
  return {static_cast<double>(r.real()), static_cast<double>(r.imag())};
}

Complex LoopTransfer::characteristic(Complex lambda) const {
  const LComplex z(lambda.real(), lambda.imag());
  const LComplex r = std::pow(z, n) * horner(P, z) - horner(Q, z);
  return {static_cast<double>(r.real()), static_cast<double>(r.imag())};
}

LoopTransfer loop_transfer(const IterationModel& m) {
  validate(m);
  if (!m.constant_gains())
    throw InputError("kf-ds", "the frequency view needs constant gains (k_f equal in SS and DS)");
  if (m.terminal != TerminalAnchor::kAnalysis)
    throw InputError("terminal", "the frequency view needs the analysis terminal");
  if (m.turn_angle != 0.0)
    throw InputError("turn-angle", "the frequency view takes one axis: give 0 (turning couples the axes)");
  if (m.needs_plane() && m.kl_sagittal != m.kl_lateral)
    throw InputError("kl-sagittal", "the frequency view takes one axis: give the same k_l on both axes");
  if (m.q_filter > 0)
    throw InputError("q-filter",
                     "the frequency view has no Q-filter: its polynomials are those of the "
                     "unfiltered learning step (give 0)");
  // The automatic route must be a polynomial one; what is left to refuse after the checks above
  // is a plant block too large for the mismatch polynomial (a long delay).
  std::string reason;
  const SpectrumRoute route = spectrum_route(m, SpectrumMethod::kAuto, &reason);
  if (route != SpectrumRoute::kFourTerm && route != SpectrumRoute::kMismatch)
    throw InputError("delay-samples", "the frequency view needs the split polynomial (" + reason + ")");
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  LoopTransfer h;
  h.n = m.n;
  h.dt = m.waypoint_duration();
  if (route == SpectrumRoute::kFourTerm) {
    // p = (lambda - E)(lambda^n - c) - K lambda^n = lambda^n (lambda - E - K) - c (lambda - E).
    const FourTermPolynomial p = characteristic_polynomial(w, m.n, m.kf_ss, m.kl_lateral);
    const long double E = p.E, K = p.K.real(), c = p.c.real();
    h.P = {-(E + K), 1.0L};
    h.Q = {-c * E, c};
    h.spurious = 0;
    h.source = "four-term";
  } else {
    // lambda^n P_m + Q_m = (1 - gamma lambda) chi: H = -Q_m / P_m, one spurious root 1/gamma.
    const PlantBlock block = plant_block(m.plant, w, m.mode);
    const SplitPolynomial s = mismatch_polynomial(block, w, m.n, m.kf_ss, m.kl_lateral);
    h.P = s.P_extended;
    h.Q = s.Q_extended;
    for (long double& q : h.Q) q = -q;
    h.spurious = 1;
    h.source = "mismatch";
  }
  return h;
}

std::vector<Complex> transfer_poles(const LoopTransfer& h) { return polynomial_roots(h.P); }

LoopGainMaximum max_loop_gain(const LoopTransfer& h) {
  const int degree = static_cast<int>(std::max(h.P.size(), h.Q.size()));
  const int M = std::max(4096, 8 * degree);
  std::vector<double> thetas;
  thetas.reserve(static_cast<size_t>(M + 200));
  for (int j = 0; j <= M; ++j) thetas.push_back(kPi * j / M);
  for (int j = 0; j <= 120; ++j) thetas.push_back(1e-7 * std::pow(10.0, 5.0 * j / 120.0));  // 1e-7 .. 1e-2
  for (const auto& roots : {polynomial_roots(h.P), polynomial_roots(h.Q)}) {
    for (Complex r : roots) thetas.push_back(std::abs(std::arg(r)));
  }
  std::sort(thetas.begin(), thetas.end());
  thetas.erase(std::unique(thetas.begin(), thetas.end()), thetas.end());
  std::vector<double> g(thetas.size());
  for (size_t j = 0; j < thetas.size(); ++j) g[j] = gain_at(h, thetas[j]);
  LoopGainMaximum best;
  best.gain = -1.0;
  auto consider = [&](double theta, double value) {
    if (!std::isfinite(value)) throw NumericalError("frequency: H has a pole on the unit circle");
    if (value > best.gain) {
      best.gain = value;
      best.theta = theta;
    }
  };
  const size_t last = thetas.size() - 1;
  for (size_t j = 0; j <= last; ++j) {
    const bool left = j == 0 || g[j] >= g[j - 1], right = j == last || g[j] >= g[j + 1];
    if (!(left && right)) {
      consider(thetas[j], g[j]);
      continue;
    }
    // Golden-section search for the maximum inside the neighbouring samples.
    double a = thetas[j == 0 ? 0 : j - 1], b = thetas[j == last ? last : j + 1];
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - r * (b - a), x2 = a + r * (b - a);
    double f1 = gain_at(h, x1), f2 = gain_at(h, x2);
    for (int it = 0; it < 200 && b - a > 1e-13; ++it) {
      if (f1 < f2) {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + r * (b - a);
        f2 = gain_at(h, x2);
      } else {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - r * (b - a);
        f1 = gain_at(h, x1);
      }
    }
    consider(thetas[j], g[j]);
    consider(x1, f1);
    consider(x2, f2);
  }
  best.frequency = best.theta / (2.0 * kPi * h.dt);
  return best;
}

namespace {

// sum_j j^p |r_j|: a bound of the p-th theta-derivative of R(e^{i theta}) on the whole circle.
long double derivative_bound(const std::vector<long double>& r, int p) {
  long double s = 0.0L;
  for (size_t j = 0; j < r.size(); ++j) s += std::pow(static_cast<long double>(j), p) * std::abs(r[j]);
  return s;
}

// |R(e^{i theta})|^2 = sum_k a_k cos(k theta), a_0 = sum_j r_j^2, a_k = 2 sum_j r_j r_{j+k}.
std::vector<long double> squared_magnitude_cosines(const std::vector<long double>& r) {
  std::vector<long double> a(r.size(), 0.0L);
  for (size_t k = 0; k < r.size(); ++k) {
    for (size_t j = 0; j + k < r.size(); ++j) a[k] += r[j] * r[j + k];
    if (k > 0) a[k] *= 2.0L;
  }
  return a;
}

// R(z) and z dR/dz (= -i dR(e^{i theta})/d theta on the circle) by Horner.
std::pair<LComplex, LComplex> value_and_slope(const std::vector<long double>& r, LComplex z) {
  LComplex v(0.0L, 0.0L), d(0.0L, 0.0L);
  for (size_t k = r.size(); k-- > 0;) {
    d = d * z + v;
    v = v * z + r[k];
  }
  return {v, z * d};
}

}  // namespace

GainTest loop_gain_below(const LoopTransfer& h, double c, long max_evaluations) {
  require_finite("c", c);
  if (!(c > 0.0)) throw InputError("c", "the level must be > 0");
  const long double level = c, u = std::numeric_limits<long double>::epsilon();
  // Bound 1, the cosine polynomial T = |Q|^2 - c^2 |P|^2 = sum_k a_k cos(k theta): on the
  // interval T <= T(m) + d |T'(m)| + d^2 / 2 sum_k k^2 |a_k|; tight to second order where T' = 0.
  const std::vector<long double> aq = squared_magnitude_cosines(h.Q), ap = squared_magnitude_cosines(h.P);
  std::vector<long double> a(std::max(aq.size(), ap.size()), 0.0L);
  for (size_t k = 0; k < aq.size(); ++k) a[k] += aq[k];
  for (size_t k = 0; k < ap.size(); ++k) a[k] -= level * level * ap[k];
  // Rounding: every a_k and every term of T(m) is a sum of products |r_i r_j| at most
  // (sum_j |q_j|)^2 + c^2 (sum_j |p_j|)^2 in total, cancellations included, and the cosine
  // recurrence adds an error growing with k; t_round bounds both, generously.
  const long double q1 = derivative_bound(h.Q, 0), p1 = derivative_bound(h.P, 0);
  const long double size = q1 * q1 + level * level * p1 * p1;
  const long double terms = static_cast<long double>(a.size() + 1);
  const long double t_round = 64.0L * terms * terms * u * size;
  long double curvature = terms * terms * t_round;  // sum k^2 |a_k| bounds |T''|, rounding included
  for (size_t k = 0; k < a.size(); ++k) curvature += static_cast<long double>(k * k) * std::abs(a[k]);
  // Bound 2, Q and P by Horner (accurate where both nearly vanish and T's coefficients cancel):
  // |Q| <= |Q(m)| + d |Q_theta(m)| + d^2 / 2 sum_j j^2 |q_j|, |P| >= the same with minus signs.
  const long double q2 = derivative_bound(h.Q, 2), p2 = derivative_bound(h.P, 2);
  const long double q_round = 8.0L * (h.Q.size() + 1) * u * q1;
  const long double p_round = 8.0L * (h.P.size() + 1) * u * p1;
  const long double dq_round = 8.0L * (h.Q.size() + 1) * u * derivative_bound(h.Q, 1);
  const long double dp_round = 8.0L * (h.P.size() + 1) * u * derivative_bound(h.P, 1);
  long evaluations = 0;
  bool above = false;
  // Whether |H| < c is proved on [mid - half, mid + half] by either bound.
  auto proved = [&](long double mid, long double half) {
    ++evaluations;
    const long double c1 = std::cos(mid), s1 = std::sin(mid);
    long double ck = 1.0L, sk = 0.0L, t = 0.0L, slope = 0.0L;  // cos(k mid), sin(k mid) by recurrence
    for (size_t k = 0; k < a.size(); ++k) {
      t += a[k] * ck;
      slope -= static_cast<long double>(k) * a[k] * sk;
      const long double next = ck * c1 - sk * s1;
      sk = sk * c1 + ck * s1;
      ck = next;
    }
    if (t + half * std::abs(slope) + 0.5L * half * half * curvature < -t_round) return true;
    const LComplex z = std::polar(1.0L, mid);
    const auto [q, dq] = value_and_slope(h.Q, z);
    const auto [p, dp] = value_and_slope(h.P, z);
    const long double aq_m = std::abs(q), ap_m = std::abs(p);
    if (aq_m - q_round > level * (ap_m + p_round)) above = true;  // |H(e^{i mid})| > c beyond rounding
    const long double q_hi = aq_m + half * (std::abs(dq) + dq_round) + 0.5L * half * half * q2 + q_round;
    const long double p_lo = ap_m - half * (std::abs(dp) + dp_round) - 0.5L * half * half * p2 - p_round;
    return p_lo > 0.0L && q_hi < level * p_lo;
  };
  // The start: 128 intervals, finer towards theta = 0 where poles near lambda = 1 make narrow
  // peaks; unproved intervals are halved, widest first (the start changes the cost, not the answer).
  std::vector<long double> edges;
  for (int j = 0; j <= 128; ++j) edges.push_back(static_cast<long double>(kPi) * j / 128);
  for (int j = 0; j <= 40; ++j) edges.push_back(1e-7L * std::pow(10.0L, 5.0L * j / 40.0L));
  edges.push_back(0.0L);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  using Piece = std::pair<long double, long double>;  // (half, mid): a max-heap on the half-width
  std::vector<Piece> open;
  for (size_t j = 0; j + 1 < edges.size(); ++j) {
    const long double mid = 0.5L * (edges[j] + edges[j + 1]), half = 0.5L * (edges[j + 1] - edges[j]);
    if (!proved(mid, half)) open.emplace_back(half, mid);
  }
  std::make_heap(open.begin(), open.end());
  for (;;) {
    if (above) return GainTest::kAbove;
    if (open.empty()) return GainTest::kBelow;  // proved on every interval
    const Piece top = open.front();
    if (evaluations + 2 > max_evaluations || top.first < 1e-18L) return GainTest::kUnresolved;
    std::pop_heap(open.begin(), open.end());
    open.pop_back();
    for (long double side : {-0.5L, 0.5L}) {
      const long double mid = top.second + side * top.first, half = 0.5L * top.first;
      if (!proved(mid, half)) {
        open.emplace_back(half, mid);
        std::push_heap(open.begin(), open.end());
      }
    }
  }
}

LoopGainBound loop_gain_bound(const LoopTransfer& h, double tolerance) {
  require_in_range("tolerance", tolerance, 1e-15, 1.0);
  LoopGainBound out;
  out.lower = max_loop_gain(h).gain;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double c = std::max(out.lower * (1.0 + tolerance), std::numeric_limits<double>::min());
    const GainTest t = loop_gain_below(h, c);
    if (t == GainTest::kBelow) {
      out.upper = c;
      out.resolved = true;
      return out;
    }
    if (t == GainTest::kUnresolved) break;
    out.lower = c;  // a sample above c exists: max |H| > c
  }
  out.upper = std::numeric_limits<double>::infinity();
  return out;
}

namespace {

struct Verdict {
  std::vector<Complex> poles;
  int outside = 0;
  bool h_stable = false;
};

Verdict pole_verdict(const LoopTransfer& h) {
  Verdict v;
  v.poles = transfer_poles(h);
  for (Complex p : v.poles) {
    if (std::abs(p) >= 1.0) ++v.outside;
  }
  v.h_stable = v.outside == h.spurious;
  return v;
}

}  // namespace

FrequencyResponse frequency_response(const IterationModel& m, int points) {
  require_int_in_range("points", points, 2, 10000000);
  FrequencyResponse r;
  r.h = loop_transfer(m);
  r.points.reserve(static_cast<size_t>(points));
  for (int j = 0; j < points; ++j) {
    FrequencyPoint p;
    p.theta = kPi * j / (points - 1);
    p.frequency = p.theta / (2.0 * kPi * r.h.dt);
    p.H = r.h(std::polar(1.0, p.theta));
    if (!std::isfinite(p.H.real()) || !std::isfinite(p.H.imag()))
      throw NumericalError("frequency: H has a pole on the unit circle at theta = " +
                           std::to_string(p.theta));
    p.magnitude = std::abs(p.H);
    p.phase = std::arg(p.H);
    r.points.push_back(p);
  }
  r.maximum = max_loop_gain(r.h);
  const Verdict v = pole_verdict(r.h);
  r.poles = v.poles;
  r.poles_outside = v.outside;
  r.h_stable = v.h_stable;
  r.bound = loop_gain_bound(r.h);
  r.certified = r.h_stable && loop_gain_below(r.h, 1.0) == GainTest::kBelow;
  return r;
}

bool certificate_holds(const IterationModel& m) {
  const LoopTransfer h = loop_transfer(m);
  if (!pole_verdict(h).h_stable) return false;
  return loop_gain_below(h, 1.0) == GainTest::kBelow;
}

std::vector<CertifiedInterval> certified_learning_gain_intervals(const IterationModel& m, double lo,
                                                                 double hi, double tolerance,
                                                                 int scan_points) {
  require_finite("range start", lo);
  require_finite("range end", hi);
  if (!(hi > lo)) throw InputError("range", "needs FROM < TO");
  require_in_range("tolerance", tolerance, 1e-14, 1e-2);
  require_int_in_range("scan points", scan_points, 10, 100000000);
  loop_transfer(m);  // refuses, by name, what the frequency view does not cover (per-axis gains, ...)
  auto at = [&](double kl) {
    IterationModel x = m;
    x.kl_lateral = x.kl_sagittal = kl;
    return certificate_holds(x);
  };
  // Bisection of the verdict between a and b (at(a) != at(b)) to `width`.
  auto edge_of = [&](double a, double b, double width) {
    const bool ca = at(a);
    while (b - a > width) {
      const double mid = 0.5 * (a + b);
      if (!(mid > a && mid < b)) break;
      if (at(mid) == ca) {
        a = mid;
      } else {
        b = mid;
      }
    }
    return 0.5 * (a + b);
  };
  std::vector<CertifiedInterval> out;
  double g0 = lo;
  bool c0 = at(lo);
  double start = lo;
  bool start_open = true;
  for (int j = 1; j <= scan_points; ++j) {
    const double g1 = lo + (hi - lo) * j / scan_points;
    const bool c1 = at(g1);
    if (c1 != c0) {
      const double edge = edge_of(g0, g1, 0.25 * tolerance);
      if (c1) {
        start = edge + tolerance;  // inward: certified from here on
        start_open = false;
      } else {
        const double end = edge - tolerance;
        if (end > start) out.push_back({start, end, start_open, false});
      }
    }
    g0 = g1;
    c0 = c1;
  }
  if (c0) out.push_back({start, hi, start_open, true});
  return out;
}

double same_waypoint_weight_ratio(const IterationModel& m) {
  validate(m);
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  // K / k_l of the four-term polynomial, over 1 - E (one implementation of K: its builder).
  const FourTermPolynomial p = characteristic_polynomial(w, m.n, m.kf_ss, 1.0);
  return p.K.real() / (1.0 - p.E);
}

double certified_upper_learning_gain_edge(const IterationModel& m) {
  return (1.0 + m.kf_ss) / (1.0 + same_waypoint_weight_ratio(m));
}

namespace {

// The root nearest k_f + 1 of (k_l - k_f)^2 (omega^2 + a^2) = omega^2 + a^2 (1 - k_l r)^2.
double magnitude_edge(double kf, double omega, double a, double r) {
  const double w2 = omega * omega, a2 = a * a;
  const double A = (w2 + a2) - a2 * r * r, B = -2.0 * kf * (w2 + a2) + 2.0 * a2 * r,
               C = kf * kf * (w2 + a2) - w2 - a2;
  const double disc = B * B - 4.0 * A * C;
  if (!(disc >= 0.0) || A == 0.0) throw NumericalError("upper edge approximation: no real solution");
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));  // no cancellation
  const double x1 = q / A, x2 = C / q;
  return std::abs(x1 - kf - 1.0) < std::abs(x2 - kf - 1.0) ? x1 : x2;
}

}  // namespace

double approximate_upper_learning_gain_edge(const IterationModel& m) {
  const double r = same_waypoint_weight_ratio(m), a = m.kxi, T = m.t_iter;
  double omega = kPi / T;
  const double k0 = magnitude_edge(m.kf_ss, omega, a, r);
  omega = (kPi + std::atan(omega / a) - std::atan(omega / (a * (1.0 - k0 * r)))) / T;
  return magnitude_edge(m.kf_ss, omega, a, r);
}

double unit_root_learning_gain_edge(const IterationModel& m) {
  return (m.kf_ss - 1.0) / (1.0 - same_waypoint_weight_ratio(m));
}

}  // namespace oilc

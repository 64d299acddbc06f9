#include "analysis/split_radius.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace oilc {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr double kTwoPi = 2.0 * kPi;
constexpr long double kTwoPiL = 6.283185307179586476925286766559005768L;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr long double kEpsL = std::numeric_limits<long double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
// The arcs of the first partition of the circle (or of its upper half, for real coefficients).
constexpr int kFirstArcs = 12;
// A split point whose phase lies this close to a multiple of 2 pi is moved (a phase point on the
// border of two arcs would be counted by both or neither).
constexpr double kPhaseClearance = 1e-6;
// The largest degree of P and Q (the mismatch polynomial's plant blocks have at most 24 states).
constexpr size_t kMaxDegree = 64;
// An arc is halved at most this often.
constexpr int kDeepest = 48;

// Complex arithmetic written out (std::complex<long double> goes through libgcc's __mulxc3).
template <typename T>
struct Cx {
  T re = 0, im = 0;
};
template <typename T>
inline Cx<T> operator+(Cx<T> a, Cx<T> b) {
  return {a.re + b.re, a.im + b.im};
}
template <typename T>
inline Cx<T> operator*(Cx<T> a, Cx<T> b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <typename T>
inline T norm(Cx<T> a) {
  return a.re * a.re + a.im * a.im;
}
template <typename T>
inline Cx<T> conj(Cx<T> a) {
  return {a.re, -a.im};
}

// x reduced to [-pi, pi] by whole turns (written out: libm's remainder was a hot spot).
inline double principal(double x) {
  const double turns = x / kTwoPi;
  return x - kTwoPi * static_cast<double>(static_cast<long long>(turns + (turns >= 0.0 ? 0.5 : -0.5)));
}

}  // namespace

double radius_certificate_slack(int n) {
  const double rounding = (n + 4.0 * std::log2(n + 1.0) + 2.0) * kEps;
  return std::max(1e-12, 8.0 * rounding);
}

// A point of the circle |lambda| = R and what the count needs there.
struct SplitRootCounter::Point {
  double theta = 0.0;
  double excess = 0.0;  // log |H| - n log R
  double eta = 0.0;     // a bound of its rounding
  double arg_h = 0.0;   // arg H, principal
  double arg_p = 0.0;   // arg P, principal
  double psi = 0.0;     // arg H - n theta, principal
  double slope = 0.0;   // d excess / d theta = -Im(lambda H'/H)
  double turn = 0.0;    // d arg H / d theta = Re(lambda H'/H)
};

// Bounds over an arc (they hold on every part of it too).
struct SplitRootCounter::Arc {
  bool p_bounded = false;  // inf |P| > 0 near the arc
  double upper0 = kInf;    // sup of the excess, from sup |Q| / inf |P|
  double rate = kInf;      // sup |lambda H'/H|
  double rate_p = kInf;    // sup |lambda P'/P|
};

SplitRootCounter::SplitRootCounter(int n, std::vector<std::complex<long double>> P,
                                   std::vector<std::complex<long double>> Q)
    : n_(n), P_(std::move(P)), Q_(std::move(Q)) {
  while (P_.size() > 1 && P_.back() == std::complex<long double>(0.0L)) P_.pop_back();
  while (Q_.size() > 1 && Q_.back() == std::complex<long double>(0.0L)) Q_.pop_back();
  real_ = true;
  for (const auto& c : P_) real_ = real_ && c.imag() == 0.0L;
  for (const auto& c : Q_) real_ = real_ && c.imag() == 0.0L;
  for (const auto& c : P_) {
    Pd_.emplace_back(static_cast<double>(c.real()), static_cast<double>(c.imag()));
    P_abs_.push_back(static_cast<double>(std::abs(c)));
  }
  for (const auto& c : Q_) {
    Qd_.emplace_back(static_cast<double>(c.real()), static_cast<double>(c.imag()));
    Q_abs_.push_back(static_cast<double>(std::abs(c)));
  }
  usable_ = n_ >= 1 && P_.size() <= kMaxDegree && Q_.size() <= P_.size() &&
            P_.back() != std::complex<long double>(0.0L);
}

// P, P', Q, Q' at lambda = R e^{i theta} by Horner, in double or, `precise`, in extended
// precision; lambda itself in double (its rounding moves the excess by about eps |lambda H'/H|,
// added to eta). pi (the end of the upper half for real coefficients) lies exactly on the real axis.
SplitRootCounter::Point SplitRootCounter::evaluate(double theta, double R, long double n_log_R,
                                                   long double ap, long double aq, bool precise) const {
  const double cs = theta == kPi ? -1.0 : std::cos(theta), sn = theta == kPi ? 0.0 : std::sin(theta);
  Point out;
  out.theta = theta;
  auto finish = [&](auto p, auto dp, auto q, auto dq, auto z, long double eps) {
    using T = decltype(p.re);
    const T np = norm(p), nq = norm(q);
    if (np == 0) {  // on a zero of P: |H| is infinite
      out.excess = kInf;
      return;
    }
    const long double degree = static_cast<long double>(std::max(P_.size(), Q_.size()));
    out.excess =
        static_cast<double>(static_cast<long double>(0.5 * std::log(static_cast<double>(nq / np))) - n_log_R);
    // Horner's rounding, about 2 (degree + 1) eps of the sum of |terms| relative to the value (the
    // double coefficients are the extended ones rounded: within that); the logarithm's.
    const long double s = std::sqrt(static_cast<long double>(np)),
                      t = std::sqrt(static_cast<long double>(nq));
    out.eta =
        static_cast<double>(2.0L * (degree + 1.0L) * eps * (ap / s + (nq > 0 ? aq / t : 0.0L))) + 4.0 * kEps;
    // H = -Q / P (its direction: -Q conj P); lambda H'/H = lambda (Q'/Q - P'/P).
    const auto h = decltype(q){-q.re, -q.im} * conj(p);
    out.arg_h = std::atan2(static_cast<double>(h.im), static_cast<double>(h.re));
    out.arg_p = std::atan2(static_cast<double>(p.im), static_cast<double>(p.re));
    // n theta less its whole turns, in extended precision (there n theta is exact to 1e-19 of it).
    const long double turns = static_cast<long double>(n_) * theta / kTwoPiL;
    const long double phase = (turns - static_cast<long double>(static_cast<long long>(turns))) * kTwoPiL;
    out.psi = principal(out.arg_h - static_cast<double>(phase));
    if (nq > 0) {
      const auto a = dq * conj(q), b = dp * conj(p);
      const decltype(q) w{a.re / nq - b.re / np, a.im / nq - b.im / np};  // Q'/Q - P'/P
      const auto rate = z * w;
      out.turn = static_cast<double>(rate.re);
      out.slope = static_cast<double>(-rate.im);
      out.eta += 4.0 * kEps * std::hypot(out.turn, out.slope);  // the rounding of lambda
    }
    (void)sizeof(T);
  };
  if (precise) {
    using C = Cx<long double>;
    const C z{static_cast<long double>(R * cs), static_cast<long double>(R * sn)};
    C p, dp, q, dq;
    for (size_t k = P_.size(); k-- > 0;) {
      dp = dp * z + p;
      p = p * z + C{P_[k].real(), P_[k].imag()};
    }
    for (size_t k = Q_.size(); k-- > 0;) {
      dq = dq * z + q;
      q = q * z + C{Q_[k].real(), Q_[k].imag()};
    }
    finish(p, dp, q, dq, z, kEpsL);
  } else {
    using C = Cx<double>;
    const C z{R * cs, R * sn};
    C p, dp, q, dq;
    for (size_t k = Pd_.size(); k-- > 0;) {
      dp = dp * z + p;
      p = p * z + C{Pd_[k].real(), Pd_[k].imag()};
    }
    for (size_t k = Qd_.size(); k-- > 0;) {
      dq = dq * z + q;
      q = q * z + C{Qd_[k].real(), Qd_[k].imag()};
    }
    finish(p, dp, q, dq, z, static_cast<long double>(kEps));
  }
  return out;
}

// The circle |lambda| = R of a level, its first partition into arcs (split points clear of the
// phase points), and the steps of a search over its arcs.
struct SplitRootCounter::Circle {
  const SplitRootCounter& f;
  double R = 0.0, n = 0.0;
  long double n_log_R = 0.0L;
  double start = 0.0, span = 0.0;  // the arcs cover [start, start + span]
  bool phase_at_zero = false, phase_at_pi = false;
  long evaluations = 0;
  long double ap = 0.0L, aq = 0.0L;        // sum |coefficient| R^k of P and Q: their rounding
  std::vector<double> taylor_p, taylor_q;  // Taylor coefficients of such sums at R
  std::vector<Point> edge;

  Circle(const SplitRootCounter& counter, double level) : f(counter) {
    R = static_cast<double>(std::exp(std::log(static_cast<long double>(level)) / f.n_));
    n_log_R = f.n_ * std::log(static_cast<long double>(R));
    n = static_cast<double>(f.n_);
    auto absolute = [&](const std::vector<double>& a, long double& sum, std::vector<double>& shifted) {
      sum = 0.0L;
      for (size_t k = a.size(); k-- > 0;) sum = sum * R + a[k];
      shifted = a;
      for (size_t k = 0; k + 1 < shifted.size(); ++k) {
        for (size_t j = shifted.size() - 1; j > k; --j) shifted[j - 1] += R * shifted[j];
      }
    };
    absolute(f.P_abs_, ap, taylor_p);
    absolute(f.Q_abs_, aq, taylor_q);
    // With real coefficients the upper half [0, pi] stands for the whole circle (phase points and
    // the winding of P are symmetric); 0 and pi are then phase points exactly when H(R) > 0, resp.
    // (-1)^n H(-R) > 0, and are counted apart.
    span = f.real_ ? kPi : kTwoPi;
    Point first = at(0.0);
    for (int j = 1; !f.real_ && std::abs(principal(first.psi)) < kPhaseClearance && j < 8; ++j) {
      start = 0.37 * j / n;
      first = at(start);
    }
    edge.push_back(first);
    for (int i = 1; i < kFirstArcs; ++i)
      edge.push_back(split(start + span * (i - 0.5) / kFirstArcs, start + span * (i + 0.5) / kFirstArcs));
    edge.push_back(at(start + span));
    if (f.real_) {
      phase_at_zero = edge.front().arg_h == 0.0;
      phase_at_pi = f.n_ % 2 == 0 ? edge.back().arg_h == 0.0 : std::abs(edge.back().arg_h) == kPi;
    }
  }
  bool finite() const { return std::isfinite(edge.front().excess) && std::isfinite(edge.back().excess); }
  Point at(double theta, bool precise = false) {
    ++evaluations;
    return f.evaluate(theta, R, n_log_R, ap, aq, precise);
  }
  // A split point between lo and hi clear of the phase points.
  Point split(double lo, double hi) {
    Point m = at(0.5 * (lo + hi));
    for (int j = 1; std::abs(principal(m.psi)) < kPhaseClearance && j < 8; ++j)
      m = at(lo + (hi - lo) * (0.5 + 0.05 * j));
    return m;
  }
  // Whether the phase points of the arc can be listed (psi falls monotonically and arg H turns by
  // less than 3 rad); then they are k = first, first - 1, ..., last + 1.
  bool phase_points(const Point& l, const Point& r, const Arc& arc, long* first, long* last) const {
    const double width = r.theta - l.theta;
    if (!(arc.rate < n) || !(arc.rate * width < 3.0)) return false;
    double psi_r = l.psi + principal(r.arg_h - l.arg_h) - n * width;
    if (f.real_ && r.theta == start + span) psi_r = kPi * std::round(psi_r / kPi);  // exact at pi
    *first = static_cast<long>(std::floor(l.psi / kTwoPi));
    *last = static_cast<long>(std::floor(psi_r / kTwoPi));
    if (phase_at_zero && l.theta == start) --*first;  // theta = 0 is counted apart
    return true;
  }
  // Phase point k of the arc (psi = 2 pi k), by Newton on psi(theta) - psi_l = principal(arg H -
  // arg H_l) - n (theta - l) from the slope of psi at the nearer end, until its excess is decided:
  // `eta` bounds the rounding of the excess plus its change between the point found and the
  // phase point itself, which lies within |miss| / (n - rate) of it (psi falls at least that
  // fast; plus the rounding of n theta). Undecided in double, once more in extended precision.
  PhasePoint locate(const Point& l, const Point& r, const Arc& arc, long k, double* eta) {
    const double width = r.theta - l.theta;
    const double drop = principal(r.arg_h - l.arg_h) - n * width;
    const double target = kTwoPi * k - l.psi;
    double theta = std::abs(target) < std::abs(target - drop) ? l.theta + target / (l.turn - n)
                                                              : r.theta + (target - drop) / (r.turn - n);
    theta = std::clamp(theta, l.theta, r.theta);
    Point x;
    double place = 0.0;
    for (int it = 0; it < 8; ++it) {
      x = at(theta);
      const double miss = principal(x.arg_h - l.arg_h) - n * (theta - l.theta) - target;
      place = arc.rate * (std::abs(miss) + 8.0 * kEps * (n * std::abs(theta) + 10.0)) / (n - arc.rate);
      if (std::abs(x.excess) > 2.0 * (x.eta + place) || std::abs(miss) < 1e-13) break;
      theta = std::clamp(theta - miss / (x.turn - n), l.theta, r.theta);
    }
    if (!(std::abs(x.excess) > 2.0 * (x.eta + place))) x = at(x.theta, true);
    *eta = x.eta + place;
    return {x.theta, x.excess};
  }
  // The excess of an end point of the upper half, in extended precision where double does not decide.
  Point decided(const Point& p) { return std::abs(p.excess) > 2.0 * p.eta ? p : at(p.theta, true); }
};

// Bounds over the arc between l and r from the Taylor coefficients P_k, Q_k of P and Q at its
// midpoint m on the disk |t| <= delta that holds the arc (delta the chord from m to an end), each
// widened by its rounding (bounded by the Taylor coefficients of the polynomials of |coefficients|
// at R). |P| >= |P_0| - sum |P_k| delta^k. Where H is nearly linear, H - H_m - H'_m t = -D / P
// with D = Q + (H_m + H'_m t) P, whose coefficients D_k = Q_k + H_m P_k + H'_m P_{k-1} vanish
// for k = 0, 1 and cancel wherever H is nearly constant: so |H| <= max over the arc of
// |H_m + H'_m t| (in closed form) + sum |D_k| delta^k / inf |P|, and |H'| and |H| likewise bound
// |lambda H'/H| for the phase.
void SplitRootCounter::bound(const Point& l, const Point& r, const Circle& circle, Arc& arc) const {
  const double R = circle.R;
  const double h = 0.5 * (r.theta - l.theta), mid = 0.5 * (l.theta + r.theta);
  const double delta = 2.0 * R * std::sin(0.5 * h);
  const Complex zm = std::polar(R, mid);
  auto shift = [&](const std::vector<Complex>& coefficients, Complex* c) {
    const size_t d = coefficients.size();
    std::copy(coefficients.begin(), coefficients.end(), c);
    for (size_t k = 0; k + 1 < d; ++k) {
      for (size_t j = d - 1; j > k; --j) c[j - 1] += zm * c[j];
    }
  };
  Complex p[kMaxDegree + 2] = {}, q[kMaxDegree + 2] = {};
  shift(Pd_, p);
  shift(Qd_, q);
  const size_t dp = Pd_.size(), dq = Qd_.size();  // dq <= dp
  const double rounding = 4.0 * static_cast<double>(dp + 1) * kEps;
  auto rp = [&](size_t k) { return k < dp ? rounding * circle.taylor_p[k] : 0.0; };
  auto rq = [&](size_t k) { return k < dq ? rounding * circle.taylor_q[k] : 0.0; };
  auto mod = [](Complex z) { return std::sqrt(std::norm(z)); };
  arc = Arc{};
  double p_rest = 0.0, p_slope = 0.0, power = delta;  // sum_k>=1 |P_k| delta^k, sum k |P_k| delta^(k-1)
  for (size_t k = 1; k < dp; ++k) {
    const double ck = mod(p[k]) * (1.0 + kEps) + rp(k);
    p_rest += ck * power;
    p_slope += static_cast<double>(k) * ck * power / delta;
    power *= delta;
  }
  const double p0 = mod(p[0]);
  const double p_low = p0 - rp(0) - p_rest, p_high = p0 + rp(0) + p_rest;
  arc.p_bounded = p_low > 0.0 && p0 > 0.0;
  if (!arc.p_bounded) return;
  arc.rate_p = R * p_slope / p_low;
  const Complex Hm = -q[0] / p[0];
  const Complex dHm = -(q[1] + Hm * p[1]) / p[0];
  // The remainder D = Q + (H_m + H'_m t) P and its slope, summed over its coefficients.
  double rest = 0.0, rest_slope = 0.0;
  power = 1.0;  // delta^k
  const double aH = mod(Hm), adH = mod(dHm);
  for (size_t k = 0; k <= dp; ++k) {
    const Complex Dk = (k < dq ? q[k] : Complex(0.0)) + (k < dp ? Hm * p[k] : Complex(0.0)) +
                       (k >= 1 ? dHm * p[k - 1] : Complex(0.0));
    const double ek = mod(Dk) * (1.0 + 4.0 * kEps) + rq(k) + aH * rp(k) + (k >= 1 ? adH * rp(k - 1) : 0.0) +
                      4.0 * kEps * ((k < dq ? mod(q[k]) : 0.0) + aH * (k < dp ? mod(p[k]) : 0.0));
    rest += ek * power;
    if (k >= 1) rest_slope += static_cast<double>(k) * ek * power / delta;
    power *= delta;
  }
  const double remainder = rest / p_low;  // >= |H - H_m - H'_m t| on the disk
  // max over |phi| <= h of |H_m + H'_m m (e^{i phi} - 1)|^2 / |H_m|^2 = 1 - 2 Im z sin phi +
  // 2 (1 - cos phi)(|z|^2 - Re z), z = m H'_m / H_m: at an end or where its derivative vanishes.
  double linear = 0.0;
  if (aH > 0.0) {
    const Complex z = zm * dHm / Hm;
    const double b = -2.0 * z.imag(), c = 2.0 * (std::norm(z) - z.real());
    auto f = [&](double phi) { return 1.0 + b * std::sin(phi) + c * (1.0 - std::cos(phi)); };
    double top = std::max(f(-h), f(h));
    const double critical = std::atan2(-b, c);  // b cos phi + c sin phi = 0
    for (double phi : {critical, critical - kPi, critical + kPi}) {
      if (std::abs(phi) <= h) top = std::max(top, f(phi));
    }
    linear = aH * std::sqrt(std::max(top, 0.0)) * (1.0 + 8.0 * kEps);
  } else {
    linear = adH * delta;
  }
  arc.upper0 = std::log(linear + remainder) - static_cast<double>(circle.n_log_R);
  // |H'| <= |H'_m| + (|D'| |P| + |D| |P'|) / |P|^2 and |H| >= |H_m| - |H'_m| delta - remainder.
  const double slope_high = adH + (rest_slope * p_high + rest * p_slope) / (p_low * p_low);
  const double h_low = aH - adH * delta - remainder;
  if (h_low > 0.0) arc.rate = R * slope_high / h_low;
}

SplitRootCounter::Count SplitRootCounter::outside(double level, long max_evaluations) const {
  Count out;
  if (!usable_ || !(level > 0.0) || !std::isfinite(level)) return out;
  Circle c(*this, level);
  if (!c.finite()) return out;  // a zero of P on the circle
  struct Item {
    Point l, r;
    int depth;
    Arc arc;   // bounds that hold over the arc (its own, or a larger arc's)
    bool own;  // computed for this arc
  };
  std::vector<Item> stack;
  for (size_t i = c.edge.size() - 1; i-- > 0;) stack.push_back({c.edge[i], c.edge[i + 1], 0, Arc{}, false});
  double winding_p = 0.0;  // the change of arg P over the arcs
  long above = 0;
  bool undecided = false;
  auto classify = [&](double excess, double eta, long count) {
    if (excess > eta) {
      above += count;
    } else if (!(excess < -eta)) {
      undecided = true;
      out.needed = std::max(out.needed, excess + 2.0 * eta);
    }
  };
  while (!stack.empty()) {
    Item item = stack.back();
    stack.pop_back();
    if (c.evaluations > max_evaluations) return out;
    const Point& l = item.l;
    const Point& r = item.r;
    const double width = r.theta - l.theta;
    // An arc where |H| < R^n throughout holds no crossing; else its phase points, if at most two,
    // are decided one by one. The bounds of the larger arc first, then the arc's own.
    bool done = false;
    for (int attempt = 0; attempt < 2 && !done; ++attempt) {
      if (attempt == 1) {
        if (item.own) break;
        bound(l, r, c, item.arc);
        item.own = true;
      } else if (!item.arc.p_bounded) {
        continue;
      }
      const Arc& arc = item.arc;
      if (!(arc.p_bounded && arc.rate_p * width < 3.0)) continue;
      if (arc.upper0 < 0.0) {
        done = true;
        break;
      }
      long first = 0, last = 0;
      if (c.phase_points(l, r, arc, &first, &last) && first - last <= 2) {
        done = true;
        // With real coefficients a phase point inside (0, pi) stands for its conjugate too.
        for (long k = first; k > last; --k) {
          double eta = 0.0;
          const PhasePoint x = c.locate(l, r, arc, k, &eta);
          classify(x.excess, eta, real_ ? 2 : 1);
        }
      }
    }
    if (done) {
      winding_p += principal(r.arg_p - l.arg_p);
      continue;
    }
    if (item.depth >= kDeepest || width < 1e-13) return out;  // undecided
    const Point m = c.split(l.theta, r.theta);
    if (!std::isfinite(m.excess)) return out;
    stack.push_back({m, r, item.depth + 1, item.arc, false});
    stack.push_back({l, m, item.depth + 1, item.arc, false});
  }
  if (c.phase_at_zero) {
    const Point p = c.decided(c.edge.front());
    classify(p.excess, p.eta, 1);
  }
  if (c.phase_at_pi) {
    const Point p = c.decided(c.edge.back());
    classify(p.excess, p.eta, 1);
  }
  out.evaluations = c.evaluations;
  const double turns = (real_ ? 2.0 : 1.0) * winding_p / kTwoPi;
  const long zeros_inside = std::lround(turns);
  if (undecided || std::abs(turns - static_cast<double>(zeros_inside)) > 1e-6) return out;
  out.decided = true;
  out.outside = static_cast<int>(static_cast<long>(P_.size()) - 1 - zeros_inside + above);
  return out;
}

std::vector<SplitRootCounter::PhasePoint> SplitRootCounter::largest(double level, double tie, int most,
                                                                    long max_evaluations) const {
  std::vector<PhasePoint> best;
  if (!usable_ || !(level > 0.0) || !std::isfinite(level)) return best;
  Circle c(*this, level);
  if (!c.finite()) return best;
  // Best first: arcs keyed by the upper bound of their excess, located phase points by theirs.
  struct Node {
    double key;
    bool leaf;
    Point l, r;
    Arc arc;
    PhasePoint point;
    int depth;
    bool operator<(const Node& o) const { return key < o.key; }
  };
  std::priority_queue<Node> queue;
  auto push_arc = [&](const Point& l, const Point& r, int depth) {
    Node node{0.0, false, l, r, Arc{}, {}, depth};
    bound(l, r, c, node.arc);
    node.key = node.arc.p_bounded ? node.arc.upper0 : kInf;
    queue.push(node);
  };
  auto push_point = [&](const PhasePoint& p) { queue.push(Node{p.excess, true, {}, {}, Arc{}, p, 0}); };
  for (size_t i = 0; i + 1 < c.edge.size(); ++i) push_arc(c.edge[i], c.edge[i + 1], 0);
  if (c.phase_at_zero) push_point({0.0, c.edge.front().excess});
  if (c.phase_at_pi) push_point({kPi, c.edge.back().excess});
  while (!queue.empty() && static_cast<int>(best.size()) < most) {
    if (c.evaluations > max_evaluations) return {};
    const Node node = queue.top();
    queue.pop();
    if (!best.empty() && node.key < best.front().excess - tie) break;
    if (node.leaf) {
      best.push_back(node.point);
      continue;
    }
    long first = 0, last = 0;
    if (node.arc.p_bounded && c.phase_points(node.l, node.r, node.arc, &first, &last) && first - last <= 2) {
      for (long k = first; k > last; --k) {
        double eta = 0.0;
        push_point(c.locate(node.l, node.r, node.arc, k, &eta));
      }
      continue;
    }
    if (node.depth >= kDeepest || node.r.theta - node.l.theta < 1e-13) return {};
    const Point m = c.split(node.l.theta, node.r.theta);
    if (!std::isfinite(m.excess)) return {};
    push_arc(node.l, m, node.depth + 1);
    push_arc(m, node.r, node.depth + 1);
  }
  return best;
}

std::vector<SplitRootCounter::PhasePoint> SplitRootCounter::peaks(double level, double tie, int most) const {
  std::vector<PhasePoint> out;
  if (!usable_ || !(level > 0.0) || !std::isfinite(level)) return out;
  Circle c(*this, level);
  if (!c.finite()) return out;
  // Local maxima of the excess: where its slope turns from rising to falling between two points
  // of the first partition (with real coefficients also at 0 and pi, where it is stationary).
  struct Maximum {
    Point at;
    bool operator<(const Maximum& o) const { return at.excess > o.at.excess; }
  };
  std::vector<Maximum> maxima;
  const std::vector<Point>& e = c.edge;
  if (real_ && e.size() > 1 && e[1].slope < 0.0) maxima.push_back({e.front()});
  if (real_ && e.size() > 1 && e[e.size() - 2].slope > 0.0) maxima.push_back({e.back()});
  for (size_t i = 0; i + 1 < e.size(); ++i) {
    Point l = e[i], r = e[i + 1];
    if (!(l.slope > 0.0 && r.slope < 0.0)) continue;
    Point best = l.excess > r.excess ? l : r;
    for (int it = 0; it < 4; ++it) {  // the secant on the slope, keeping the bracket
      const double theta =
          std::clamp(l.theta - l.slope * (r.theta - l.theta) / (r.slope - l.slope), l.theta, r.theta);
      const Point m = c.at(theta);
      if (m.excess > best.excess) best = m;
      (m.slope > 0.0 ? l : r) = m;
    }
    maxima.push_back({best});
  }
  std::sort(maxima.begin(), maxima.end());
  for (size_t i = 0; i < maxima.size() && static_cast<int>(i) < most; ++i) {
    const Point& m = maxima[i].at;
    if (m.excess < maxima.front().at.excess - tie) break;
    if ((m.theta == 0.0 && c.phase_at_zero) || (m.theta == kPi && c.phase_at_pi)) {
      out.push_back({m.theta, m.excess});
      continue;
    }
    // The phase points on either side: psi = 2 pi k just below psi(m) (after m; psi falls) and
    // 2 pi (k + 1) (before it), by Newton on psi from m.
    const long k = static_cast<long>(std::floor(m.psi / kTwoPi));
    for (long j : {k, k + 1}) {
      double theta = m.theta, miss = 0.0;
      Point x = m;
      for (int it = 0; it < 6; ++it) {
        miss = principal(x.arg_h - m.arg_h) - c.n * (theta - m.theta) - (kTwoPi * j - m.psi);
        if (std::abs(miss) < 1e-12) break;
        theta -= miss / (x.turn - c.n);
        if (real_) theta = std::clamp(theta, 0.0, kPi);
        x = c.at(theta);
      }
      out.push_back({x.theta, x.excess});
    }
  }
  return out;
}

}  // namespace oilc

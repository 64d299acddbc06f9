#include "analysis/characteristic_polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/errors.h"
#include "model/limits.h"

namespace oilc {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kCompanionLimit = 48;  // n + 1 below this: companion-matrix eigenvalues
constexpr int kAberthLimit = 4096;

// Complex log and division written out: glibc's clog sorts partial sums (qsort) to get
// log|z| near |z| = 1 to the last bit, which made it the hot spot; |z|^2 rounding (1e-16
// absolute in log|z|) is ample here.
inline Complex fast_log(Complex z) {
  const double x = z.real(), y = z.imag();
  return {0.5 * std::log(x * x + y * y), std::atan2(y, x)};
}
inline Complex fast_div(Complex a, Complex b) {
  const double d = b.real() * b.real() + b.imag() * b.imag();
  return {(a.real() * b.real() + a.imag() * b.imag()) / d, (a.imag() * b.real() - a.real() * b.imag()) / d};
}

// z^n by binary powering: about 2 log2(n) products, relative error ~ log2(n) eps.
inline Complex ipow(Complex z, int n) {
  Complex result(1.0, 0.0);
  while (n > 0) {
    if (n & 1) result *= z;
    n >>= 1;
    if (n) z *= z;
  }
  return result;
}

inline double modulus(Complex z) { return std::sqrt(z.real() * z.real() + z.imag() * z.imag()); }

// lambda^n; beyond the range of doubles as exp(n log lambda), which overflows only when the
// result itself does.
Complex power(Complex lambda, int n) {
  if (lambda == Complex(0.0, 0.0)) return 0.0;
  const Complex direct = ipow(lambda, n);
  if (std::isfinite(direct.real()) && std::isfinite(direct.imag()) && direct != Complex(0, 0)) {
    return direct;
  }
  const Complex l = static_cast<double>(n) * fast_log(lambda);
  return std::polar(std::exp(l.real()), l.imag());
}

// |p(lambda)| relative to the sum of the moduli of its terms (a backward error).
double backward_error(const FourTermPolynomial& p, Complex lambda) {
  const Complex a = p.E + p.K;
  const double ml = modulus(lambda);
  if (ml > 1.0) {  // divided by lambda^n
    const Complex t = p.c * ipow(fast_div(1.0, lambda), p.n);
    const double scale = ml + modulus(a) + modulus(t) * (ml + p.E);
    return modulus((lambda - a) - t * (lambda - p.E)) / scale;
  }
  const Complex ln = ipow(lambda, p.n);
  const double scale = modulus(ln) * (ml + modulus(a)) + modulus(p.c) * (ml + p.E);
  const double value = modulus(ln * (lambda - a) - p.c * (lambda - p.E));
  return scale > 0.0 ? value / scale : value;
}

// One Newton correction of F(lambda) = n log lambda + log((lambda - a) / (c (lambda - E)))
// towards F = 0 mod 2 pi i (the log form converges from far better than p itself).
Complex log_newton_step(const FourTermPolynomial& p, Complex lambda) {
  const Complex a = p.E + p.K;
  const Complex la = lambda - a, le = lambda - p.E;
  Complex F = static_cast<double>(p.n) * fast_log(lambda) + fast_log(fast_div(la, p.c * le));
  F.imag(F.imag() - kTwoPi * std::round(F.imag() / kTwoPi));
  // dF = n/lambda + 1/(lambda - a) - 1/(lambda - E) = n/lambda + (a - E) / (la le)
  const Complex dF = fast_div(static_cast<double>(p.n), lambda) + fast_div(a - p.E, la * le);
  return fast_div(F, dF);
}

// Newton on p itself, p / p' with p' = n lambda^{n-1} (lambda - a) + lambda^n - c. For
// |lambda| >= 1 both are divided by lambda^n, which keeps them finite for any n.
Complex plain_newton_step(const FourTermPolynomial& p, Complex lambda) {
  const Complex a = p.E + p.K;
  const double n = static_cast<double>(p.n);
  if (lambda == Complex(0, 0)) {
    return p.n == 1 ? fast_div(p.c * p.E, -a - p.c) : fast_div(p.c * p.E, -p.c);
  }
  Complex value, deriv;
  if (modulus(lambda) >= 1.0) {
    const Complex inv = fast_div(1.0, lambda);
    const Complex t = p.c * ipow(inv, p.n);  // c / lambda^n
    value = (lambda - a) - t * (lambda - p.E);
    deriv = n * (lambda - a) * inv + 1.0 - t;
  } else {
    const Complex ln = ipow(lambda, p.n);
    value = ln * (lambda - a) - p.c * (lambda - p.E);
    deriv = n * fast_div(ln, lambda) * (lambda - a) + ln - p.c;
  }
  if (deriv == Complex(0, 0)) return 0.0;
  return fast_div(value, deriv);
}

bool finite(Complex z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); }

// Newton iterations until a step falls below 1e-10 relative: near a simple root the error
// after that step is about (n / |lambda|) 1e-20, below rounding. Clustered or multiple roots,
// where convergence is only linear, are caught by the validation of the whole root set.
template <typename Step>
Complex polish(const FourTermPolynomial& p, Complex lambda, int max_iter, Step step_of, bool* converged) {
  for (int it = 0; it < max_iter; ++it) {
    const Complex step = step_of(p, lambda);
    if (!finite(step)) break;
    lambda -= step;
    if (modulus(step) <= 1e-10 * std::max(modulus(lambda), 1e-300)) {
      if (converged) *converged = true;
      return lambda;
    }
  }
  if (converged) *converged = false;
  return lambda;
}

Complex polish_log(const FourTermPolynomial& p, Complex lambda, int max_iter = 60,
                   bool* converged = nullptr) {
  return polish(p, lambda, max_iter, log_newton_step, converged);
}

Complex polish_plain(const FourTermPolynomial& p, Complex lambda, int max_iter = 80,
                     bool* converged = nullptr) {
  return polish(p, lambda, max_iter, plain_newton_step, converged);
}

// Validation of a full root set: small backward errors (or, with `converged` given, Newton's
// convergence at every root, which is cheaper), no two roots the same, and the sum of the
// roots equal to minus the lambda^n coefficient (E + K for n >= 2, E + K + c for n = 1).
bool validate(const FourTermPolynomial& p, std::vector<Complex>& roots, double& max_error,
              const bool* converged = nullptr, bool roots_stayed_home = false) {
  max_error = 0.0;
  if (static_cast<int>(roots.size()) != p.n + 1) return false;
  if (converged && !*converged) return false;
  double scale = 0.0;
  Complex sum = 0.0;
  for (const Complex& r : roots) {
    if (!finite(r)) return false;
    if (!converged) max_error = std::max(max_error, backward_error(p, r));
    scale += modulus(r);
    sum += r;
  }
  if (!(max_error < 1e-11)) return false;
  const Complex expected = p.n == 1 ? p.E + p.K + p.c : p.E + p.K;
  if (modulus(sum - expected) > 1e-9 * std::max(1.0, scale)) return false;
  // Distinctness. The n circle roots started 2 |c|^{1/n} sin(pi/n) apart; if none moved half that
  // far from its start (the caller checked), they are distinct, and only the last root needs
  // comparing with them. Otherwise sort by real part and compare neighbours within a window.
  if (roots_stayed_home) {
    const Complex last = roots.back();
    const double tol_last = 1e-9 * std::max(1.0, scale / static_cast<double>(roots.size()));
    for (size_t i = 0; i + 1 < roots.size(); ++i) {
      if (modulus(roots[i] - last) < tol_last) return false;
    }
    return true;
  }
  std::vector<Complex> sorted = roots;
  std::sort(sorted.begin(), sorted.end(),
            [](const Complex& x, const Complex& y) { return x.real() < y.real(); });
  const double tol = 1e-9 * std::max(1.0, scale / static_cast<double>(roots.size()));
  for (size_t i = 0; i < sorted.size(); ++i) {
    for (size_t j = i + 1; j < sorted.size() && sorted[j].real() - sorted[i].real() < tol; ++j) {
      if (modulus(sorted[j] - sorted[i]) < tol) return false;
    }
  }
  return true;
}

std::vector<Complex> companion_roots(const FourTermPolynomial& p) {
  // Monic p = lambda^{n+1} - a lambda^n - c lambda + c E (n >= 2); n = 1: lambda^2 - (a+c) lambda + cE.
  const int d = p.n + 1;
  std::vector<Complex> coef(static_cast<size_t>(d), 0.0);  // coef[i]: lambda^i, i < d
  const Complex a = p.E + p.K;
  coef[static_cast<size_t>(p.n)] += -a;
  coef[1] += -p.c;
  coef[0] += p.c * p.E;
  Eigen::MatrixXcd C = Eigen::MatrixXcd::Zero(d, d);
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0;
  for (int i = 0; i < d; ++i) C(i, d - 1) = -coef[static_cast<size_t>(i)];
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(C, false);
  if (solver.info() != Eigen::Success) throw NumericalError("companion matrix eigenvalues failed");
  std::vector<Complex> roots(static_cast<size_t>(d));
  for (int i = 0; i < d; ++i) roots[static_cast<size_t>(i)] = solver.eigenvalues()(i);
  return roots;
}

// The circle roots of p, indexed as the roots of the K = 0 polynomial they start from: the n-th
// roots of c, lambda_0 at angle (arg c + 2 pi j) / n. With real coefficients (one axis) the roots
// come in conjugate pairs, and so do the starting points; one of each pair is computed.
struct CircleRoots {
  int n = 1;
  double radius = 0.0;  // |c|^{1/n}
  double phase = 0.0;   // the angle of lambda_0 for j = 0
  bool real = false;
  bool positive = false;
  Complex a;  // E + K

  explicit CircleRoots(const FourTermPolynomial& p)
      : n(p.n),
        radius(std::pow(std::abs(p.c), 1.0 / p.n)),
        real(p.c.imag() == 0.0 && p.K.imag() == 0.0),
        positive(p.c.real() > 0.0),
        a(p.E + p.K) {
    phase = real ? (positive ? 0.0 : M_PI / n) : std::arg(p.c) / n;
  }
  // With real coefficients, the index whose root is the conjugate of root j.
  int partner(int j) const { return positive ? (n - j) % n : n - 1 - j; }
  Complex start_of(int j) const { return std::polar(radius, phase + kTwoPi * j / n); }
  // Root j by Newton from lambda_0. First-order correction of the K = 0 root lambda_0:
  // lambda^n = c (1 + K / (lambda - a)) gives lambda ~ lambda_0 (1 + K / (n (lambda_0 - a))).
  Complex root(const FourTermPolynomial& p, int j, bool log_form, bool* ok) const {
    const Complex root0 = start_of(j);
    const Complex start = root0 * (1.0 + fast_div(p.K, static_cast<double>(n) * (root0 - a)));
    return log_form ? polish_log(p, start, 60, ok) : polish_plain(p, start, 40, ok);
  }
};

// Newton from the roots of the K = 0 polynomial (the n-th roots of c); the last root from the
// sum of all roots (E + K), polished on p itself. `log_form` uses the logarithmic Newton map,
// slower but convergent from further away.
std::vector<Complex> newton_roots(const FourTermPolynomial& p, bool log_form, bool* converged,
                                  bool* stayed_home) {
  *converged = true;
  *stayed_home = true;
  const int n = p.n;
  std::vector<Complex> roots(static_cast<size_t>(n) + 1);
  const CircleRoots circle(p);
  const double half_spacing = circle.radius * std::sin(M_PI / n);  // half the distance of neighbours
  Complex sum = 0.0;
  for (int j = 0; j < n; ++j) {
    if (circle.real) {
      const int partner = circle.partner(j);
      if (partner < j) {
        roots[static_cast<size_t>(j)] = std::conj(roots[static_cast<size_t>(partner)]);
        sum += roots[static_cast<size_t>(j)];
        continue;
      }
    }
    Complex& r = roots[static_cast<size_t>(j)];
    bool ok = false;
    r = circle.root(p, j, log_form, &ok);
    *converged = *converged && ok;
    *stayed_home = *stayed_home && modulus(r - circle.start_of(j)) < half_spacing;
    sum += r;
  }
  bool ok = false;
  roots[static_cast<size_t>(n)] = polish_plain(p, p.E + p.K - sum, 80, &ok);
  *converged = *converged && ok;
  return roots;
}

std::vector<Complex> homotopy_roots(const FourTermPolynomial& p, int stages) {
  // K(t) = t K (1 + 0.37 i (1 - t)): at t = 0 the roots are known exactly (E and the n-th roots
  // of c); the complex detour avoids the collisions a real path meets.
  const int n = p.n;
  std::vector<Complex> roots(static_cast<size_t>(n) + 1);
  const double radius = std::pow(std::abs(p.c), 1.0 / n);
  const double phase = std::arg(p.c) / n;
  for (int j = 0; j < n; ++j) roots[static_cast<size_t>(j)] = std::polar(radius, phase + kTwoPi * j / n);
  roots[static_cast<size_t>(n)] = p.E;
  FourTermPolynomial q = p;
  for (int s = 1; s <= stages; ++s) {
    const double t = static_cast<double>(s) / stages;
    q.K = t * p.K * Complex(1.0, 0.37 * (1.0 - t));
    for (auto& r : roots) {
      for (int it = 0; it < 6; ++it) {
        const Complex step = plain_newton_step(q, r);
        if (!finite(step)) break;
        r -= step;
        if (std::abs(step) <= 1e-15 * std::abs(r)) break;
      }
    }
  }
  for (auto& r : roots) r = polish_plain(p, r);
  return roots;
}

std::vector<Complex> aberth_roots(const FourTermPolynomial& p) {
  const int d = p.n + 1;
  std::vector<Complex> z(static_cast<size_t>(d));
  const double radius = std::max({std::pow(std::abs(p.c), 1.0 / p.n), std::abs(p.E + p.K), 1e-3});
  for (int j = 0; j < d; ++j) z[static_cast<size_t>(j)] = std::polar(radius * 1.01, kTwoPi * (j + 0.25) / d);
  for (int sweep = 0; sweep < 500; ++sweep) {
    double worst = 0.0;
    for (int j = 0; j < d; ++j) {
      Complex& zj = z[static_cast<size_t>(j)];
      const Complex ratio = plain_newton_step(p, zj);  // p / p'
      Complex s = 0.0;
      for (int k = 0; k < d; ++k) {
        if (k != j) s += 1.0 / (zj - z[static_cast<size_t>(k)]);
      }
      const Complex w = ratio / (1.0 - ratio * s);
      if (finite(w)) {
        zj -= w;
        worst = std::max(worst, std::abs(w) / std::max(std::abs(zj), 1e-300));
      }
    }
    if (worst < 1e-15) break;
  }
  for (auto& r : z) r = polish_plain(p, r, 5);
  return z;
}

}  // namespace

Complex FourTermPolynomial::operator()(Complex lambda) const {
  return (lambda - E) * (power(lambda, n) - c) - K * power(lambda, n);
}

FourTermPolynomial characteristic_polynomial(const WaypointInterval& w, int n, double kf, double kl,
                                             double turn_angle) {
  require_int_in_range("waypoints", n, 1, limits::kMaxAnalysisWaypoints);
  require_finite("k_f", kf);
  require_finite("k_l", kl);
  FourTermPolynomial p;
  p.n = n;
  p.E = w.E;
  p.rotation = std::polar(1.0, turn_angle);
  p.c = (kf - kl) * p.rotation;
  p.K = kl * w.zeta * w.E * w.weight(n) * p.rotation;
  return p;
}

PolynomialSpectrum polynomial_spectrum(const FourTermPolynomial& p) { return polynomial_spectrum(p, true); }

namespace {
// The roots of p into out.roots (and out.method, out.max_backward_error).
void find_roots(const FourTermPolynomial& p, bool backward_errors, PolynomialSpectrum& out) {
  const int n = p.n;
  if (p.c == Complex(0.0, 0.0)) {
    // lambda^n (lambda - E - K) = 0: n roots at 0 and one at E + K.
    out.roots.assign(static_cast<size_t>(n), 0.0);
    out.roots.push_back(p.E + p.K);
    out.method = "closed-form";
  } else if (n + 1 <= kCompanionLimit) {
    out.roots = companion_roots(p);
    out.method = "companion";
    for (auto& r : out.roots) r = polish_plain(p, r, 3);
    for (const auto& r : out.roots)
      out.max_backward_error = std::max(out.max_backward_error, backward_error(p, r));
  } else {
    bool converged = false, home = false;
    out.roots = newton_roots(p, false, &converged, &home);
    out.method = "newton";
    if (!validate(p, out.roots, out.max_backward_error, &converged, home)) {
      out.roots = newton_roots(p, true, &converged, &home);
      out.method = "newton-log";
    }
    if (!validate(p, out.roots, out.max_backward_error, &converged, home)) {
      out.roots = homotopy_roots(p, 64);
      out.method = "homotopy";
      if (!validate(p, out.roots, out.max_backward_error)) {
        if (n > kAberthLimit) {
          throw NumericalError("polynomial route: roots failed validation for n = " + std::to_string(n) +
                               " (backward error " + std::to_string(out.max_backward_error) + ")");
        }
        out.roots = aberth_roots(p);
        out.method = "aberth";
        if (!validate(p, out.roots, out.max_backward_error)) {
          throw NumericalError("polynomial route: Aberth iteration failed validation for n = " +
                               std::to_string(n));
        }
      }
    }
  }
  if (backward_errors && (out.method == "newton" || out.method == "newton-log")) {
    for (const auto& r : out.roots)
      out.max_backward_error = std::max(out.max_backward_error, backward_error(p, r));
  }
}

}  // namespace

PolynomialSpectrum polynomial_spectrum(const FourTermPolynomial& p, bool backward_errors) {
  PolynomialSpectrum out;
  find_roots(p, backward_errors, out);
  const int n = p.n;
  out.eigenvalues.resize(out.roots.size());
  for (size_t i = 0; i < out.roots.size(); ++i) {
    const Complex mu = power(out.roots[i], n) / p.rotation;
    if (!finite(mu)) throw NumericalError("polynomial route: eigenvalue overflow (|lambda|^n)");
    out.eigenvalues[i] = mu;
  }
  return out;
}

double spectral_radius_uncertainty(const FourTermPolynomial& p, const std::vector<Complex>& roots) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double n = static_cast<double>(p.n);
  const Complex a = p.E + p.K;
  const double rounding = (n + 4.0 * std::log2(n + 1.0) + 2.0) * eps;
  double worst = 0.0;
  for (const Complex& l : roots) {
    const double ml = modulus(l);
    if (ml == 0.0) continue;  // mu = 0 exactly (the closed-form roots at 0)
    const double eta = std::max(backward_error(p, l), eps);
    // S / |p'| in the form p = lambda^n (lambda - a) - c (lambda - E), p' = (n+1) lambda^n -
    // n a lambda^{n-1} - c; for |lambda| > 1 both divided by lambda^n (no overflow).
    double S, dp;
    if (ml > 1.0) {
      const Complex t = p.c * ipow(fast_div(1.0, l), p.n);
      S = ml + modulus(a) + modulus(t) * (ml + p.E);
      dp = modulus((n + 1.0) - n * a / l - t);
    } else {
      const Complex ln = ipow(l, p.n);
      S = modulus(ln) * (ml + modulus(a)) + modulus(p.c) * (ml + p.E);
      dp = modulus((n + 1.0) * ln - n * a * ln / l - p.c);
    }
    const double first_order = dp > 0.0 ? eta * S / dp : std::numeric_limits<double>::infinity();
    const double dlambda =
        std::min(first_order, std::sqrt(eta) * std::max(1.0, ml));  // an absolute change of lambda
    const double rel = n * dlambda / ml + rounding;  // relative uncertainty of |mu| = |lambda|^n
    const double mu = std::pow(ml, n);
    if (std::isfinite(mu)) worst = std::max(worst, 2.0 * rel * mu);  // an overflowing mu is far from 1
  }
  return worst;
}

double polynomial_spectral_radius(const FourTermPolynomial& p) {
  PolynomialSpectrum s;
  find_roots(p, false, s);
  double largest = 0.0;  // |mu| = |lambda|^n (|e^{i theta}| = 1); the largest root decides
  for (const Complex& r : s.roots) largest = std::max(largest, modulus(r));
  const double rho = std::pow(largest, static_cast<double>(p.n));
  if (!std::isfinite(rho)) throw NumericalError("polynomial route: spectral radius overflow");
  return rho;
}

namespace {

// H(lambda) = c (lambda - E) / (lambda - a), a = E + K: p = (lambda - a) (lambda^n - H), so the
// roots are lambda^n = H(lambda) (analysis/split_radius.h with P = lambda - a, Q = -c (lambda - E)).
struct Mobius {
  Complex c, a;
  double E;
  Complex H(Complex l) const { return c * fast_div(l - E, l - a); }
  // lambda H'/H = lambda (E - a) / ((lambda - E)(lambda - a)): the rate of arg H and log |H| along
  // a circle (d/dtheta of log H(R e^{i theta}) is i times it).
  Complex rate(Complex l) const { return fast_div(l * (E - a), (l - E) * (l - a)); }
};

// Distance from z to the arc of |lambda| = R between the angles lo < hi.
double arc_distance(Complex z, double R, double lo, double hi) {
  const double mz = modulus(z);
  double t = std::atan2(z.imag(), z.real());
  t -= kTwoPi * std::floor((t - lo) / kTwoPi);  // into [lo, lo + 2 pi)
  if (t <= hi) return std::abs(mz - R);
  return std::min(modulus(std::polar(R, lo) - z), modulus(std::polar(R, hi) - z));
}

// The angle where |H| is largest on the circle |lambda| = r: |lambda - E|^2 / |lambda - a|^2 is
// stationary where alpha sin theta + beta cos theta = gamma (the derivative of the quotient of
// r^2 + E^2 - 2 r E cos theta and r^2 + |a|^2 - 2 r (a_r cos theta + a_i sin theta)).
double largest_gain_angle(const Mobius& h, double r) {
  const double ar = h.a.real(), ai = h.a.imag(), E = h.E;
  const double alpha = E * (r * r + std::norm(h.a)) - ar * (r * r + E * E);
  const double beta = ai * (r * r + E * E), gamma = 2.0 * r * E * ai;
  const double s = std::hypot(alpha, beta);
  if (!(s > 0.0)) return 0.0;
  const double phi = std::atan2(alpha, beta), d = std::acos(std::clamp(gamma / s, -1.0, 1.0));
  const double t1 = phi + d, t2 = phi - d;
  return std::norm(h.H(std::polar(r, t1))) >= std::norm(h.H(std::polar(r, t2))) ? t1 : t2;
}

// Whether every root of p has |lambda| < R, R^n = level, by the count of analysis/split_radius.h:
// the roots outside are the zero a of P = lambda - a outside R plus the phase points of the circle
// (arg H(R e^{i theta}) - n theta a multiple of 2 pi) where |H| > R^n. For this H the set where
// |H| > R^n is one arc, in closed form: |c|^2 |lambda - E|^2 > level^2 |lambda - a|^2 is
// X cos theta + Y sin theta < Z. Each phase point in that arc (widened by its rounding) is
// located and |H| evaluated there. kUndecided where a phase point lies within its rounding of the
// level (`needed`: by how much, relative, the level must rise to decide it) or a bound fails.
enum class Count { kNone, kUndecided };
Count count_outside(const FourTermPolynomial& p, const Mobius& h, double level, double* needed) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const int n = p.n;
  const double R = std::exp(std::log(level) / n);
  // n log R differs from log level by the rounding of R: the correction, in extended precision.
  const double shift = static_cast<double>(std::log(static_cast<long double>(level)) -
                                           n * std::log(static_cast<long double>(R)));
  const double ma = modulus(h.a);
  if (!(ma < R * (1.0 - 64.0 * eps))) return Count::kUndecided;  // a outside (or on) the circle
  const double E = h.E, c2 = std::norm(h.c), L2 = level * level, R2 = R * R;
  const double X = 2.0 * R * (E * c2 - L2 * h.a.real()), Y = -2.0 * R * L2 * h.a.imag();
  const double Z = c2 * (R2 + E * E) - L2 * (R2 + ma * ma);
  const double s = std::hypot(X, Y);
  const double err = 16.0 * eps * (c2 * (R2 + E * E) + L2 * (R2 + ma * ma) + 2.0 * R * (E * c2 + L2 * ma));
  if (Z + err < -s) return Count::kNone;  // |H| < R^n on the whole circle
  if (!(s > 0.0) || Z - err >= s) return Count::kUndecided;
  const double t = std::clamp(Z / s, -1.0, 1.0), dt = err / s;
  const double half =
      std::acos(-t) + std::min(M_PI, dt / std::sqrt(std::max(1.0 - t * t, dt)) + std::sqrt(2.0 * dt));
  if (half >= M_PI) return Count::kUndecided;
  const double center = std::atan2(Y, X) + M_PI, lo = center - half, hi = center + half;
  // The phase psi = arg H - n theta falls monotonically over the arc when |d arg H / d theta|,
  // at most |lambda H'/H| <= R |E - a| / (|lambda - E| |lambda - a|), stays below n.
  const double rate = R * modulus(E - h.a) / (arc_distance(E, R, lo, hi) * arc_distance(h.a, R, lo, hi));
  if (!(rate < n)) return Count::kUndecided;
  // psi(theta) - psi(lo) in closed form. arg H = arg c + arg(lambda - E) - arg(lambda - a), and
  // along the circle arg(lambda - z) = theta + arg(1 - z / lambda) for |z| <= R, = arg(-z) +
  // arg(1 - lambda / z) for |z| > R. The last factor has a positive real part (|z / lambda|, resp.
  // |lambda / z|, is at most 1, and below 1 for z = a): its argument lies in [-pi/2, pi/2], so the
  // difference of the two factors' arguments is the principal argument of the one product
  // X = (1 - E / lambda or 1 - lambda / E) conj(1 - a / lambda), up to a positive factor
  // (lambda - E) conj(lambda - a), resp. sign(E) (E - lambda) conj(lambda - a) lambda.
  const bool E_inside = std::abs(E) <= R;
  auto turn_of = [&](Complex l) {
    const Complex X =
        E_inside ? (l - E) * std::conj(l - h.a) : (E - l) * std::conj(l - h.a) * l * (E > 0.0 ? 1.0 : -1.0);
    return std::atan2(X.imag(), X.real());
  };
  const Complex l_lo = std::polar(R, lo);
  const double turn_lo = turn_of(l_lo), drift = (E_inside ? 0.0 : -1.0) - n;
  auto psi_from_lo = [&](double theta, Complex l) { return turn_of(l) - turn_lo + drift * (theta - lo); };
  const Complex H_lo = h.H(l_lo);
  const double psi_lo = std::remainder(std::arg(H_lo) - std::fmod(n * lo, kTwoPi), kTwoPi);
  const double drop = psi_from_lo(hi, std::polar(R, hi));  // negative
  const long first = static_cast<long>(std::floor(psi_lo / kTwoPi));
  const long last = static_cast<long>(std::floor((psi_lo + drop) / kTwoPi));
  if (first - last > 4) return Count::kUndecided;  // more than a few roots at or above the level
  for (long k = first; k > last; --k) {
    // Phase point k: psi_lo + psi_from_lo(theta) = 2 pi k, by Newton (d psi / d theta = Re rate - n),
    // until |H| there is decided below the level. g = log |H| - n log R at theta; its rounding (a
    // few eps, and |lambda H'/H| <= rate times the rounding of lambda); and how much it can change
    // between theta and the phase point, which the residual of psi and the rounding of n theta place
    // within (|miss| + ...) / (n - rate). Newton stops once the residual is that rounding.
    const double target = kTwoPi * k - psi_lo;
    const double psi_rounding = 4.0 * eps * (n * (std::abs(lo) + std::abs(hi)) + 10.0);
    double theta = lo + (hi - lo) * target / drop, g = 0.0, eta = 0.0;
    for (int it = 0; it < 8; ++it) {
      const Complex l = std::polar(R, theta);
      const double miss = psi_from_lo(theta, l) - target;
      g = std::log(modulus(h.H(l)) / level) + shift;
      eta = 16.0 * eps * (1.0 + rate) + rate * (std::abs(miss) + psi_rounding) / (n - rate);
      if (g < -eta || std::abs(miss) <= psi_rounding) break;
      theta = std::clamp(theta - miss / (h.rate(l).real() - n), lo, hi);
    }
    if (!(g < -eta)) {
      *needed = std::max(*needed, g + 2.0 * eta);
      return Count::kUndecided;
    }
  }
  return Count::kNone;
}

}  // namespace

bool no_root_above(const FourTermPolynomial& p, double level) {
  if (!(level > 0.0) || !std::isfinite(level) || p.c == Complex(0.0, 0.0)) return false;
  double needed = 0.0;
  return count_outside(p, Mobius{p.c, p.E + p.K, p.E}, level, &needed) == Count::kNone;
}

RadiusOnly radius_only(const FourTermPolynomial& p) {
  RadiusOnly out;
  const int n = p.n;
  auto all_roots = [&] {
    out.spectral_radius = polynomial_spectral_radius(p);
    out.certified = false;
    return out;
  };
  // The companion route (small n) and the closed form (c = 0) are not the roots computed below.
  if (p.c == Complex(0.0, 0.0) || n + 1 <= kCompanionLimit) return all_roots();
  const CircleRoots circle(p);
  const Mobius h{p.c, circle.a, p.E};
  // The roots nearest the largest |H| on the circle of the roots: mu_j = H(lambda_j).
  const double top = largest_gain_angle(h, circle.radius);
  const long j0 = std::lround((top - circle.phase) * n / kTwoPi);
  double largest = 0.0;
  int done[3] = {-1, -1, -1};
  for (int d = -1; d <= 1; ++d) {
    int j = static_cast<int>(((j0 + d) % n + n) % n);
    if (circle.real) j = std::min(j, circle.partner(j));  // the computed one of a conjugate pair
    if (std::find(std::begin(done), std::end(done), j) != std::end(done)) continue;
    done[d + 1] = j;
    bool ok = false;
    const Complex r = circle.root(p, j, false, &ok);
    if (!ok || !finite(r) || !(backward_error(p, r) < 1e-11)) return all_roots();
    largest = std::max(largest, modulus(r));
  }
  const double rho = std::pow(largest, static_cast<double>(n));  // as polynomial_spectral_radius
  if (!(rho > 0.0) || !std::isfinite(rho)) return all_roots();
  // Where a phase point lies within its rounding of the level (the rounding of |H| grows with
  // |lambda H'/H|), once more with the level raised by what that needs, if it is small.
  double slack = radius_certificate_slack(n), needed = 0.0;
  Count count = count_outside(p, h, rho * (1.0 + slack), &needed);
  if (count == Count::kUndecided && needed > 0.0 && needed < kLargestRaisedSlack) {
    slack = (1.0 + slack) * std::exp(2.0 * needed) - 1.0;
    needed = 0.0;
    count = count_outside(p, h, rho * (1.0 + slack), &needed);
  }
  if (count != Count::kNone) return all_roots();
  out.spectral_radius = rho;
  out.certified = true;
  out.slack = slack;
  return out;
}

}  // namespace oilc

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

// Newton from the roots of the K = 0 polynomial (the n-th roots of c); the last root from the
// sum of all roots (E + K), polished on p itself. `log_form` uses the logarithmic Newton map,
// slower but convergent from further away.
std::vector<Complex> newton_roots(const FourTermPolynomial& p, bool log_form, bool* converged,
                                  bool* stayed_home) {
  *converged = true;
  *stayed_home = true;
  const int n = p.n;
  std::vector<Complex> roots(static_cast<size_t>(n) + 1);
  const double radius = std::pow(std::abs(p.c), 1.0 / n);
  // Real coefficients (one axis): the roots come in conjugate pairs, and so do the starting
  // points, lambda_0 at angle (arg c + 2 pi j) / n; compute one of each pair.
  const bool real = p.c.imag() == 0.0 && p.K.imag() == 0.0;
  const bool positive = p.c.real() > 0.0;
  const double phase = real ? (positive ? 0.0 : M_PI / n) : std::arg(p.c) / n;
  const double half_spacing = radius * std::sin(M_PI / n);  // half the distance of neighbours
  Complex sum = 0.0;
  const Complex a = p.E + p.K;
  for (int j = 0; j < n; ++j) {
    if (real) {
      const int partner = positive ? (n - j) % n : n - 1 - j;
      if (partner < j) {
        roots[static_cast<size_t>(j)] = std::conj(roots[static_cast<size_t>(partner)]);
        sum += roots[static_cast<size_t>(j)];
        continue;
      }
    }
    // First-order correction of the K = 0 root lambda_0: lambda^n = c (1 + K / (lambda - a))
    // gives lambda ~ lambda_0 (1 + K / (n (lambda_0 - a))).
    const Complex root0 = std::polar(radius, phase + kTwoPi * j / n);
    const Complex start = root0 * (1.0 + fast_div(p.K, static_cast<double>(n) * (root0 - a)));
    Complex& r = roots[static_cast<size_t>(j)];
    bool ok = false;
    r = log_form ? polish_log(p, start, 60, &ok) : polish_plain(p, start, 40, &ok);
    *converged = *converged && ok;
    *stayed_home = *stayed_home && modulus(r - root0) < half_spacing;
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

}  // namespace oilc

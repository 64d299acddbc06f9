#include "analysis/mismatch_polynomial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "model/errors.h"

namespace oilc {
namespace {

using Poly = std::vector<double>;  // ascending powers

Poly add(const Poly& a, const Poly& b) {
  Poly out(std::max(a.size(), b.size()), 0.0);
  for (size_t i = 0; i < a.size(); ++i) out[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) out[i] += b[i];
  return out;
}

Poly mul(const Poly& a, const Poly& b) {
  Poly out(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

Poly scale(double s, Poly a) {
  for (double& c : a) c *= s;
  return a;
}

// det(lambda I - X): monic, from the eigenvalues of the small matrix X.
Poly characteristic(const Eigen::MatrixXd& X) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(X, false);
  if (es.info() != Eigen::Success) throw NumericalError("mismatch polynomial: eigenvalues of the plant block failed");
  std::vector<Complex> c{Complex(1.0)};
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Complex r = es.eigenvalues()(i);
    std::vector<Complex> next(c.size() + 1, Complex(0.0));
    for (size_t k = 0; k < c.size(); ++k) {
      next[k + 1] += c[k];
      next[k] -= r * c[k];
    }
    c = std::move(next);
  }
  Poly out(c.size());
  for (size_t k = 0; k < c.size(); ++k) out[k] = c[k].real();
  return out;
}

Complex horner(const Poly& a, Complex z) {
  Complex v(0.0);
  for (size_t k = a.size(); k-- > 0;) v = v * z + a[k];
  return v;
}

Complex horner_derivative(const Poly& a, Complex z) {
  Complex v(0.0);
  for (size_t k = a.size(); k-- > 1;) v = v * z + static_cast<double>(k) * a[k];
  return v;
}

double horner_abs(const Poly& a, double r) {
  double v = 0.0;
  for (size_t k = a.size(); k-- > 0;) v = v * r + std::abs(a[k]);
  return v;
}

Complex power(Complex z, int n) { return std::polar(std::pow(std::abs(z), n), n * std::arg(z)); }

// p / p' without overflow: divided through by z^n where |z| > 1.
Complex newton_ratio(const SplitPolynomial& p, Complex z) {
  const Complex P = horner(p.P, z), dP = horner_derivative(p.P, z);
  const Complex Q = horner(p.Q, z), dQ = horner_derivative(p.Q, z);
  if (std::abs(z) > 1.0) {
    const Complex t = power(1.0 / z, p.n);
    return (P + t * Q) / (static_cast<double>(p.n) * P / z + dP + t * dQ);
  }
  const Complex zn = power(z, p.n);
  return (zn * P + Q) / (static_cast<double>(p.n) * zn / z * P + zn * dP + dQ);
}

double backward_error(const SplitPolynomial& p, Complex z) {
  const double r = std::abs(z);
  const double scale = std::pow(r, p.n) * horner_abs(p.P, r) + horner_abs(p.Q, r);
  return std::abs(p(z)) / scale;
}

// Aberth's initial guesses from the Newton polygon of the sparse coefficient list.
std::vector<Complex> initial_guesses(const SplitPolynomial& p) {
  std::vector<std::pair<int, double>> pts;  // (power, log |coefficient|)
  for (size_t k = 0; k < p.Q.size(); ++k) {
    if (p.Q[k] != 0.0) pts.push_back({static_cast<int>(k), std::log(std::abs(p.Q[k]))});
  }
  for (size_t k = 0; k < p.P.size(); ++k) {
    if (p.P[k] != 0.0) {
      const int power_k = p.n + static_cast<int>(k);
      if (!pts.empty() && pts.back().first == power_k) {
        pts.back().second = std::log(std::abs(std::exp(pts.back().second) + std::abs(p.P[k])));
      } else {
        pts.push_back({power_k, std::log(std::abs(p.P[k]))});
      }
    }
  }
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<int, double>> hull;  // upper convex hull
  for (const auto& q : pts) {
    while (hull.size() >= 2) {
      const auto& a = hull[hull.size() - 2];
      const auto& b = hull.back();
      const double cross = (b.first - a.first) * (q.second - a.second) - (b.second - a.second) * (q.first - a.first);
      if (cross >= 0.0) hull.pop_back(); else break;
    }
    hull.push_back(q);
  }
  std::vector<Complex> z;
  const double offset = 0.4;
  for (size_t i = 0; i + 1 < hull.size(); ++i) {
    const int m = hull[i + 1].first - hull[i].first;
    const double r = std::exp((hull[i].second - hull[i + 1].second) / m);
    for (int j = 0; j < m; ++j) z.push_back(std::polar(r, 2.0 * M_PI * (j + offset) / m + 0.1 * static_cast<double>(i)));
  }
  // Zero roots (leading zero coefficients of Q) are exact.
  for (int k = 0; k < (pts.empty() ? 0 : pts.front().first); ++k) z.push_back(0.0);
  return z;
}

}  // namespace

Complex SplitPolynomial::operator()(Complex lambda) const {
  return power(lambda, n) * horner(P, lambda) + horner(Q, lambda);
}

int SplitPolynomial::degree() const {
  int d = static_cast<int>(Q.size()) - 1;
  for (size_t k = P.size(); k-- > 0;) {
    if (P[k] != 0.0) return std::max(d, n + static_cast<int>(k));
  }
  return d;
}

SplitPolynomial mismatch_polynomial(const PlantBlock& b, const WaypointInterval& w, int n, double kf, double kl) {
  require_int_in_range("waypoints", n, 1, 100000000);
  const Poly D = characteristic(b.Phi);
  Poly N[3];
  for (int i = 0; i < 3; ++i) {
    // Determinant lemma: det(lambda I - Phi - Gamma_i C) = D - C adj(lambda I - Phi) Gamma_i.
    N[i] = add(D, scale(-1.0, characteristic(b.Phi + b.Gamma.col(i) * b.C)));
    N[i].pop_back();  // the monic terms cancel exactly
  }
  const double g = w.gamma, c = w.beta + w.gamma * w.alpha;
  const double s0 = w.alpha, s1 = c - w.alpha * g, sn = -c * std::pow(g, n - 1);
  const Poly lam{0.0, 1.0}, one_minus{1.0, -g};
  const Poly tail = add(mul(lam, N[2]), scale(b.d_r, D));  // lambda N_2 + d_r D
  SplitPolynomial p;
  p.n = n;
  p.P = add(mul(one_minus, D), scale(kl * sn, tail));
  const Poly learn = add(add(N[0], mul(lam, N[1])), scale(b.d_u, D));  // N_0 + lambda N_1 + d_u D
  p.Q = add(mul(one_minus, add(scale(-kf, D), scale(kl, learn))), scale(kl, mul(tail, Poly{s0, s1})));
  p.spurious = 1.0 / g;
  return p;
}

Complex mismatch_characteristic_value(const SplitPolynomial& p, const WaypointInterval& w, Complex lambda) {
  return p(lambda) / (1.0 - w.gamma * lambda);
}

std::vector<Complex> mismatch_polynomial_roots(const SplitPolynomial& input) {
  // Coefficients at rounding level (below 1e-14 of the largest) carry no information: decays
  // over long intervals and states the plant overwrites every interval leave them. Zeroed,
  // they become exact roots at zero (eigenvalues mu = 0) instead of noise for the iteration;
  // the backward error this costs is checked below like every other.
  SplitPolynomial p = input;
  double big = 0.0;
  for (double c : p.P) big = std::max(big, std::abs(c));
  for (double c : p.Q) big = std::max(big, std::abs(c));
  for (double& c : p.P) c = std::abs(c) <= 1e-14 * big ? 0.0 : c;
  for (double& c : p.Q) c = std::abs(c) <= 1e-14 * big ? 0.0 : c;
  const int N = p.degree();
  std::vector<Complex> z = initial_guesses(p);
  if (static_cast<int>(z.size()) != N) throw NumericalError("mismatch polynomial: Newton polygon gave a wrong root count");
  std::vector<char> done(z.size(), 0);
  for (size_t k = 0; k < z.size(); ++k) done[k] = z[k] == Complex(0.0);
  for (int it = 0; it < 200; ++it) {
    bool all = true;
    for (size_t k = 0; k < z.size(); ++k) {
      if (done[k]) continue;
      const Complex ratio = newton_ratio(p, z[k]);
      Complex sum(0.0);
      for (size_t j = 0; j < z.size(); ++j) {
        if (j != k) sum += 1.0 / (z[k] - z[j]);
      }
      const Complex step = ratio / (1.0 - ratio * sum);  // Aberth-Ehrlich
      z[k] -= step;
      if (std::abs(step) <= 1e-14 * std::max(1e-3, std::abs(z[k]))) done[k] = 1; else all = false;
    }
    if (all) break;
  }
  // Validation: finite, small backward error, distinct, the spurious root present.
  size_t spurious = z.size();
  double nearest = 1e300;
  for (size_t k = 0; k < z.size(); ++k) {
    if (!std::isfinite(z[k].real()) || !std::isfinite(z[k].imag())) throw NumericalError("mismatch polynomial: a root is not finite");
    if (z[k] != Complex(0.0) && backward_error(p, z[k]) > 1e-10) {
      throw NumericalError("mismatch polynomial: backward error " + std::to_string(backward_error(p, z[k])));
    }
    const double d = std::abs(z[k] - p.spurious);
    if (d < nearest) {
      nearest = d;
      spurious = k;
    }
  }
  if (!(nearest < 1e-7 * p.spurious)) throw NumericalError("mismatch polynomial: the root 1/gamma was not found");
  // Two guesses that converged to one simple root would leave another root out: the sum of
  // the roots (Vieta) tells. Multiple roots (repeated plant modes) pass.
  auto coefficient = [&p](int k) {
    double a = 0.0;
    if (k >= p.n && k - p.n < static_cast<int>(p.P.size())) a += p.P[static_cast<size_t>(k - p.n)];
    if (k < static_cast<int>(p.Q.size())) a += p.Q[static_cast<size_t>(k)];
    return a;
  };
  Complex sum(0.0);
  double size = 0.0;
  for (const Complex& r : z) {
    sum += r;
    size += std::abs(r);
  }
  const Complex expected = -coefficient(N - 1) / coefficient(N);
  if (std::abs(sum - expected) > 1e-8 * std::max(1.0, size)) {
    throw NumericalError("mismatch polynomial: the roots do not sum to the polynomial's coefficient ratio");
  }
  z.erase(z.begin() + static_cast<long>(spurious));
  return z;
}

}  // namespace oilc

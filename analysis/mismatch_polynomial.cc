#include "analysis/mismatch_polynomial.h"

#include "analysis/split_radius.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>

#include "model/errors.h"
#include "model/limits.h"

namespace oilc {
namespace {

using Poly = std::vector<long double>;  // ascending powers, extended precision

Poly add(const Poly& a, const Poly& b) {
  Poly out(std::max(a.size(), b.size()), 0.0L);
  for (size_t i = 0; i < a.size(); ++i) out[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) out[i] += b[i];
  return out;
}

Poly mul(const Poly& a, const Poly& b) {
  Poly out(a.size() + b.size() - 1, 0.0L);
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

Poly scale(long double s, Poly a) {
  for (long double& c : a) c *= s;
  return a;
}

// det(lambda I - X): monic, in extended precision (the coefficients bound the accuracy of every
// root: mu = lambda^n multiplies a root's relative error by n). X is reduced to upper Hessenberg
// form H by Householder reflections (a similarity, backward stable); La Budde's recurrence then
// gives the characteristic polynomials p_i of H's leading i x i blocks (1-based h_rc):
//   p_i = (lambda - h_ii) p_{i-1} - sum_{k=1}^{i-1} h_{i-k,i} (prod_{j=i-k+1}^{i} h_{j,j-1}) p_{i-k-1}.
Poly characteristic(const Eigen::MatrixXd& X) {
  const int m = static_cast<int>(X.rows());
  std::vector<long double> H(static_cast<size_t>(m * m));
  auto h = [&](int r, int c) -> long double& { return H[static_cast<size_t>(r * m + c)]; };  // 0-based
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) h(r, c) = X(r, c);
  }
  std::vector<long double> v(static_cast<size_t>(m));
  for (int k = 0; k + 2 < m; ++k) {
    // The reflection I - 2 v v^T / v^T v that zeroes column k below its subdiagonal.
    long double norm2 = 0.0L;
    for (int r = k + 1; r < m; ++r) norm2 += h(r, k) * h(r, k);
    if (norm2 == 0.0L) continue;
    const long double x0 = h(k + 1, k), alpha = x0 >= 0.0L ? -std::sqrt(norm2) : std::sqrt(norm2);
    for (int r = k + 1; r < m; ++r) v[static_cast<size_t>(r)] = h(r, k);
    v[static_cast<size_t>(k + 1)] -= alpha;
    const long double vv = norm2 - x0 * x0 + (x0 - alpha) * (x0 - alpha);
    if (!(vv > 0.0L)) continue;
    for (int c = k; c < m; ++c) {  // from the left: rows k+1..m-1
      long double s = 0.0L;
      for (int r = k + 1; r < m; ++r) s += v[static_cast<size_t>(r)] * h(r, c);
      s *= 2.0L / vv;
      for (int r = k + 1; r < m; ++r) h(r, c) -= s * v[static_cast<size_t>(r)];
    }
    for (int r = 0; r < m; ++r) {  // from the right: columns k+1..m-1
      long double s = 0.0L;
      for (int c = k + 1; c < m; ++c) s += h(r, c) * v[static_cast<size_t>(c)];
      s *= 2.0L / vv;
      for (int c = k + 1; c < m; ++c) h(r, c) -= s * v[static_cast<size_t>(c)];
    }
    for (int r = k + 2; r < m; ++r) h(r, k) = 0.0L;  // zero by construction
  }
  // p[i] holds the i + 1 coefficients of p_i, ascending.
  std::vector<Poly> p(static_cast<size_t>(m) + 1);
  p[0] = Poly{1.0L};
  for (int i = 1; i <= m; ++i) {
    Poly next(static_cast<size_t>(i) + 1, 0.0L);
    const Poly& last = p[static_cast<size_t>(i - 1)];
    const long double diagonal = h(i - 1, i - 1);
    for (size_t j = 0; j < last.size(); ++j) {
      next[j + 1] += last[j];
      next[j] -= diagonal * last[j];
    }
    long double product = 1.0L;
    for (int k = 1; k < i; ++k) {
      product *= h(i - k, i - k - 1);                            // h_{i-k+1, i-k}, 1-based
      if (product == 0.0L) break;                                // every longer product holds the same zero
      const long double weight = h(i - k - 1, i - 1) * product;  // h_{i-k, i} (prod)
      const Poly& earlier = p[static_cast<size_t>(i - k - 1)];
      for (size_t j = 0; j < earlier.size(); ++j) next[j] -= weight * earlier[j];
    }
    p[static_cast<size_t>(i)] = std::move(next);
  }
  return p[static_cast<size_t>(m)];
}

template <typename T, typename Z>
Z horner(const std::vector<T>& a, Z z) {
  Z v(0.0);
  for (size_t k = a.size(); k-- > 0;) v = v * z + a[k];
  return v;
}

template <typename T, typename Z>
Z horner_derivative(const std::vector<T>& a, Z z) {
  Z v(0.0);
  for (size_t k = a.size(); k-- > 1;) v = v * z + static_cast<T>(k) * a[k];
  return v;
}

double horner_abs(const std::vector<double>& a, double r) {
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

// |p(z)| over the sum of the moduli of its terms: of the double coefficients (the polynomial
// the iteration solves), and in extended precision of the untruncated ones.
double backward_error(const SplitPolynomial& p, Complex z) {
  const double r = std::abs(z);
  return std::abs(p(z)) / (std::pow(r, p.n) * horner_abs(p.P, r) + horner_abs(p.Q, r));
}

double extended_backward_error(const SplitPolynomial& p, Complex z) {
  using LC = std::complex<long double>;
  const LC x(z.real(), z.imag());
  const long double r = std::abs(x);
  long double ap = 0.0L, aq = 0.0L;
  for (size_t k = p.P_extended.size(); k-- > 0;) ap = ap * r + std::abs(p.P_extended[k]);
  for (size_t k = p.Q_extended.size(); k-- > 0;) aq = aq * r + std::abs(p.Q_extended[k]);
  const LC value = std::pow(x, p.n) * horner(p.P_extended, x) + horner(p.Q_extended, x);
  return static_cast<double>(std::abs(value) / (std::pow(r, static_cast<long double>(p.n)) * ap + aq));
}

// Aberth's initial guesses from the Newton polygon of the sparse coefficient list.
std::vector<Complex> initial_guesses(const SplitPolynomial& p) {
  std::map<int, double> coefficient;  // power -> a_k = P_{k-n} + Q_k, where either is present
  for (size_t k = 0; k < p.Q.size(); ++k) coefficient[static_cast<int>(k)] += p.Q[k];
  for (size_t k = 0; k < p.P.size(); ++k) coefficient[p.n + static_cast<int>(k)] += p.P[k];
  std::vector<std::pair<int, double>> pts;  // (power, log |coefficient|)
  for (const auto& [k, a] : coefficient) {
    if (a != 0.0) pts.push_back({k, std::log(std::abs(a))});
  }
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<int, double>> hull;  // upper convex hull
  for (const auto& q : pts) {
    while (hull.size() >= 2) {
      const auto& a = hull[hull.size() - 2];
      const auto& b = hull.back();
      const double cross =
          (b.first - a.first) * (q.second - a.second) - (b.second - a.second) * (q.first - a.first);
      if (cross >= 0.0)
        hull.pop_back();
      else
        break;
    }
    hull.push_back(q);
  }
  std::vector<Complex> z;
  const double offset = 0.4;
  for (size_t i = 0; i + 1 < hull.size(); ++i) {
    const int m = hull[i + 1].first - hull[i].first;
    const double r = std::exp((hull[i].second - hull[i + 1].second) / m);
    for (int j = 0; j < m; ++j)
      z.push_back(std::polar(r, 2.0 * M_PI * (j + offset) / m + 0.1 * static_cast<double>(i)));
  }
  // Zero roots (leading zero coefficients of Q) are exact.
  for (int k = 0; k < (pts.empty() ? 0 : pts.front().first); ++k) z.push_back(0.0);
  return z;
}

// Coefficients at rounding level (below 1e-14 of the largest) carry no information: decays over
// long intervals and states the plant overwrites every interval leave them. Zeroed, they become
// exact roots at zero (eigenvalues mu = 0) instead of noise for the iteration; the backward error
// this costs is checked like every other.
SplitPolynomial truncated(const SplitPolynomial& input) {
  SplitPolynomial p = input;
  double big = 0.0;
  for (double c : p.P) big = std::max(big, std::abs(c));
  for (double c : p.Q) big = std::max(big, std::abs(c));
  for (double& c : p.P) c = std::abs(c) <= 1e-14 * big ? 0.0 : c;
  for (double& c : p.Q) c = std::abs(c) <= 1e-14 * big ? 0.0 : c;
  return p;
}

// Three Newton steps in extended precision against the untruncated coefficients (the plant's
// poles near 1 make the double coefficients cancel there); the polished root where it lowers the
// extended backward error, else r.
Complex polished(const SplitPolynomial& input, Complex r) {
  using LC = std::complex<long double>;
  LC x(r.real(), r.imag());
  for (int it = 0; it < 3; ++it) {
    const LC P = horner(input.P_extended, x), dP = horner_derivative(input.P_extended, x);
    const LC Q = horner(input.Q_extended, x), dQ = horner_derivative(input.Q_extended, x);
    const long double nn = static_cast<long double>(input.n);
    LC step;
    if (std::abs(x) > 1.0L) {
      const LC t = std::pow(1.0L / x, input.n);
      step = (P + t * Q) / (nn * P / x + dP + t * dQ);
    } else {
      const LC xn = std::pow(x, input.n);
      step = (xn * P + Q) / (nn * xn / x * P + xn * dP + dQ);
    }
    if (!std::isfinite(std::abs(step))) break;
    x -= step;
  }
  const Complex out(static_cast<double>(x.real()), static_cast<double>(x.imag()));
  return extended_backward_error(input, out) < extended_backward_error(input, r) ? out : r;
}

}  // namespace

Complex SplitPolynomial::operator()(Complex lambda) const {
  return power(lambda, n) * horner(P, lambda) + horner(Q, lambda);
}

int SplitPolynomial::degree() const {
  int d = -1;
  for (size_t k = 0; k < Q.size(); ++k) {
    if (Q[k] != 0.0) d = std::max(d, static_cast<int>(k));
  }
  for (size_t k = 0; k < P.size(); ++k) {
    if (P[k] != 0.0) d = std::max(d, n + static_cast<int>(k));
  }
  return d;
}

PlantPolynomials plant_polynomials(const PlantBlock& b) {
  PlantPolynomials out;
  out.D = characteristic(b.Phi);
  for (int i = 0; i < 3; ++i) {
    // Determinant lemma: det(lambda I - Phi - Gamma_i C) = D - C adj(lambda I - Phi) Gamma_i.
    out.N[i] = add(out.D, scale(-1.0L, characteristic(b.Phi + b.Gamma.col(i) * b.C)));
    out.N[i].pop_back();  // the monic terms cancel exactly
  }
  out.d_u = b.d_u;
  out.d_r = b.d_r;
  return out;
}

SplitPolynomial mismatch_polynomial(const PlantBlock& b, const WaypointInterval& w, int n, double kf,
                                    double kl) {
  require_int_in_range("waypoints", n, 1, limits::kMaxAnalysisWaypoints);
  return mismatch_polynomial(plant_polynomials(b), w, n, kf, kl);
}

SplitPolynomial mismatch_polynomial(const PlantPolynomials& pp, const WaypointInterval& w, int n, double kf,
                                    double kl) {
  require_int_in_range("waypoints", n, 1, limits::kMaxAnalysisWaypoints);
  const Poly& D = pp.D;
  const Poly* N = pp.N;
  const long double g = w.gamma, c = w.beta + w.gamma * w.alpha;
  const long double s0 = w.alpha, s1 = c - w.alpha * g,
                    sn = -c * std::pow(g, static_cast<long double>(n - 1));
  const long double kfl = kf, kll = kl;
  const Poly lam{0.0L, 1.0L}, one_minus{1.0L, -g};
  const Poly tail = add(mul(lam, N[2]), scale(pp.d_r, D));  // lambda N_2 + d_r D
  SplitPolynomial p;
  p.n = n;
  p.P_extended = add(mul(one_minus, D), scale(kll * sn, tail));
  const Poly learn = add(add(N[0], mul(lam, N[1])), scale(pp.d_u, D));  // N_0 + lambda N_1 + d_u D
  p.Q_extended =
      add(mul(one_minus, add(scale(-kfl, D), scale(kll, learn))), scale(kll, mul(tail, Poly{s0, s1})));
  p.P.assign(p.P_extended.begin(), p.P_extended.end());
  p.Q.assign(p.Q_extended.begin(), p.Q_extended.end());
  p.spurious = 1.0 / g;
  return p;
}

Complex mismatch_characteristic_value(const SplitPolynomial& p, const WaypointInterval& w, Complex lambda) {
  return p(lambda) / (1.0 - w.gamma * lambda);
}

namespace {
std::vector<Complex> find_roots(const SplitPolynomial& input, const std::vector<Complex>* warm);
}  // namespace

std::vector<Complex> mismatch_polynomial_roots(const SplitPolynomial& input) {
  return find_roots(input, nullptr);
}

std::vector<Complex> mismatch_polynomial_roots(const SplitPolynomial& input,
                                               const std::vector<Complex>& warm) {
  return find_roots(input, &warm);
}

namespace {

// The starting points of the iteration: the Newton polygon's guesses, or a neighbour's roots
// (warm, without 1/gamma) when they are finite and have as many zeros.
std::vector<Complex> starting_roots(const SplitPolynomial& p, const std::vector<Complex>* warm) {
  std::vector<Complex> z = initial_guesses(p);
  if (static_cast<int>(z.size()) != p.degree())
    throw NumericalError("mismatch polynomial: Newton polygon gave a wrong root count");
  if (warm != nullptr && warm->size() + 1 == z.size()) {
    const auto zeros = [](const std::vector<Complex>& v) {
      return std::count(v.begin(), v.end(), Complex(0.0));
    };
    bool finite = true;
    for (const Complex& r : *warm) finite = finite && std::isfinite(r.real()) && std::isfinite(r.imag());
    if (finite && zeros(*warm) == zeros(z)) {
      z = *warm;  // the neighbour's roots, and the root 1/gamma its list no longer holds
      z.push_back(p.spurious);
    }
  }
  return z;
}

// The roots held with their real and imaginary parts apart, for the O(N^2) sums of the Aberth
// iteration: 1/d as conj(d)/|d|^2 in plain arithmetic (std::complex division goes through
// libgcc's __divdc3, which took 60 % of a robust worst case), with the library division where
// that is not finite.
class AberthRoots {
 public:
  explicit AberthRoots(std::vector<Complex>& z) : z_(z), re_(z.size()), im_(z.size()) {
    for (size_t k = 0; k < z.size(); ++k) set(k, z[k]);
  }
  void set(size_t k, Complex value) {
    z_[k] = value;
    re_[k] = value.real();
    im_[k] = value.imag();
  }
  // sum over j != k of 1 / (z_k - z_j).
  Complex reciprocal_sum(size_t k) const {
    const double xr = re_[k], xi = im_[k];
    // Four independent partial sums, so that the divisions of neighbouring terms overlap.
    double sr[4] = {0.0, 0.0, 0.0, 0.0}, si[4] = {0.0, 0.0, 0.0, 0.0};
    auto range = [&](size_t from, size_t to) {
      size_t j = from;
      for (; j + 4 <= to; j += 4) {
        for (int l = 0; l < 4; ++l) {
          const double dr = xr - re_[j + l], di = xi - im_[j + l];
          const double inv = 1.0 / (dr * dr + di * di);
          sr[l] += dr * inv;
          si[l] -= di * inv;
        }
      }
      for (; j < to; ++j) {
        const double dr = xr - re_[j], di = xi - im_[j];
        const double inv = 1.0 / (dr * dr + di * di);
        sr[0] += dr * inv;
        si[0] -= di * inv;
      }
    };
    range(0, k);
    range(k + 1, z_.size());
    const Complex sum_fast((sr[0] + sr[1]) + (sr[2] + sr[3]), (si[0] + si[1]) + (si[2] + si[3]));
    if (std::isfinite(sum_fast.real()) && std::isfinite(sum_fast.imag())) return sum_fast;
    Complex sum = 0.0;  // coincident or extreme roots
    for (size_t j = 0; j < z_.size(); ++j) {
      if (j != k) sum += 1.0 / (z_[k] - z_[j]);
    }
    return sum;
  }

 private:
  std::vector<Complex>& z_;
  std::vector<double> re_, im_;
};

// The Aberth-Ehrlich iteration on every root not yet done (the zeros are). A root is done when
// its step falls below 1e-14 of it, or when the step has become small (1e-11) and stopped
// shrinking (it no longer converges quadratically: rounding noise, which otherwise kept most calls
// iterating to the cap). The roots that decide rho are polished and every root is validated after.
void aberth_iterate(const SplitPolynomial& p, std::vector<Complex>& z) {
  std::vector<char> done(z.size(), 0);
  for (size_t k = 0; k < z.size(); ++k) done[k] = z[k] == Complex(0.0);
  AberthRoots roots(z);
  std::vector<double> last_step(z.size(), 1e300);
  for (int it = 0; it < 200; ++it) {
    bool all = true;
    for (size_t k = 0; k < z.size(); ++k) {
      if (done[k]) continue;
      const Complex ratio = newton_ratio(p, z[k]);
      const Complex sum = roots.reciprocal_sum(k);
      const Complex step = ratio / (1.0 - ratio * sum);
      roots.set(k, z[k] - step);
      const double size = std::abs(step), scale = std::abs(z[k]);  // relative, also for tiny roots
      if (size <= 1e-14 * scale || (size <= 1e-11 * scale && size > 0.5 * last_step[k])) {
        done[k] = 1;
      } else {
        all = false;
      }
      last_step[k] = size;
    }
    if (all) break;
  }
}

// Newton steps in extended precision against the untruncated coefficients: the plant's poles
// near 1 make the double coefficients cancel there, for the roots within 1 % of the largest
// modulus (their mu = lambda^n are within a factor 0.99^n of rho; the roots the truncation put at
// or near zero stay roots of the truncated polynomial). The polished root is kept where it lowers
// the extended backward error.
void polish_leading_roots(const SplitPolynomial& input, const SplitPolynomial& p, std::vector<Complex>& z) {
  double largest = 0.0;  // over the eigenvalue roots: 1/gamma is larger and not one of them
  for (const Complex& r : z) {
    if (std::abs(r - p.spurious) > 1e-7 * p.spurious) largest = std::max(largest, std::abs(r));
  }
  for (Complex& r : z) {
    if (r == Complex(0.0) || input.P_extended.empty()) continue;
    if (!(backward_error(p, r) <= 1e-10)) {
      throw NumericalError("mismatch polynomial: backward error " + std::to_string(backward_error(p, r)));
    }
    if (std::abs(r) < 0.99 * largest) continue;
    r = polished(input, r);
  }
}

// Validation: every root finite with a small backward error, the spurious root 1/gamma present
// (its index is returned), and the sum of the roots that of the coefficients (Vieta: two guesses
// that converged to one simple root would leave another root out; multiple roots, repeated plant
// modes, pass).
size_t validated_spurious_root(const SplitPolynomial& input, const SplitPolynomial& p,
                               const std::vector<Complex>& z) {
  size_t spurious = z.size();
  double nearest = 1e300;
  for (size_t k = 0; k < z.size(); ++k) {
    if (!std::isfinite(z[k].real()) || !std::isfinite(z[k].imag()))
      throw NumericalError("mismatch polynomial: a root is not finite");
    // The extended-precision backward error (powl) only where the double one does not pass.
    if (z[k] != Complex(0.0) && !(backward_error(p, z[k]) <= 1e-10) &&
        !(extended_backward_error(input, z[k]) <= 1e-10)) {
      throw NumericalError("mismatch polynomial: backward error " + std::to_string(backward_error(p, z[k])));
    }
    const double d = std::abs(z[k] - p.spurious);
    if (d < nearest) {
      nearest = d;
      spurious = k;
    }
  }
  if (!(nearest < 1e-7 * p.spurious))
    throw NumericalError("mismatch polynomial: the root 1/gamma was not found");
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
  const int N = p.degree();
  const Complex expected = -coefficient(N - 1) / coefficient(N);
  if (std::abs(sum - expected) > 1e-8 * std::max(1.0, size)) {
    throw NumericalError("mismatch polynomial: the roots do not sum to the polynomial's coefficient ratio");
  }
  return spurious;
}

std::vector<Complex> find_roots(const SplitPolynomial& input, const std::vector<Complex>* warm) {
  const SplitPolynomial p = truncated(input);
  std::vector<Complex> z = starting_roots(p, warm);
  aberth_iterate(p, z);
  polish_leading_roots(input, p, z);
  z.erase(z.begin() + static_cast<long>(validated_spurious_root(input, p, z)));
  return z;
}
}  // namespace

namespace {

// |mu| of a root as the all-roots route computes it (spectrum_routes.cc): |polar(|lambda|^n, n arg lambda)|.
double eigenvalue_modulus(Complex lambda, int n) {
  return std::abs(std::polar(std::pow(std::abs(lambda), n), n * std::arg(lambda)));
}

// The root of p near a phase point: Newton on p from `start` in double (stopping as the Aberth
// iteration does), then the extended polish of the all-roots route, and its validation
// (backward error). NaN when it fails or lands on the spurious root 1/gamma.
Complex root_near(const SplitPolynomial& input, const SplitPolynomial& p, Complex start) {
  const Complex failed(std::numeric_limits<double>::quiet_NaN(), 0.0);
  Complex z = start;
  double last = 1e300;
  bool converged = false;
  for (int it = 0; it < 60 && !converged; ++it) {
    const Complex step = newton_ratio(p, z);
    if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) return failed;
    z -= step;
    const double size = std::abs(step), scale = std::abs(z);
    converged = size <= 1e-14 * scale || (size <= 1e-11 * scale && size > 0.5 * last);
    last = size;
  }
  if (!converged || !(backward_error(p, z) <= 1e-10)) return failed;
  if (std::abs(z - p.spurious) <= 1e-7 * p.spurious) return failed;
  z = polished(input, z);
  if (!(backward_error(p, z) <= 1e-10) && !(extended_backward_error(input, z) <= 1e-10)) return failed;
  return z;
}

}  // namespace

double all_roots_spectral_radius(const SplitPolynomial& input, std::vector<Complex>* warm) {
  std::vector<Complex> roots;
  if (warm != nullptr && !warm->empty()) {
    try {
      roots = mismatch_polynomial_roots(input, *warm);
    } catch (const NumericalError&) {
      roots = mismatch_polynomial_roots(input);  // cold, as without the warm start
    }
  } else {
    roots = mismatch_polynomial_roots(input);
  }
  double rho = 0.0;
  for (Complex r : roots) rho = std::max(rho, eigenvalue_modulus(r, input.n));
  if (warm != nullptr) *warm = std::move(roots);
  return rho;
}

RadiusOnly radius_only(const SplitPolynomial& input, std::vector<Complex>* warm) {
  RadiusOnly out;
  const int n = input.n;
  auto all_roots = [&] {
    // The Aberth iteration costs O(N^2) per sweep: beyond kAllRootsMaxDegree it would take minutes
    // to hours; the failure stands (the automatic route then goes matrix-free or dense).
    if (input.degree() > kAllRootsMaxDegree) {
      throw NumericalError(
          "mismatch polynomial: the radius-only count was not decided at n = " + std::to_string(n) +
          ", and all " + std::to_string(input.degree()) + " roots would take too long");
    }
    out.spectral_radius = all_roots_spectral_radius(input, warm);
    out.certified = false;
    return out;
  };
  if (n < kRadiusOnlyMinWaypoints || input.P_extended.empty()) return all_roots();
  const SplitPolynomial p = truncated(input);
  std::vector<std::complex<long double>> P(input.P_extended.begin(), input.P_extended.end()),
      Q(input.Q_extended.begin(), input.Q_extended.end());
  const SplitRootCounter f(n, P, Q);
  // The roots next to the phase points of the highest |H| (mu = lambda^n = H(lambda)): started
  // radially where |lambda|^n = |H|. First on the unit circle, then on the circle of the largest
  // root found if that lies elsewhere.
  double rho = 0.0;
  auto candidates = [&](const std::vector<SplitRootCounter::PhasePoint>& points, double level) {
    const double R = std::exp(std::log(level) / n);
    for (const auto& x : points) {
      const Complex r = root_near(input, p, std::polar(R * std::exp(x.excess / n), x.theta));
      if (std::isfinite(r.real())) rho = std::max(rho, eigenvalue_modulus(r, n));
    }
  };
  candidates(f.peaks(1.0, kPeakTie, 4), 1.0);
  if (rho > 0.0 && std::abs(std::log(rho)) > 1e-3 * n) candidates(f.peaks(rho, kPeakTie, 4), rho);
  if (!(rho > 0.0) || !std::isfinite(rho)) return all_roots();
  // The count: outside |lambda|^n = rho (1 + slack) only the spurious root 1/gamma (when it lies
  // there). More: the roots above were missed; search for their phase points and count again.
  double slack = radius_certificate_slack(n);
  for (int attempt = 0; attempt < 3; ++attempt) {
    const double level = rho * (1.0 + slack);
    const double R = std::exp(std::log(level) / n);
    if (std::abs(input.spurious - R) <= 1e-9 * R) return all_roots();
    const int expected = input.spurious > R ? 1 : 0;
    const SplitRootCounter::Count count = f.outside(level);
    if (count.decided && count.outside == expected) {
      out.spectral_radius = rho;
      out.certified = true;
      out.slack = slack;
      return out;
    }
    if (!count.decided) {
      if (!(count.needed > 0.0 && count.needed < kLargestRaisedSlack)) return all_roots();
      slack = (1.0 + slack) * std::exp(2.0 * count.needed) - 1.0;
    } else if (count.outside > expected) {
      const double before = rho;
      candidates(f.largest(level, kPeakTie, 8), level);
      if (!(rho > before)) return all_roots();
    } else {
      return all_roots();
    }
  }
  return all_roots();
}

}  // namespace oilc

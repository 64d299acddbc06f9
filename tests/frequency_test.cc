// The repetitive-control view (analysis/frequency.h, docs/frequency.md), every claim about H
// against a second route: H(lambda) = lambda^n at the eigenvalues of the dense iteration matrix
// and at the polynomial roots, max |H| against its closed form and against a brute-force grid,
// the certificate against the exact spectral radius by the dense and the polynomial routes, the
// certified k_l intervals inside the exact ones of the boundary computation, and the closed-form
// upper edge against `stability_intervals`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "analysis/characteristic_polynomial.h"
#include "analysis/frequency.h"
#include "analysis/mismatch_model.h"
#include "analysis/mismatch_polynomial.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "sweeps/boundary.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

IterationModel model(int n, double t_iter, double kf, double kl) {
  return constant_gain_model(n, t_iter, kf, kl);
}

IterationModel lagged(int n, double t_iter, double kf, double kl, double lag) {
  IterationModel m = model(n, t_iter, kf, kl);
  m.plant.actuation_lag = lag;
  return m;
}

IterationModel heavier(int n, double t_iter, double kf, double kl, double mass_error) {
  IterationModel m = model(n, t_iter, kf, kl);
  m.plant.mass_error = mass_error;
  return m;
}

// For every eigenvalue mu of the dense iteration matrix: some n-th root lambda of mu satisfies
// H(lambda) = mu (the dense route knows nothing of H). Returns the worst relative mismatch of the
// best root per eigenvalue.
double worst_dense_mismatch(const IterationModel& m) {
  const LoopTransfer h = loop_transfer(m);
  const std::vector<Complex> mus = dense_eigenvalues(build_iteration_matrix(m));
  double worst = 0.0;
  int examined = 0;
  for (Complex mu : mus) {
    if (std::abs(mu) < 1e-12) continue;  // a zero eigenvalue has no informative root
    ++examined;
    double best = 1e300;
    const double r = std::pow(std::abs(mu), 1.0 / m.n), a = std::arg(mu);
    for (int k = 0; k < m.n; ++k) {
      const Complex lambda = std::polar(r, (a + 2.0 * kPi * k) / m.n);
      best = std::min(best, std::abs(h(lambda) - mu) / std::max(1e-3, std::abs(mu)));
    }
    worst = std::max(worst, best);
  }
  EXPECT_GE(examined, m.n);  // the comparison covers (nearly) the whole spectrum
  return worst;
}

TEST(Frequency, HEqualsTheEigenvaluesOfTheDenseIterationMatrix) {
  for (const IterationModel& m :
       {model(8, 0.6, 1.0, 1.5), model(12, 1.2, 0.8, 1.0), model(10, 2.4, 0.5, -0.3),
        lagged(8, 0.6, 1.0, 1.0, 0.02), heavier(10, 1.2, 0.8, 1.3, 0.1), lagged(12, 2.4, 1.0, 0.6, 0.05)}) {
    EXPECT_LT(worst_dense_mismatch(m), 1e-6) << "n = " << m.n << " kl = " << m.kl_lateral;
  }
}

TEST(Frequency, HAtEveryPolynomialRootIsLambdaToTheN) {
  // Nominal: the four-term roots (n + 1 of them); f = lambda^n P - Q vanishes there.
  for (int n : {12, 240, 960}) {
    const IterationModel m = model(n, 2.4, 1.0, 1.7);
    const LoopTransfer h = loop_transfer(m);
    EXPECT_EQ(h.source, "four-term");
    const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
    const PolynomialSpectrum s = polynomial_spectrum(characteristic_polynomial(w, n, 1.0, 1.7));
    ASSERT_EQ(s.roots.size(), static_cast<size_t>(n + 1));
    for (Complex lambda : s.roots) {
      const Complex ln = std::pow(lambda, n);
      EXPECT_LT(std::abs(h(lambda) - ln), 1e-8 * std::max(1.0, std::abs(ln))) << "n = " << n;
    }
  }
  // Mismatch: the roots of the mismatch polynomial, including its spurious root 1/gamma.
  const IterationModel m = lagged(240, 2.4, 1.0, 1.0, 0.02);
  const LoopTransfer h = loop_transfer(m);
  EXPECT_EQ(h.source, "mismatch");
  EXPECT_EQ(h.spurious, 1);
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  const SplitPolynomial p = mismatch_polynomial(plant_block(m.plant, w, m.mode), w, m.n, 1.0, 1.0);
  const std::vector<Complex> roots = mismatch_polynomial_roots(p);
  ASSERT_FALSE(roots.empty());
  for (Complex lambda : roots) {
    const Complex ln = std::pow(lambda, m.n);
    EXPECT_LT(std::abs(h(lambda) - ln), 1e-6 * std::max(1.0, std::abs(ln)));
  }
  // The spurious root 1/gamma > 1 is a root of f = lambda^n P - Q (relative to its terms' size),
  // and it is the one pole of H outside the unit circle that the certificate allows.
  const Complex spurious(p.spurious, 0.0);
  EXPECT_GT(p.spurious, 1.0);
  double scale = 0.0;
  for (size_t k = 0; k < h.P.size(); ++k)
    scale += std::abs(static_cast<double>(h.P[k])) * std::pow(p.spurious, m.n + k);
  for (size_t k = 0; k < h.Q.size(); ++k)
    scale += std::abs(static_cast<double>(h.Q[k])) * std::pow(p.spurious, k);
  EXPECT_LT(std::abs(h.characteristic(spurious)), 1e-12 * scale);
  int outside = 0;
  for (Complex pole : transfer_poles(h)) {
    if (std::abs(pole) >= 1.0) {
      ++outside;
      EXPECT_NEAR(pole.real(), p.spurious, 1e-9);
    }
  }
  EXPECT_EQ(outside, 1);
}

TEST(Frequency, NominalMaximumIsAtThetaZeroOrPi) {
  // |H|^2 = c^2 (1 - 2 E x + E^2) / (1 - 2 a x + a^2), x = cos theta, a = E + K: a Moebius map of
  // x, monotone, so the maximum is at theta = 0 or pi.
  for (double kl : {-0.8, 0.3, 1.0, 1.6, 1.99}) {
    for (int n : {24, 240, 1920}) {
      const IterationModel m = model(n, 1.2, 1.0, kl);
      const LoopTransfer h = loop_transfer(m);
      const double closed = std::max(std::abs(h(Complex(1.0, 0.0))), std::abs(h(Complex(-1.0, 0.0))));
      EXPECT_NEAR(max_loop_gain(h).gain, closed, 1e-12 * std::max(1.0, closed))
          << "kl = " << kl << " n = " << n;
    }
  }
}

TEST(Frequency, MaximumIsNotBelowABruteForceGrid) {
  for (const IterationModel& m : {lagged(240, 2.4, 1.0, 1.0, 0.02), heavier(120, 1.2, 1.0, 1.4, -0.1),
                                  lagged(480, 2.4, 0.9, 1.2, 0.005)}) {
    const LoopTransfer h = loop_transfer(m);
    const LoopGainMaximum g = max_loop_gain(h);
    double brute = 0.0;
    const int M = 400000;
    for (int j = 0; j <= M; ++j) brute = std::max(brute, std::abs(h(std::polar(1.0, kPi * j / M))));
    EXPECT_GE(g.gain, brute * (1.0 - 1e-12));
    EXPECT_LE(g.gain, brute * (1.0 + 1e-6));  // and attained: near a grid point
    EXPECT_NEAR(std::abs(h(std::polar(1.0, g.theta))), g.gain, 1e-12 * g.gain);
    EXPECT_NEAR(g.frequency, g.theta / (2.0 * kPi * m.waypoint_duration()), 1e-9);
  }
}

// The proved bound brackets the true maximum: not below a 400 001-point grid or the nominal
// closed form, and within its tolerance of the sampled maximum.
TEST(Frequency, TheProvedBoundBracketsTheMaximum) {
  std::vector<IterationModel> models = {lagged(240, 2.4, 1.0, 1.0, 0.02),  heavier(120, 1.2, 1.0, 1.4, -0.1),
                                        lagged(480, 2.4, 0.9, 1.2, 0.005), model(240, 2.4, 1.0, 1.6),
                                        model(240, 2.4, 1.0, 0.5),         model(240, 2.4, 1.0, 1.0)};
  for (const IterationModel& m : models) {
    const LoopTransfer h = loop_transfer(m);
    const LoopGainBound b = loop_gain_bound(h, 1e-9);
    ASSERT_TRUE(b.resolved);
    double brute = std::max(std::abs(h(Complex(1.0, 0.0))), std::abs(h(Complex(-1.0, 0.0))));
    const int M = 400000;
    for (int j = 0; j <= M; ++j) brute = std::max(brute, std::abs(h(std::polar(1.0, kPi * j / M))));
    EXPECT_GE(b.upper, brute);
    EXPECT_LE(b.lower, b.upper);
    EXPECT_GE(b.lower, brute * (1.0 - 1e-9));
    EXPECT_LE(b.upper, std::max(brute, 1e-300) * (1.0 + 1e-8));
  }
}

// loop_gain_below decides both ways, and says kAbove exactly where a sample exceeds the level.
TEST(Frequency, TheLevelTestDecidesBothWays) {
  for (const IterationModel& m :
       {lagged(240, 2.4, 1.0, 1.0, 0.02), model(240, 2.4, 1.0, 1.6), heavier(120, 1.2, 1.0, 1.4, -0.1)}) {
    const LoopTransfer h = loop_transfer(m);
    const double top = max_loop_gain(h).gain;
    EXPECT_EQ(loop_gain_below(h, top * (1.0 + 1e-6)), GainTest::kBelow);
    EXPECT_EQ(loop_gain_below(h, top * (1.0 - 1e-6)), GainTest::kAbove);
    EXPECT_EQ(loop_gain_below(h, top * 0.5), GainTest::kAbove);
  }
  // A budget too small to split near the maximum leaves the question open, never answered wrong.
  const LoopTransfer h = loop_transfer(lagged(240, 2.4, 1.0, 1.0, 0.02));
  const double top = max_loop_gain(h).gain;
  EXPECT_EQ(loop_gain_below(h, top * (1.0 + 1e-12), 200), GainTest::kUnresolved);
}

// Where Q and P both nearly vanish at lambda = 1 (the common factor 1 - gamma lambda of the
// mismatch polynomial at small dt_ILC / b), the proof still goes through, and it is monotone in
// the level: proved below c, proved below every larger c. In these cases the cosine bound alone
// leaves the certificate unproved or contradicts a proved lower level.
TEST(Frequency, TheProofHoldsWhereQAndPNearlyVanishAtOne) {
  IterationModel a = heavier(2400, 2.4, 1.0, 0.5, 0.1);  // dt_ILC = 1 ms, rho = 0.545
  IterationModel b = heavier(30, 0.05, -1.0, -0.47506559823658234, 0.7312228422811324);
  IterationModel c = model(20, 0.3, 1.0, 1.0310464472622385);
  c.b = 1.0;
  c.plant.height_error = -0.0015864916956288;
  c.plant.actuation_lag = 0.10711079332274537;
  for (const IterationModel& m : {a, b, c}) {
    const LoopTransfer h = loop_transfer(m);
    const double top = max_loop_gain(h).gain;
    ASSERT_LT(top, 1.0);
    EXPECT_EQ(loop_gain_below(h, top * (1.0 + 1e-5)), GainTest::kBelow) << m.n;
    for (double level : {0.5 * (1.0 + top), 1.0, 2.0}) EXPECT_EQ(loop_gain_below(h, level), GainTest::kBelow);
    EXPECT_TRUE(certificate_holds(m)) << m.n;
    EXPECT_LT(spectral_radius_of(m), 1.0);  // what the certificate promises
  }
}

TEST(Frequency, BodeSamplesHaveTheirUnits) {
  const IterationModel m = model(240, 2.4, 1.0, 1.5);
  const FrequencyResponse r = frequency_response(m, 101);
  ASSERT_EQ(r.points.size(), 101u);
  EXPECT_DOUBLE_EQ(r.points.front().theta, 0.0);
  EXPECT_DOUBLE_EQ(r.points.back().theta, kPi);
  EXPECT_NEAR(r.points.back().frequency, 50.0, 1e-9);  // Nyquist of dt_ILC = 0.01 s
  for (const FrequencyPoint& p : r.points) {
    EXPECT_NEAR(p.magnitude, std::abs(p.H), 1e-15);
    EXPECT_LE(p.magnitude, r.maximum.gain * (1.0 + 1e-12));
  }
  EXPECT_THROW(frequency_response(m, 1), InputError);
}

TEST(Frequency, ThePhysicalResponseDoesNotDependOnDtIlc) {
  // |H| at a fixed physical frequency (Hz) and the certified and exact upper edges, for dt_ILC
  // 0.01 s and 0.005 s at T_iter = 2.4 s: the continuum limit H -> c (s + k_xi) / (s + k_xi (1 - k_l r)).
  for (double f_hz : {0.2, 0.5, 1.0}) {
    double prev = 0.0;
    for (int n : {240, 480}) {
      const IterationModel m = model(n, 2.4, 1.0, 1.5);
      const double g = std::abs(loop_transfer(m)(std::polar(1.0, 2.0 * kPi * f_hz * m.waypoint_duration())));
      if (prev > 0.0) {
        EXPECT_NEAR(g, prev, 0.01 * prev) << f_hz << " Hz";
      }
      prev = g;
    }
  }
  const double a = certified_upper_learning_gain_edge(model(240, 2.4, 1.0, 1.0));
  const double b = certified_upper_learning_gain_edge(model(480, 2.4, 1.0, 1.0));
  EXPECT_NEAR(a, b, 1e-4 * a);
}

// The exact spectral radius by the dense route (n small enough) and the polynomial route.
void expect_certificate_implies_stability(const IterationModel& m, int* certified, int* uncertified) {
  const FrequencyResponse r = frequency_response(m, 2);
  EXPECT_EQ(r.certified, certificate_holds(m));
  const double rho_poly = spectral_radius_of(m, SpectrumMethod::kPolynomial);
  if (r.certified) {
    ++*certified;
    EXPECT_LT(rho_poly, 1.0) << "n = " << m.n << " kf = " << m.kf_ss << " kl = " << m.kl_lateral;
    if (m.n <= 60) {
      EXPECT_LT(spectral_radius_of(m, SpectrumMethod::kDense), 1.0);
    }
  } else {
    ++*uncertified;
  }
  // Rouche's count without H stable: max |H| < 1 and too many poles of H outside means fewer
  // than all eigenvalue roots inside, so rho >= 1.
  if (r.maximum.gain < 1.0 && r.poles_outside > r.h.spurious) {
    EXPECT_GE(rho_poly, 1.0);
  }
}

TEST(Frequency, CertificateImpliesSpectralRadiusBelowOne) {
  OILC_RELEASE_ONLY("the certificate over a grid of gains and plants");
  int certified = 0, uncertified = 0;
  for (int n : {12, 60, 240}) {
    for (double kf : {0.5, 1.0, 1.5}) {
      for (double kl = -1.0; kl <= 3.0; kl += 0.125) {
        expect_certificate_implies_stability(model(n, 1.2, kf, kl), &certified, &uncertified);
        expect_certificate_implies_stability(lagged(n, 2.4, kf, kl, 0.02), &certified, &uncertified);
        expect_certificate_implies_stability(heavier(n, 2.4, kf, kl, 0.1), &certified, &uncertified);
      }
    }
  }
  EXPECT_GT(certified, 100);    // the check is not vacuous
  EXPECT_GT(uncertified, 100);  // nor is everything certified
}

TEST(Frequency, CertifiedIntervalsLieInsideTheExactIntervals) {
  struct Case {
    int n;
    double t_iter, kf, b;
    double lag;
  };
  int nonempty = 0;
  for (const Case c :
       {Case{60, 2.4, 1.0, 0.3112, 0.0}, Case{240, 2.4, 1.0, 0.3112, 0.0}, Case{240, 1.2, 0.5, 0.3112, 0.0},
        Case{120, 1.2, 1.5, 0.25, 0.0}, Case{240, 0.6, -0.5, 0.4, 0.0}, Case{120, 2.4, 1.0, 0.3112, 0.02},
        Case{60, 1.2, 0.8, 0.3112, 0.01}}) {
    IterationModel m = model(c.n, c.t_iter, c.kf, 1.0);
    m.b = c.b;
    m.plant.actuation_lag = c.lag;
    const StabilityIntervals exact = stability_intervals(m, FreeGain::kLearningGain, -3.0, 4.0, 1e-9);
    const std::vector<CertifiedInterval> cert = certified_learning_gain_intervals(m, -3.0, 4.0, 1e-9, 300);
    EXPECT_TRUE(certified_inside_exact(cert, exact)) << "n = " << c.n << " kf = " << c.kf;
    EXPECT_NO_THROW(require_certified_inside_exact(cert, exact));
    if (!cert.empty()) ++nonempty;
    // The containment checker itself refuses an interval that sticks out.
    if (!exact.intervals.empty()) {
      std::vector<CertifiedInterval> wider{{exact.intervals.front().lo, exact.intervals.front().hi + 1e-3}};
      EXPECT_FALSE(certified_inside_exact(wider, exact));
    }
  }
  EXPECT_GE(nonempty, 6);
}

TEST(Frequency, CertifiedUpperEdgeHasItsClosedForm) {
  // For k_l > k_f the maximum of |H| is at theta = 0, so |H(1)| = 1 ends the certificate:
  // k_l = (1 + k_f) / (1 + r). The scan of certificate_holds must end there.
  for (double kf : {0.0, 0.5, 1.0, 1.5}) {
    for (int n : {60, 240}) {
      const IterationModel m = model(n, 1.2, kf, 1.0);
      const std::vector<CertifiedInterval> cert = certified_learning_gain_intervals(m, -3.0, 4.0, 1e-10, 300);
      ASSERT_EQ(cert.size(), 1u) << "kf = " << kf;
      EXPECT_NEAR(cert.front().hi, certified_upper_learning_gain_edge(m), 1e-8)
          << "kf = " << kf << " n = " << n;
    }
  }
}

TEST(Frequency, ApproximateUpperEdgeMatchesTheExactBoundary) {
  // Measured errors (docs/thesis-claims.md, k_f = 0 and 1): ~3e-6 at T_iter = 2.4 s, ~2e-4 at
  // 1.2 s, ~8e-4 at 0.6 s (n = 240); the tolerances below leave a margin of two to four. The rule's edge k_f
  // + 1 is off by 1.4e-3, 0.05 and 0.16: the approximation must do at least 20 times better.
  struct Case {
    double t_iter, tolerance;
  };
  for (const Case c : {Case{2.4, 1e-5}, Case{1.2, 5e-4}, Case{0.6, 3e-3}}) {
    for (double kf = -0.5; kf <= 1.5 + 1e-12; kf += 0.25) {
      const IterationModel m = model(240, c.t_iter, kf, 1.0);
      const StabilityIntervals exact = stability_intervals(m, FreeGain::kLearningGain, -3.0, 4.0, 1e-10);
      ASSERT_FALSE(exact.intervals.empty());
      const double hi = exact.intervals.back().hi;
      const double approx = approximate_upper_learning_gain_edge(m);
      EXPECT_NEAR(approx, hi, c.tolerance) << "T_iter = " << c.t_iter << " kf = " << kf;
      EXPECT_LT(std::abs(approx - hi), 0.05 * std::abs(kf + 1.0 - hi))
          << "T_iter = " << c.t_iter << " kf = " << kf;
      EXPECT_LT(hi, kf + 1.0);  // the rule over-promises at the upper edge
    }
  }
}

TEST(Frequency, LowerEdgeAboveKfOneIsTheUnitRoot) {
  // For k_f > 1 the lower end is lambda = 1 crossing the unit circle: H(1) = 1 exactly.
  for (double kf : {1.2, 1.5, 1.9}) {
    for (double t : {0.6, 1.2, 2.4}) {
      const IterationModel m = model(240, t, kf, 1.0);
      const StabilityIntervals exact = stability_intervals(m, FreeGain::kLearningGain, -3.0, 4.0, 1e-11);
      ASSERT_FALSE(exact.intervals.empty());
      EXPECT_NEAR(exact.intervals.front().lo, unit_root_learning_gain_edge(m), 1e-8)
          << "kf = " << kf << " T = " << t;
    }
  }
}

TEST(Frequency, RefusesWhatHasNoSplitPolynomial) {
  IterationModel m = model(240, 2.4, 1.0, 1.0);
  m.kf_ds = 0.8;
  EXPECT_THROW(loop_transfer(m), InputError);
  m = model(240, 2.4, 1.0, 1.0);
  m.turn_angle = 0.1;
  EXPECT_THROW(loop_transfer(m), InputError);
  m = model(240, 2.4, 1.0, 1.0);
  m.terminal = TerminalAnchor::kPrinted;
  EXPECT_THROW(loop_transfer(m), InputError);
}

}  // namespace
}  // namespace oilc

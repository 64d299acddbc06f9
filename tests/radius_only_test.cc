// The radius-only routes (analysis/split_radius.h) against the all-roots routes they replace in
// spectral_radius_of: 10^4 random configurations of each polynomial, near-marginal, near-deadbeat
// and clustered (a lag) ones among them; agreement to 1e-12 relative (to the certificate's slack
// where that is larger, n >= 600) or a fallback to the all-roots route, never a disagreement. The
// count of roots outside a circle against the moduli of all roots, and the sweeps' verdicts with and
// without the route.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/characteristic_polynomial.h"
#include "analysis/mismatch_model.h"
#include "analysis/mismatch_polynomial.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "analysis/split_radius.h"
#include "model/errors.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

using LongComplex = std::complex<long double>;

double tolerance(int n) { return std::max(1e-12, radius_certificate_slack(n)); }

// A random nominal configuration: n up to 1000, any T_iter, gains on both sides of the rule, one
// in five near the deadbeat corner k_f - k_l ~ e^{-k_xi T_iter} (the special root meets the circle),
// one in ten with k_l ~ 0 and |k_f| ~ 1 (rho ~ 1), one in three turning.
FourTermPolynomial random_four_term(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  static const int sizes[] = {48, 60, 96, 120, 240, 480, 1000};
  const int n = sizes[std::uniform_int_distribution<int>(0, 6)(rng)];
  const double t_iter = 0.3 + 3.3 * u(rng);
  double kf = -0.5 + 2.0 * u(rng), kl = -1.0 + 3.5 * u(rng);
  const int kind = std::uniform_int_distribution<int>(0, 9)(rng);
  if (kind <= 1) kl = kf - std::exp(-4.0 * t_iter) * (0.2 + 2.0 * u(rng));
  if (kind == 2) {
    kf = u(rng) < 0.5 ? 1.0 : -1.0;
    kl = 1e-6 * (u(rng) - 0.5);
  }
  const double turn = u(rng) < 1.0 / 3.0 ? 2.0 * (u(rng) - 0.5) : 0.0;
  return characteristic_polynomial(waypoint_interval(t_iter / n, 0.3112, 4.0), n, kf, kl, turn);
}

TEST(RadiusOnly, FourTermAgreesWithAllRootsOnTenThousandConfigurations) {
  std::mt19937 rng(2024);
  int certified = 0, identical = 0;
  const int count = 10000;
  for (int i = 0; i < count; ++i) {
    const FourTermPolynomial p = random_four_term(rng);
    const double all = polynomial_spectral_radius(p);
    const RadiusOnly r = radius_only(p);
    certified += r.certified;
    identical += r.spectral_radius == all;
    if (r.certified) {
      // Certified: no root above rho (1 + slack); the all-roots maximum lies within that.
      EXPECT_LE(r.slack, tolerance(p.n) + 2.5 * kLargestRaisedSlack) << i;
      EXPECT_LE(std::abs(r.spectral_radius - all), tolerance(p.n) * all)
          << i << " n " << p.n << " c " << p.c << " K " << p.K << " all " << all << " radius-only "
          << r.spectral_radius;
    } else {
      EXPECT_EQ(r.spectral_radius, all) << i;  // the fallback is the all-roots route
    }
  }
  // The route is taken: all but the near-deadbeat cases where the special root E + K leads (and
  // the small-n ones of the companion route) are certified; and the same double as before in
  // nearly all (the candidate roots are computed by the all-roots route's own Newton).
  EXPECT_GT(certified, count * 7 / 10);
  EXPECT_GT(identical, count * 98 / 100);
}

// The four-term count on its own, against the moduli |lambda|^n of all roots: at a level below a
// root's (by 1e-6, far more than either route's rounding) it never reports "none above", and just
// above the largest it nearly always does. The levels 10 to 10^8 times below the largest put the
// circle inside the pole E of H for most configurations, where the phase of lambda - E makes no
// whole turn along the circle.
TEST(RadiusOnly, TheFourTermCountNeverMissesARootAboveTheLevel) {
  std::mt19937 rng(99);
  const double margin = 1e-6;
  int levels_below = 0, levels_above = 0, certified_above = 0;
  for (int i = 0; i < 2000; ++i) {
    const FourTermPolynomial p = random_four_term(rng);
    const PolynomialSpectrum s = polynomial_spectrum(p, false);
    std::vector<double> moduli;
    for (const Complex& r : s.roots) moduli.push_back(std::pow(std::abs(r), p.n));
    std::sort(moduli.rbegin(), moduli.rend());
    const double top = moduli[0];
    std::vector<double> below{top * (1.0 - margin), top * 0.1, top * 1e-2, top * 1e-4, top * 1e-8};
    for (size_t j = 0; j < 4 && j + 1 < moduli.size(); ++j) {  // 1 to 4 roots above
      if (moduli[j + 1] < moduli[j] * (1.0 - 4.0 * margin))
        below.push_back(std::sqrt(moduli[j] * moduli[j + 1]));
    }
    for (double level : below) {
      if (!(level > 0.0)) continue;
      EXPECT_FALSE(no_root_above(p, level)) << i << " n " << p.n << " c " << p.c << " K " << p.K << " E "
                                            << p.E << " level " << level << " largest " << top;
      ++levels_below;
    }
    ++levels_above;
    certified_above += no_root_above(p, top * (1.0 + margin));
  }
  EXPECT_GT(levels_below, 10000);
  EXPECT_GT(certified_above, levels_above * 7 / 10);
}

TEST(RadiusOnly, FourTermAtMarginalAndLargeN) {
  // k_l = 0, k_f = +-1: every root on the unit circle, rho = 1 within rounding.
  for (double kf : {1.0, -1.0}) {
    const FourTermPolynomial p =
        characteristic_polynomial(waypoint_interval(0.01, 0.3112, 4.0), 240, kf, 0.0);
    const RadiusOnly r = radius_only(p);
    EXPECT_EQ(r.spectral_radius, polynomial_spectral_radius(p));
    EXPECT_NEAR(r.spectral_radius, 1.0, 1e-12);
  }
  // n = 10^6 (dt_ILC = 2.4 us): certified, and the same as every root.
  const int n = 1000000;
  const FourTermPolynomial p =
      characteristic_polynomial(waypoint_interval(2.4 / n, 0.3112, 4.0), n, 0.8, 1.0);
  const RadiusOnly r = radius_only(p);
  EXPECT_TRUE(r.certified);
  EXPECT_NEAR(r.spectral_radius, polynomial_spectral_radius(p), tolerance(n) * r.spectral_radius);
}

// A random mismatched plant (lag, mass, height, sampled with a delay, the dcm-model measurement,
// both error signals) at small n (the all-roots route is O(n^2) per iteration); one in four
// k_f = k_l = 1 (the moduli cluster near the alternating mode under a lag), one in ten k_l ~ 0,
// k_f = 1 (rho ~ 1).
IterationModel random_mismatch(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double t_iter = n * 0.01;
  IterationModel m = constant_gain_model(n, t_iter, -0.3 + 1.6 * u(rng), -0.5 + 2.5 * u(rng));
  const int kind = std::uniform_int_distribution<int>(0, 19)(rng);
  if (kind < 5) m.kf_ss = m.kf_ds = m.kl_lateral = m.kl_sagittal = 1.0;
  if (kind == 5 || kind == 6) {
    m.kf_ss = m.kf_ds = 1.0;
    m.kl_lateral = m.kl_sagittal = 1e-3 * u(rng);
  }
  m.plant.actuation_lag = u(rng) < 0.8 ? 0.03 * u(rng) : 0.0;
  m.plant.mass_error = 0.4 * u(rng) - 0.2;
  m.plant.height_error = 0.1 * u(rng) - 0.05;
  if (u(rng) < 0.5) {
    m.plant.sample_time = 0.001;
    m.plant.delay_samples = static_cast<int>(5 * u(rng));
  }
  if (u(rng) < 0.3) m.mode = ErrorSignal::kCommanded;
  if (u(rng) < 0.15) m.plant.measurement = MeasurementKind::kDcmModel;
  if (m.plant.is_nominal()) m.plant.mass_error = 0.05;
  return m;
}

void expect_mismatch_agreement(int count, int n, unsigned seed, double certified_share) {
  std::mt19937 rng(seed);
  int certified = 0, identical = 0, skipped = 0;
  for (int i = 0; i < count; ++i) {
    const IterationModel m = random_mismatch(rng, n);
    const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
    const SplitPolynomial p =
        mismatch_polynomial(plant_block(m.plant, w, m.mode), w, m.n, m.kf_ss, m.kl_lateral);
    double all = 0.0;
    try {
      all = all_roots_spectral_radius(p);
    } catch (const NumericalError&) {
      ++skipped;  // the all-roots route's own validation failed: nothing to compare with
      continue;
    }
    const RadiusOnly r = radius_only(p);
    certified += r.certified;
    identical += r.spectral_radius == all;
    if (r.certified) {
      EXPECT_LE(std::abs(r.spectral_radius - all), tolerance(n) * all)
          << i << " n " << n << " all " << all << " radius-only " << r.spectral_radius << " lag "
          << m.plant.actuation_lag << " delay " << m.plant.delay_samples << " kf " << m.kf_ss << " kl "
          << m.kl_lateral;
    } else {
      EXPECT_EQ(r.spectral_radius, all) << i;
    }
  }
  // The same double in most cases: the all-roots route polishes the two roots of a conjugate pair
  // apart, and their moduli can differ in the last bit; this route computes one of them.
  EXPECT_LT(skipped, count / 50);
  EXPECT_GT(certified, static_cast<int>(count * certified_share));
  EXPECT_GT(identical, count * 85 / 100);
}

TEST(RadiusOnly, MismatchAgreesWithAllRootsOnTenThousandConfigurations) {
  OILC_RELEASE_ONLY("ten thousand all-roots radii");
  expect_mismatch_agreement(10000, 48, 7, 0.6);
}

TEST(RadiusOnly, MismatchAgreesWithAllRootsAtTheThesisTiming) {
  expect_mismatch_agreement(150, 240, 8, 0.85);
}

TEST(RadiusOnly, MismatchAtLargeNIsRefusedNotGuessed) {
  // n = 10^6 (dt_ILC = 2.4 us) with a 20 ms lag: the plant's poles lie within 1e-4 of lambda = 1,
  // where the monomial coefficients of P and Q cancel beyond extended precision; the count is not
  // decided and all 10^6 roots are out of reach: a NumericalError (the automatic route then goes
  // matrix-free), quickly, never a guess and never hours of Aberth sweeps.
  IterationModel m = constant_gain_model(1000000, 2.4, 1.0, 1.0);
  m.plant.actuation_lag = 0.02;
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  const SplitPolynomial p = mismatch_polynomial(plant_block(m.plant, w, m.mode), w, m.n, 1.0, 1.0);
  EXPECT_THROW(radius_only(p), NumericalError);
}

// The count itself: the roots outside a circle between two moduli (at their geometric mean, where
// the gap exceeds 1e-8 relative) against the moduli of all roots; decided in most cases, never wrong.
TEST(RadiusOnly, TheCountOfRootsOutsideACircleIsTheTrueOne) {
  std::mt19937 rng(99);
  int decided = 0, tried = 0;
  auto check = [&](const SplitRootCounter& f, std::vector<double> moduli, const std::string& what) {
    std::sort(moduli.begin(), moduli.end());
    for (int above : {0, 1, 2, 4, 9}) {
      // A level above the largest, or between the moduli j and j + 1 where they differ.
      const int j = static_cast<int>(moduli.size()) - 1 - above;
      if (j < 0 || (above > 0 && !(moduli[j + 1] > moduli[j] * (1.0 + 1e-8)))) continue;
      const double level = above == 0 ? moduli[j] * 1.001 : std::sqrt(moduli[j] * moduli[j + 1]);
      const long truth = std::count_if(moduli.begin(), moduli.end(), [&](double x) { return x > level; });
      const SplitRootCounter::Count c = f.outside(level);
      ++tried;
      if (!c.decided) continue;
      ++decided;
      EXPECT_EQ(c.outside, truth) << what << " level " << level;
    }
  };
  for (int i = 0; i < 200; ++i) {
    // lambda^n (lambda - a) - c (lambda - E): P = lambda - a, Q = -c (lambda - E), complex when turning.
    FourTermPolynomial p = random_four_term(rng);
    if (p.n > 480) continue;
    const PolynomialSpectrum s = polynomial_spectrum(p, false);
    std::vector<double> moduli;
    for (Complex r : s.roots) moduli.push_back(std::pow(std::abs(r), p.n));
    const Complex a = p.E + p.K, q0 = p.c * p.E;
    const SplitRootCounter f(p.n, {LongComplex(-a.real(), -a.imag()), LongComplex(1.0L)},
                             {LongComplex(q0.real(), q0.imag()), LongComplex(-p.c.real(), -p.c.imag())});
    check(f, moduli, "four-term " + std::to_string(i));
  }
  for (int i = 0; i < 150; ++i) {
    const IterationModel m = random_mismatch(rng, 96);
    const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
    const SplitPolynomial p =
        mismatch_polynomial(plant_block(m.plant, w, m.mode), w, m.n, m.kf_ss, m.kl_lateral);
    std::vector<double> moduli{std::pow(p.spurious, m.n)};  // 1/gamma is a root too
    for (Complex r : mismatch_polynomial_roots(p)) moduli.push_back(std::pow(std::abs(r), m.n));
    std::vector<LongComplex> P(p.P_extended.begin(), p.P_extended.end()),
        Q(p.Q_extended.begin(), p.Q_extended.end());
    check(SplitRootCounter(m.n, P, Q), moduli, "mismatch " + std::to_string(i));
  }
  EXPECT_GT(decided, tried * 9 / 10);
}

// Where only speed changes, so do the answers the commands print: spectral radii along the
// region grid's rows and a robust worst case, with the radius-only routes and without.
TEST(RadiusOnly, SpectralRadiiAndVerdictsAreThoseOfTheAllRootsRoute) {
  std::vector<IterationModel> models;
  for (int i = 0; i <= 30; ++i) {
    for (int j = 0; j <= 70; j += 7)
      models.push_back(constant_gain_model(240, 2.4, 0.05 * i, -1.0 + 0.05 * j));
  }
  IterationModel lagged = constant_gain_model(240, 2.4, 1.0, 1.0);
  lagged.plant.actuation_lag = 0.02;
  for (double kl : {0.2, 0.6, 1.0, 1.4}) {
    lagged.kl_lateral = lagged.kl_sagittal = kl;
    models.push_back(lagged);
  }
  std::vector<double> fast;
  for (const IterationModel& m : models) fast.push_back(spectral_radius_of(m));
  use_radius_only_routes(false);
  int identical = 0;
  for (size_t i = 0; i < models.size(); ++i) {
    const double all = spectral_radius_of(models[i]);
    identical += all == fast[i];
    EXPECT_NEAR(fast[i], all, 1e-12 * all) << i;
    EXPECT_EQ(fast[i] < 1.0, all < 1.0) << i;
  }
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.actuation_lag = {0.0, 0.02};
  RobustOptions o;
  o.refine_starts = 1;
  const WorstCase before = worst_case(constant_gain_model(240, 2.4, 1.0, 0.8), box, o);
  use_radius_only_routes(true);
  const WorstCase after = worst_case(constant_gain_model(240, 2.4, 1.0, 0.8), box, o);
  EXPECT_GT(identical, static_cast<int>(models.size()) * 9 / 10);
  EXPECT_NEAR(after.spectral_radius, before.spectral_radius, 1e-12 * before.spectral_radius);
  EXPECT_EQ(after.evaluations, before.evaluations);
}

}  // namespace
}  // namespace oilc

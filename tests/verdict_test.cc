// Verdicts that must not depend on the spectral route (rho = 1 exactly: "marginal"), and the
// gains file's mapping to the iteration model against models built by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "analysis/characteristic_polynomial.h"
#include "analysis/gain_check.h"
#include "analysis/lifted_model.h"
#include "analysis/spectrum.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "reports/gain_check_output.h"
#include "sweeps/boundary.h"
#include "sweeps/region.h"

namespace oilc {
namespace {

CheckOptions options_of(double margin, int max_power, SpectrumMethod method = SpectrumMethod::kAuto) {
  CheckOptions o;
  o.margin = margin;
  o.max_power = max_power;
  o.method = method;
  return o;
}

ParameterSet gains_file(const std::map<std::string, std::string>& values) {
  ParameterSet p(gain_file_parameters());
  for (const auto& [k, v] : values) p.set(k, v);
  return p;
}

// k_f = 1, k_l = 0: u_{k+n} = u_k, the learning does nothing; A = [[E^n, *], [0, I]] has the
// eigenvalue 1 n times (theory: rho = 1 exactly, powers bounded).
ParameterSet no_learning() {
  return gains_file({{"learning.kf_ss", "1"},
                     {"learning.kf_ds", "1"},
                     {"learning.kl_sagittal", "0"},
                     {"learning.kl_lateral", "0"}});
}

TEST(Marginal, NoLearningIsMarginalAndFailsByBothRoutes) {
  for (SpectrumMethod method : {SpectrumMethod::kDense, SpectrumMethod::kPolynomial}) {
    SCOPED_TRACE(method == SpectrumMethod::kDense ? "dense" : "poly");
    const GainVerdict v = check_gains(no_learning(), options_of(0.0, 50, method));
    EXPECT_LE(std::abs(v.spectrum.spectral_radius - 1.0), v.spectrum.rho_uncertainty);
    EXPECT_GT(v.spectrum.rho_uncertainty, 0.0);
    EXPECT_LT(v.spectrum.rho_uncertainty, 1e-10);  // an uncertainty, not a blanket
    EXPECT_TRUE(v.marginal);
    EXPECT_FALSE(v.pass);
    const nlohmann::json j = check_json(v);
    EXPECT_EQ(j["marginal"], true);
    EXPECT_EQ(j["pass"], false);
    std::ostringstream text;
    print_check(text, v);
    EXPECT_EQ(text.str().rfind("FAIL (marginal)", 0), 0u) << text.str();
  }
}

TEST(Marginal, KfMinusOneWithoutLearningIsMarginalToo) {
  // u_{k+n} = -u_k: eigenvalues lambda^n = -1 on the unit circle.
  IterationModel m = constant_gain_model(60, 2.4, -1.0, 0.0);
  for (SpectrumMethod method : {SpectrumMethod::kDense, SpectrumMethod::kPolynomial}) {
    EXPECT_TRUE(spectral_radius_estimate(m, method).marginal);
  }
}

TEST(Marginal, ASmallLearningGainIsDecidedTheSameWayByBothRoutes) {
  // Just inside the stable interval that starts at k_l = 0 (k_f = 1): not marginal, stable.
  for (SpectrumMethod method : {SpectrumMethod::kDense, SpectrumMethod::kPolynomial}) {
    ParameterSet p = no_learning();
    p.set("learning.kl_sagittal", "0.001");
    p.set("learning.kl_lateral", "0.001");
    const GainVerdict v = check_gains(p, options_of(0.0, 50, method));
    EXPECT_FALSE(v.marginal);
    EXPECT_TRUE(v.pass) << v.spectrum.spectral_radius;
    EXPECT_EQ(check_json(v)["marginal"], false);
  }
}

TEST(Marginal, BoundaryEndPointsAreMarginalByBothRoutes) {
  const IterationModel base = constant_gain_model(120, 2.4, 1.0, 0.0);
  const StabilityIntervals s = stability_intervals(base, FreeGain::kLearningGain, -1.0, 3.0);
  ASSERT_EQ(s.intervals.size(), 1u);
  EXPECT_NEAR(s.intervals[0].lo, 0.0, 1e-15);  // k_l(theta = 0) = 0: u_{k+n} = u_k
  for (double end : {s.intervals[0].lo, s.intervals[0].hi}) {
    IterationModel m = base;
    m.kl_lateral = m.kl_sagittal = end;
    const RadiusEstimate d = spectral_radius_estimate(m, SpectrumMethod::kDense);
    const RadiusEstimate p = spectral_radius_estimate(m, SpectrumMethod::kPolynomial);
    EXPECT_NEAR(d.rho, 1.0, 1e-9) << end;
    EXPECT_NEAR(p.rho, 1.0, 1e-9) << end;
    // Same verdict by both routes: both marginal, or both on the same side of 1.
    EXPECT_EQ(d.marginal, p.marginal) << end;
    if (!d.marginal) {
      EXPECT_EQ(d.rho < 1.0, p.rho < 1.0) << end;
    }
    if (end == s.intervals[0].lo) {
      EXPECT_TRUE(d.marginal && p.marginal);
    }
  }
  // The intervals themselves by a route that shares nothing with the polynomial.
  const StabilityIntervals dense =
      stability_intervals(base, FreeGain::kLearningGain, -1.0, 3.0, 1e-9, 200, true, SpectrumMethod::kDense);
  ASSERT_EQ(dense.intervals.size(), 1u);
  EXPECT_NEAR(dense.intervals[0].lo, 0.0, 1e-8);
  EXPECT_NEAR(dense.intervals[0].hi, s.intervals[0].hi, 1e-8);
}

TEST(Marginal, AStretchOfRhoOneIsNotStableByEitherRoute) {
  // k_l = 0, k_f free: rho = max(|k_f|, E^n), stable exactly on (-1, 1), marginal at the ends.
  const IterationModel base = constant_gain_model(40, 2.4, 0.5, 0.0);
  for (SpectrumMethod method : {SpectrumMethod::kDense, SpectrumMethod::kPolynomial}) {
    const StabilityIntervals s =
        stability_intervals(base, FreeGain::kForgettingFactor, -2.0, 2.0, 1e-9, 400, true, method);
    ASSERT_EQ(s.intervals.size(), 1u);
    EXPECT_NEAR(s.intervals[0].lo, -1.0, 1e-8);
    EXPECT_NEAR(s.intervals[0].hi, 1.0, 1e-8);
  }
}

TEST(Marginal, RegionCountsMarginalCellsApart) {
  RegionSpec spec;
  spec.base = constant_gain_model(40, 2.4, 1.0, 0.0);
  spec.kf = "0.5,1,1.5";
  spec.kl = "-0.5,0,0.5";
  spec.progress = false;
  const RegionMap map = compute_region(spec, false);
  EXPECT_EQ(map.marginal, 1);  // (k_f, k_l) = (1, 0) only
  EXPECT_EQ(map.marginal_cell[1 * 3 + 1], 1);
  long flagged = 0;
  for (char c : map.marginal_cell) flagged += c;
  EXPECT_EQ(flagged, 1);
}

TEST(Marginal, PolynomialUncertaintyCoversPerturbedRoots) {
  // Roots scaled by (1 + delta): |mu| = (1 + delta)^n, so max |mu| is off by about n delta from
  // the true rho = 1 (k_f = 1, k_l = 0). The uncertainty from those roots' backward errors must
  // cover that, and not by orders of magnitude more.
  for (int n : {60, 400}) {
    const WaypointInterval w = waypoint_interval(2.4 / n, 0.3112, 4.0);
    const FourTermPolynomial p = characteristic_polynomial(w, n, 1.0, 0.0);
    std::vector<Complex> roots = polynomial_spectrum(p).roots;
    for (double delta : {1e-12, 1e-9}) {
      std::vector<Complex> moved = roots;
      for (Complex& r : moved) r *= 1.0 + delta;
      double rho = 0.0;
      for (const Complex& r : moved) rho = std::max(rho, std::pow(std::abs(r), n));
      const double u = spectral_radius_uncertainty(p, moved);
      EXPECT_GE(u, std::abs(rho - 1.0)) << n << " " << delta;
      EXPECT_LT(u, 100.0 * std::abs(rho - 1.0)) << n << " " << delta;
    }
  }
}

TEST(GainFile, MarginOutsideZeroToOneIsRefusedByName) {
  for (double margin : {-0.01, 1.01, std::nan("")}) {
    try {
      check_gains(gains_file({}), options_of(margin, 10));
      ADD_FAILURE() << "margin " << margin << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--margin"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(check_gains(gains_file({}), options_of(1.0, 10)));
}

// ---- The gains file's mapping (gain_file_model) against models built by hand -------------

TEST(GainFile, WaypointCountIsRoundedNotTruncated) {
  // 2 (0.7 + 0.2) / 0.01 = 179.99999999999997 in binary: the count is 180.
  const IterationModel m = gain_file_model(
      gains_file({{"walking.t_ss", "0.7"}, {"walking.t_ds", "0.2"}, {"walking.dt_ilc", "0.01"}}));
  EXPECT_EQ(m.n, 180);
  EXPECT_DOUBLE_EQ(m.t_iter, 1.8);
  EXPECT_NEAR(m.ds_share, 0.2 / 0.9, 1e-15);
  const IterationModel m2 = gain_file_model(
      gains_file({{"walking.t_ss", "0.3"}, {"walking.t_ds", "0.1"}, {"walking.dt_ilc", "0.1"}}));
  EXPECT_EQ(m2.n, 8);
}

TEST(GainFile, PerAxisGainsWithTurningMatchAPlanarModelBuiltByHand) {
  const ParameterSet p = gains_file({{"walking.t_ss", "0.9"},
                                     {"walking.t_ds", "0.3"},
                                     {"walking.dt_ilc", "0.2"},
                                     {"learning.kf_ss", "0.9"},
                                     {"learning.kf_ds", "0.9"},
                                     {"learning.kl_sagittal", "0.3"},
                                     {"learning.kl_lateral", "0.7"},
                                     {"walking.turn_angle", "30"}});
  const IterationModel m = gain_file_model(p);
  PlanarLiftedSpec hand;
  hand.n = 12;
  hand.T = 0.2;
  hand.turn_angle = M_PI / 6.0;  // 30 degrees
  hand.kf = {0.9};
  hand.kl_sagittal = {0.3};
  hand.kl_lateral = {0.7};
  const Eigen::MatrixXd expected = planar_iteration_matrix(hand);
  const Eigen::MatrixXd actual = build_iteration_matrix(m);
  ASSERT_EQ(actual.rows(), expected.rows());
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-13);
  // The swapped gains give another matrix: the comparison can see a swap.
  std::swap(hand.kl_sagittal, hand.kl_lateral);
  EXPECT_GT((actual - planar_iteration_matrix(hand)).cwiseAbs().maxCoeff(), 1e-3);
  // And the spectra: by hand against the file's check.
  const GainVerdict v = check_gains(p, options_of(0.0, 50));
  std::swap(hand.kl_sagittal, hand.kl_lateral);
  EXPECT_NEAR(v.spectrum.spectral_radius, spectral_radius(dense_eigenvalues(planar_iteration_matrix(hand))),
              1e-12);
}

TEST(GainFile, RuleFlagIsTheRuleForEveryPairOfGains) {
  struct Case {
    const char *kf_ss, *kf_ds, *kl_s, *kl_l;
    bool rule;
  };
  // |k_f - k_l| < 1 for all four pairs, checked by hand.
  for (const Case& c : {Case{"1", "1", "0.5", "0.5", true}, Case{"1", "1", "0.5", "2.1", false},
                        Case{"0.2", "1", "1.1", "0.5", true}, Case{"0.2", "1", "1.3", "0.5", false},
                        Case{"1", "-0.1", "0.5", "0.5", true}, Case{"1", "-0.6", "0.5", "0.5", false},
                        Case{"1", "1", "0", "0.5", false}}) {
    const GainVerdict v = check_gains(gains_file({{"learning.kf_ss", c.kf_ss},
                                                  {"learning.kf_ds", c.kf_ds},
                                                  {"learning.kl_sagittal", c.kl_s},
                                                  {"learning.kl_lateral", c.kl_l}}),
                                      options_of(0.0, 10));
    EXPECT_EQ(v.rule_says_stable, c.rule) << c.kf_ss << " " << c.kf_ds << " " << c.kl_s << " " << c.kl_l;
  }
}

TEST(GainFile, EveryKeyReachesTheModel) {
  const IterationModel m = gain_file_model(gains_file({{"walking.t_ss", "1.0"},
                                                       {"walking.t_ds", "0.25"},
                                                       {"walking.dt_ilc", "0.05"},
                                                       {"model.b", "0.4"},
                                                       {"model.kxi", "3.5"},
                                                       {"learning.kf_ss", "0.95"},
                                                       {"learning.kf_ds", "0.85"},
                                                       {"learning.kl_sagittal", "0.6"},
                                                       {"learning.kl_lateral", "0.4"},
                                                       {"learning.mode", "commanded"},
                                                       {"walking.turn_angle", "-45"}}));
  EXPECT_EQ(m.n, 50);
  EXPECT_DOUBLE_EQ(m.t_iter, 2.5);
  EXPECT_DOUBLE_EQ(m.ds_share, 0.2);
  EXPECT_EQ(m.b, 0.4);
  EXPECT_EQ(m.kxi, 3.5);
  EXPECT_EQ(m.kf_ss, 0.95);
  EXPECT_EQ(m.kf_ds, 0.85);
  EXPECT_EQ(m.kl_sagittal, 0.6);
  EXPECT_EQ(m.kl_lateral, 0.4);
  EXPECT_EQ(m.mode, ErrorSignal::kCommanded);
  EXPECT_NEAR(m.turn_angle, -M_PI / 4.0, 1e-15);
}

}  // namespace
}  // namespace oilc

#include "reports/claims.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/fixed_point.h"
#include "analysis/spectrum_routes.h"
#include "model/defaults.h"
#include "reports/prelearn_report.h"
#include "reports/robustness_report.h"
#include "reports/scenarios.h"
#include "reports/simulation_output.h"
#include "sweeps/boundary.h"

namespace oilc {
namespace {

using Test = Condition::Test;

std::string fmt(const char* f, double a) {
  char b[128];
  std::snprintf(b, sizeof b, f, std::abs(a) < 1e-12 ? 0.0 : a);  // ends found at 0 print as 0
  return b;
}

// The tolerances the verdicts use, each named once.
// A figure shows a value as "at" another when they differ by less than this (a thousandth of
// the unit circle's radius would be a line width on the thesis's plots).
constexpr double kOnThePlot = 1e-3;
// "Approximately": true to within a few percent of the unit circle's radius.
constexpr double kFewPercent = 5e-2;
// A crossing or an end of a stable interval read off a plot (Figure 3.6, Section 4.1.1): agrees
// to this in the gain.
constexpr double kCrossingTolerance = 1e-4;
// "Exactly" for numbers the routes compute to rounding or to the boundary search's 1e-9 ends.
constexpr double kExactEnds = 1e-6;
constexpr double kExactSpectrum = 1e-9;

double rho(int n, double t_iter, double kf, double kl) {
  return spectral_radius_of(constant_gain_model(n, t_iter, kf, kl));
}

GainInterval stable_kl(const IterationModel& m, double lo = -3.0, double hi = 4.0, int scan = 0) {
  const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, lo, hi, 1e-9, scan);
  return s.intervals.empty() ? GainInterval{} : s.intervals.front();
}

const double kGains[] = {0.1, 0.5, 1.0};

// Largest T_iter on the thesis grid (0.01 s steps up to 2.4 s) where (k_f, k_l) is unstable.
double last_unstable_t(int n, double kf, double kl) {
  double last = 0.0;
  for (int i = 1; i <= 240; ++i) {
    if (rho(n, 0.01 * i, kf, kl) >= 1.0) last = 0.01 * i;
  }
  return last;
}

// "Converged by T_iter = 1.2 s": holds when the deviation `key` (>= 0) is invisible on the plot,
// approximately when it is a few percent, and the stability condition `stable` holds throughout.
Criterion converged_by(const std::string& key, const std::vector<Condition>& stable = {}) {
  std::vector<Condition> exact = stable, near = stable;
  exact.push_back({key, Test::kBelow, kOnThePlot});
  near.push_back({key, Test::kBelow, kFewPercent});
  return {{{"holds", exact}, {"approximately", near}}, "fails"};
}

Claim eigen_limit() {  // (3.37), (3.38)
  double worst = 0.0, zero = 0.0;
  for (int n : {1, 2, 240}) {
    IterationModel m = constant_gain_model(n, 12.0, 0.9, 0.4);
    SpectrumOptions o;
    o.norms = false;
    const SpectrumReport r = analyse_spectrum(m, o);
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(r.eigenvalues[i] - 0.5));
    zero = std::max(zero, std::abs(r.eigenvalues[n]));
  }
  const double at24 = rho(240, 2.4, 0.9, 0.4) - 0.5;
  return judged_claim("eigen-limit", "(3.37), (3.38)",
                      "when e^{-k_xi T_iter} -> 0, n eigenvalues go to k_f - k_l and one to 0",
                      "T_iter = 12 s, k_f - k_l = 0.5, n = 1, 2, 240: max |lambda_i - 0.5| = " +
                          fmt("%.1e", worst) + ", smallest |lambda| = " + fmt("%.1e", zero) +
                          "; at T_iter = 2.4 s (n = 240) rho - 0.5 = " + fmt("%.1e", at24),
                      {{"max_deviation", "max |lambda_i - (k_f - k_l)| at T_iter = 12 s", worst},
                       {"smallest_modulus", "the smallest |lambda| at T_iter = 12 s", zero},
                       {"rho_minus_limit_2.4", "rho - (k_f - k_l) at T_iter = 2.4 s, n = 240", at24}},
                      {{{"holds",
                         {{"max_deviation", Test::kBelow, kExactSpectrum},
                          {"smallest_modulus", Test::kBelow, kExactSpectrum}}}},
                       "fails"},
                      "oilc eig --waypoints 240 --t-iter 12 --kf 0.9 --kl 0.4");
}

Claim fig34_i() {  // Figure 3.4 (i)
  double kf1 = 0.0;
  for (double kl : kGains) kf1 = std::max(kf1, last_unstable_t(1, 1.0, kl));
  double other = 0.0, other_kf = 0.0, other_kl = 0.0;  // the other grid point unstable longest
  for (double kf : kGains) {
    for (double kl : kGains) {
      const double t = kf == 1.0 ? 0.0 : last_unstable_t(1, kf, kl);
      if (t > other) {
        other = t;
        other_kf = kf;
        other_kl = kl;
      }
    }
  }
  const std::string measured =
      "k_f = 1 is unstable up to T = " + fmt("%.2f", kf1) + " s" +
      (other > 0.0 ? ", but k_f = " + fmt("%g", other_kf) + ", k_l = " + fmt("%g", other_kl) +
                         " is unstable too, up to T = " + fmt("%.2f", other) +
                         " s (rho(T = 0.02 s) = " + fmt("%.4f", rho(1, 0.02, other_kf, other_kl)) + ")"
                   : std::string(", every other (k_f, k_l) of the grid is stable for T = 0.01 ... 2.4 s"));
  return judged_claim(
      "fig3.4-i", "Section 3.2.1, Figure 3.4 (i)",
      "one |lambda| > 1 for k_f = 1 and T < 0.2 s; otherwise (k_f, k_l in {0.1, 0.5, 1}) all |lambda| < 1",
      measured,
      {{"last_unstable_t_kf1", "the largest unstable T for k_f = 1 [s]", kf1},
       {"last_unstable_t_other", "the largest unstable T of any other (k_f, k_l) [s] (0: none)", other}},
      {{{"holds",
         {{"last_unstable_t_kf1", Test::kAbove, 0.0},
          {"last_unstable_t_kf1", Test::kBelow, 0.2},
          {"last_unstable_t_other", Test::kAtMost, 0.0}}}},
       "fails"},
      "oilc eig --waypoints 1 --t-iter 0.02 --kf " + fmt("%g", other > 0.0 ? other_kf : 1.0) + " --kl " +
          fmt("%g", other > 0.0 ? other_kl : 1.0));
}

Claim fig34_ii() {  // Figure 3.4 (ii)
  double worst12 = 0.0, worst24 = 0.0;
  for (double kf : kGains) {
    for (double kl : kGains) {
      worst12 = std::max(worst12, std::abs(rho(1, 1.2, kf, kl) - std::abs(kf - kl)));
      worst24 = std::max(worst24, std::abs(rho(1, 2.4, kf, kl) - std::abs(kf - kl)));
    }
  }
  return judged_claim(
      "fig3.4-ii", "Section 3.2.1, Figure 3.4 (ii)",
      "both |lambda| have converged (to |k_f - k_l| and 0) for T >= 1.2 s",
      "max |rho - |k_f - k_l|| over the 3 x 3 grid: " + fmt("%.1e", worst12) + " at T = 1.2 s, " +
          fmt("%.1e", worst24) + " at T = 2.4 s",
      {{"deviation_1.2", "max |rho - |k_f - k_l|| at T = 1.2 s", worst12},
       {"deviation_2.4", "max |rho - |k_f - k_l|| at T = 2.4 s", worst24}},
      converged_by("deviation_1.2"),
      "oilc sweep --waypoints 1 --t-iter 1.2 --kf 0.1,0.5,1 --kl 0.1,0.5,1 --output fig34.csv");
}

Claim fig34_iii() {  // Figure 3.4 (iii) and the conclusion of 3.2.1
  double worst = 0.0;
  for (double kf : kGains) {
    for (double kl : kGains) {
      for (int i = 20; i < 120; ++i) worst = std::max(worst, rho(1, 0.01 * i, kf, kl));
    }
  }
  bool contains = true;
  for (double t : {0.25, 0.3, 0.6, 1.2, 2.4}) {
    for (double kf : {0.1, 0.5, 1.0}) {
      const GainInterval iv = stable_kl(constant_gain_model(1, t, kf, 0.0));
      contains = contains && iv.lo <= kf - 1.0 + 1e-9 && iv.hi >= kf + 1.0 - 1e-9;
    }
  }
  return judged_claim(
      "fig3.4-iii", "Section 3.2.1, Figure 3.4 (iii) and conclusion",
      "for 0.2 s <= T < 1.2 s all |lambda| < 1 when |k_f - k_l| < 1; one waypoint is stable for T > 0.2 s "
      "and |k_f - k_l| < 1",
      "max rho on the 3 x 3 grid for 0.2 <= T < 1.2 s: " + fmt("%.4f", worst) +
          std::string("; for T = 0.25 ... 2.4 s and k_f = 0.1, 0.5, 1 the true k_l interval ") +
          (contains ? "contains" : "does not contain") + " the rule's (k_f - 1, k_f + 1)",
      {{"max_rho", "max rho on the grid for 0.2 <= T < 1.2 s", worst},
       {"contains_rule", "the true k_l interval contains the rule's in every case", contains ? 1.0 : 0.0}},
      {{{"holds", {{"max_rho", Test::kBelow, 1.0}, {"contains_rule", Test::kYes, 0.0}}}}, "fails"},
      "oilc boundary --waypoints 1 --t-iter 0.3 --kf 1");
}

Claim fig35() {  // Figure 3.5
  double worst = 0.0, dev12 = 0.0;
  for (double kf : kGains) {
    for (double kl : kGains) {
      for (int i = 21; i <= 240; ++i) worst = std::max(worst, rho(2, 0.01 * i, kf, kl));
      dev12 = std::max(dev12, std::abs(rho(2, 1.2, kf, kl) - std::abs(kf - kl)));
    }
  }
  return judged_claim(
      "fig3.5", "Section 3.2.2, Figure 3.5",
      "two waypoints: for T_iter > 0.2 s all three |lambda| < 1 when |k_f - k_l| < 1; converged for T_iter "
      ">= 1.2 s",
      "max rho for T_iter in (0.2, 2.4] s on the 3 x 3 grid: " + fmt("%.4f", worst) +
          "; k_f = 1 is unstable up to T_iter = " + fmt("%.2f", last_unstable_t(2, 1.0, 0.5)) +
          " s; max |rho - |k_f - k_l|| at T_iter = 1.2 s: " + fmt("%.1e", dev12),
      {{"max_rho", "max rho for T_iter in (0.2, 2.4] s", worst},
       {"deviation_1.2", "max |rho - |k_f - k_l|| at T_iter = 1.2 s", dev12}},
      converged_by("deviation_1.2", {{"max_rho", Test::kBelow, 1.0}}),
      "oilc sweep --waypoints 2 --t 0.01:1.2:0.01 --kf 0.1,0.5,1 --kl 0.1,0.5,1 --eigenvalues --output "
      "fig35.csv");
}

Claim fig36() {  // Figure 3.6
  const GainInterval two = stable_kl(constant_gain_model(2, 2.4, 1.0, 0.0));
  return judged_claim(
      "fig3.6", "Section 3.2.2, Figure 3.6",
      "k_f = 1, T_iter = 2.4 s: the maximum-eigenvalue locus crosses the unit circle at k_l = 0 and k_l = 2",
      "two waypoints: crossings at k_l = " + fmt("%.2g", two.lo) + " and " + fmt("%.7f", two.hi),
      {{"lower_crossing", "the lower crossing k_l", two.lo},
       {"upper_crossing", "the upper crossing k_l", two.hi}},
      {{{"holds",
         {{"lower_crossing", Test::kMagnitudeBelow, kCrossingTolerance, 0.0},
          {"upper_crossing", Test::kMagnitudeBelow, kCrossingTolerance, 2.0}}}},
       "fails"},
      "oilc locus --waypoints 2 --t-iter 2.4 --kf 1 --from -1.2 --to 2.2");
}

Claim fig37() {  // Figure 3.7
  double worst = 0.0;
  for (int i = 21; i <= 240; ++i) worst = std::max(worst, rho(240, 0.01 * i, 0.8, 1.0));
  const double at12 = rho(240, 1.2, 0.8, 1.0), at24 = rho(240, 2.4, 0.8, 1.0);
  return judged_claim(
      "fig3.7", "Section 3.2.3, Figure 3.7",
      "240 waypoints, k_f = 0.8, k_l = 1: all |lambda| < 1 for T_iter > 0.2 s; they converge to |k_f - k_l| "
      "= 0.2 for T_iter >= 1.2 s",
      "max rho for T_iter > 0.2 s: " + fmt("%.4f", worst) + "; rho = " + fmt("%.4f", at12) +
          " at T_iter = 1.2 s, " + fmt("%.5f", at24) + " at 2.4 s",
      {{"max_rho", "max rho for T_iter in (0.2, 2.4] s", worst},
       {"deviation_1.2", "|rho - |k_f - k_l|| at T_iter = 1.2 s", std::abs(at12 - 0.2)},
       {"deviation_2.4", "|rho - |k_f - k_l|| at T_iter = 2.4 s", std::abs(at24 - 0.2)}},
      converged_by("deviation_1.2", {{"max_rho", Test::kBelow, 1.0}}),
      "oilc sweep --waypoints 240 --t-iter 0.01:2.4:0.01 --kf 0.8 --kl 1 --eigenvalues --output fig37.csv");
}

Claim fig38() {  // Figure 3.8
  const GainInterval many = stable_kl(constant_gain_model(240, 2.4, 1.0, 0.0)),
                     two = stable_kl(constant_gain_model(2, 2.4, 1.0, 0.0));
  return judged_claim("fig3.8", "Section 3.2.3, Figure 3.8",
                      "the 240-waypoint locus is exactly that of two waypoints (Figure 3.6)",
                      "the 240-waypoint locus leaves the unit circle at k_l = " + fmt("%.5f", many.hi) +
                          ", two waypoints at " + fmt("%.7f", two.hi) + ": k_l in (" + fmt("%.5f", many.hi) +
                          ", 2) is stable for n = 2 only",
                      {{"upper_crossing_240", "the upper crossing k_l of 240 waypoints", many.hi},
                       {"upper_crossing_2", "the upper crossing k_l of two waypoints", two.hi},
                       {"crossing_difference",
                        "the difference of the upper crossings (2 minus 240 waypoints)", two.hi - many.hi}},
                      {{{"holds", {{"crossing_difference", Test::kMagnitudeBelow, kExactEnds}}}}, "fails"},
                      "oilc locus --waypoints 240 --t-iter 2.4 --kf 1 --from -1.2 --to 2.2");
}

Claim rule_any_n() {  // Section 3.2.3: the rule for any n
  std::ostringstream m;
  double worst_accept = 0.0;
  for (int n : {1, 2, 240}) {
    for (double t : {1.2, 1.8, 2.4}) {
      double accept = 0.0;             // widest k_l stretch the rule accepts that is unstable
      for (int i = 1; i <= 20; ++i) {  // the thesis's 0 < k_f <= 1
        const double kf = 0.05 * i;
        const GainInterval iv = stable_kl(constant_gain_model(n, t, kf, 0.0));
        accept = std::max({accept, std::max(0.0, iv.lo - (kf - 1.0)), std::max(0.0, (kf + 1.0) - iv.hi)});
      }
      if (n == 240 || t == 1.2)
        m << "n = " << n << ", T_iter = " << t << " s: " << fmt("%.4f", accept) << "; ";
      worst_accept = std::max(worst_accept, accept);
    }
  }
  const double kl_end = stable_kl(constant_gain_model(240, 1.2, 1.0, 0.0)).hi;
  return judged_claim(
      "rule-any-n", "Sections 3.2.3 and 6",
      "|k_f - k_l| < 1 is the only stability condition for T_iter >= 1.2 s, whatever the number of waypoints",
      "widest unstable k_l stretch inside the rule (0 < k_f <= 1): " + m.str() +
          "e.g. n = 240, T_iter = 1.2 s, k_f = 1 is unstable from k_l = " + fmt("%.4f", kl_end),
      {{"widest_unstable_stretch",
        "the widest unstable k_l stretch the rule accepts (n = 1, 2, 240; T_iter = 1.2, 1.8, 2.4 s)",
        worst_accept},
       {"upper_end_240_1.2", "the upper stable end of k_l for n = 240, T_iter = 1.2 s, k_f = 1", kl_end}},
      {{{"holds", {{"widest_unstable_stretch", Test::kAtMost, kExactEnds}}}}, "fails"},
      "oilc region --waypoints 240 --t-iter 1.2");
}

Claim rotation() {  // R_Delta
  auto planar_rho = [](double T, double turn) {
    IterationModel m = constant_gain_model(1, T, 1.0, 0.5);
    m.planar = true;
    m.turn_angle = turn;
    return spectral_radius_of(m);
  };
  const double turn = 10.0 * M_PI / 180.0;
  const double d_short = planar_rho(0.1, turn) - planar_rho(0.1, 0.0);
  const double d_long = planar_rho(2.4, turn) - planar_rho(2.4, 0.0);
  return judged_claim(
      "rotation", "Section 3.2.1, (3.40)", "|lambda(R_Delta)| = 1, so turning does not affect the stability",
      "10 deg per iteration, one waypoint, k_f = 1, k_l = 0.5: rho changes by " + fmt("%+.4f", d_short) +
          " at T_iter = 0.1 s and by " + fmt("%+.1e", d_long) + " at 2.4 s",
      {{"change_0.1", "the change of rho by the turn at T_iter = 0.1 s", d_short},
       {"change_2.4", "the change of rho by the turn at T_iter = 2.4 s", d_long}},
      {{{"holds",
         {{"change_0.1", Test::kMagnitudeBelow, kExactSpectrum},
          {"change_2.4", Test::kMagnitudeBelow, kExactSpectrum}}},
        {"approximately", {{"change_2.4", Test::kMagnitudeBelow, kExactSpectrum}}}},
       "fails"},
      "oilc eig --waypoints 1 --t-iter 0.1 --kf 1 --kl 0.5 --turn-angle 10");
}

Claim modes() {  // (3.44), (3.62)
  LiftedSpec s = lifted_spec(constant_gain_model(240, 2.4, 0.8, 1.2));
  s.mode = ErrorSignal::kMeasured;
  const Eigen::MatrixXd a = iteration_matrix(s);
  s.mode = ErrorSignal::kCommanded;
  const double diff = (a - iteration_matrix(s)).cwiseAbs().maxCoeff();
  return judged_claim(
      "modes", "(3.44), (3.62)", "measurement- and commanded-error learning have the same homogeneous matrix",
      "n = 240: max |A_measured - A_commanded| = " + fmt("%.1e", diff),
      {{"max_difference", "max |A_measured - A_commanded|", diff}},
      {{{"holds", {{"max_difference", Test::kAtMost, 0.0}}}}, "fails"}, "oilc eig --mode commanded");
}

Claim fixed_point_forms() {  // (3.72)/(3.73) closed forms
  namespace d = defaults;
  double worst = 0.0;
  const double dist = disturbance_of_force(d::kLateralForce, d::kTimeConstant, d::kMass);
  for (double t : {0.3, 1.2, 2.4}) {
    for (auto [kf, kl] : {std::pair{0.8, 1.0}, {0.5, 0.3}, {0.95, 1.5}}) {
      for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
        LiftedSpec s = lifted_spec(constant_gain_model(1, t, kf, kl));
        s.mode = mode;
        const VrpOffsets cf = closed_form_fixed_point(t, d::kTimeConstant, d::kDcmGain, kf, kl, mode, dist);
        const VrpOffsets lp = lifted_fixed_point(s, dist).per_waypoint[0];
        worst = std::max({worst, std::abs(cf.measured - lp.measured), std::abs(cf.commanded - lp.commanded)});
      }
    }
  }
  return judged_claim(
      "fixed-point-forms", "(3.65)-(3.73)",
      "the converged v_m (3.72) and v_c (3.73) of one waypoint walking in place",
      "with the undefined rho-with-tail read as e of (3.71): max |closed form - (I - A)^{-1} c| = " +
          fmt("%.1e", worst) + " m over 18 cases",
      {{"max_difference", "max |closed form - (I - A)^{-1} c| [m]", worst}},
      {{{"holds", {{"max_difference", Test::kBelow, 1e-10}}}}, "fails"},
      "oilc fixed-point --waypoints 1 --kf 0.8 --kl 1");
}

Claim kf_one() {  // k_f = 1 drives v_m or v_c to v_d
  namespace d = defaults;
  const double dist = disturbance_of_force(d::kLateralForce, d::kTimeConstant, d::kMass);
  double worst = 0.0;
  for (double kl : {0.3, 1.0, 1.6}) {
    for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
      LiftedSpec s = lifted_spec(constant_gain_model(240, 2.4, 1.0, kl));
      s.mode = mode;
      for (const VrpOffsets& o : sparse_periodic_fixed_point(s, dist).per_waypoint) {
        worst = std::max(worst, std::abs(mode == ErrorSignal::kMeasured ? o.measured : o.commanded));
      }
    }
  }
  SimulationConfig c = pushed_walk(6);
  const double sim = mean_of_last_iterations(simulate(c), 3);
  c.ilc_enabled = false;
  const double none = mean_of_last_iterations(simulate(c), 3);
  return judged_claim("kf-one", "Section 3.3, after (3.72) and (3.73)",
                      "with k_f = 1, v_m -> v_d (measured mode) and v_c -> v_d (commanded mode)",
                      "n = 240, 30 N push: largest converged offset " + fmt("%.1e", worst) +
                          " m at any waypoint; walking simulation: e_m " + fmt("%.2f", 1e3 * none) +
                          " mm without learning, " + fmt("%.3f", 1e3 * sim) + " mm with it",
                      {{"max_offset", "the largest converged offset at any waypoint [m]", worst},
                       {"e_m_without_learning", "the simulated e_m without learning [m]", none},
                       {"e_m_with_learning", "the simulated e_m with learning [m]", sim}},
                      {{{"holds", {{"max_offset", Test::kBelow, 1e-12}}}}, "fails"},
                      "oilc fixed-point --waypoints 240 --kf 1 --kl 1");
}

Claim kl_below_15() {  // Section 4.1.1: 0 < k_l < 1.5 with 0.5 <= k_f <= 1
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 0.0);
  m.kf_ds = 0.5;
  const GainInterval iv = stable_kl(m, -0.5, 2.5, 30);
  const std::vector<Condition> lower = {{"lower_end", Test::kMagnitudeBelow, kCrossingTolerance, 0.0}};
  std::vector<Condition> exact = lower, near = lower;
  exact.push_back({"upper_end", Test::kMagnitudeBelow, kCrossingTolerance, 1.5});
  near.push_back({"upper_end", Test::kMagnitudeBelow, 1e-2, 1.5});
  return judged_claim(
      "kl-below-1.5", "Section 4.1.1",
      "with k_f = 1 in SS and 0.5 in DS the framework converges for 0 < k_l < 1.5",
      "n = 240, T_iter = 2.4 s: rho < 1 for k_l in (" + fmt("%.1g", iv.lo) + ", " + fmt("%.5f", iv.hi) + ")",
      {{"lower_end", "the lower stable end of k_l", iv.lo},
       {"upper_end", "the upper stable end of k_l", iv.hi}},
      {{{"holds", exact}, {"approximately", near}}, "fails"}, "oilc boundary --kf 1 --kf-ds 0.5");
}

Claim fig45() {  // Figure 4.5: learning speed vs k_l
  std::ostringstream m;
  std::vector<double> finals;
  for (double kl : kFig45LearningGains) {
    const SimulationResult r = simulate(fig4_5_walk(kl));
    int reach = -1;
    for (const auto& e : r.iterations) {
      if (reach < 0 && e.e_m < 0.3 * r.iterations[0].e_m) reach = e.index;
    }
    finals.push_back(mean_of_last_iterations(r, 4));
    m << "k_l = " << kl << ": " << reach << " it., " << fmt("%.2f", 1e3 * finals.back()) << " mm; ";
  }
  IterationModel v = constant_gain_model(240, 2.4, 1.0, kFig45LearningGains.back());
  v.kf_ds = defaults::kForgettingFactorDs;
  const double rho_last = spectral_radius_of(v);
  return judged_claim(
      "fig4.5", "Section 4.1.1, Figure 4.5",
      "a higher k_l converges faster but ends with a larger average VRP error; k_l = 1.4 diverges",
      "point mass, 30 N push, k_f = 1/0.5: iterations to 30 % of the first error and final e_m: " + m.str() +
          "rho(k_l = 1.4) = " + fmt("%.4f", rho_last),
      {{"final_error_increase", "the final e_m of k_l = 1.4 minus that of k_l = 0.4 [m]",
        finals.back() - finals.front()},
       {"rho_kl_1.4", "rho of the lifted model at k_l = 1.4", rho_last}},
      {{{"holds", {{"final_error_increase", Test::kAbove, 0.0}, {"rho_kl_1.4", Test::kAtLeast, 1.0}}}},
       "not reproduced"},
      "oilc simulate --set walking.iterations=14 --set disturbance.force_lateral=30 --set learning.kf_ds=0.5 "
      "--set "
      "learning.kl_lateral=1.4 "
      "--set learning.kl_sagittal=1.4");
}

Claim fig44() {  // Figure 4.4: constant vs varying k_f under non-repetitive touchdowns
  SimulationConfig c = fig4_4_walk();
  const double constant = mean_of_last_iterations(simulate(c), 8);
  c.gains.kf_double_support = defaults::kForgettingFactorDs;
  const double varying = mean_of_last_iterations(simulate(c), 8);
  return judged_claim(
      "fig4.4", "Section 4.1.1, Figures 4.3, 4.4",
      "with a constant k_f = 1 the non-repetitive DS discontinuities make the error grow again; k_f = 0.5 in "
      "DS suppresses it",
      "point mass, 30 N push, random touchdown impulses (2 N s): mean e_m of iterations 12-19 " +
          fmt("%.2f", 1e3 * constant) + " mm (constant) vs " + fmt("%.2f", 1e3 * varying) + " mm (varying)",
      {{"e_m_constant", "the mean e_m of iterations 12-19 with constant k_f [m]", constant},
       {"e_m_varying", "the mean e_m of iterations 12-19 with k_f = 0.5 in DS [m]", varying},
       {"varying_minus_constant", "the mean e_m with varying minus that with constant k_f [m]",
        varying - constant}},
      {{{"holds", {{"varying_minus_constant", Test::kBelow, 0.0}}}}, "not reproduced"},
      "oilc simulate --set walking.iterations=20 --set disturbance.force_lateral=30 --set "
      "disturbance.touchdown_impulse_std=2 "
      "--set learning.kf_ds=0.5");
}

Claim fig32() {  // Figure 3.2
  SimulationConfig c = pushed_walk(8);
  c.learner = LearnerKind::kPreviousIteration;
  const SimulationResult r = simulate(c);
  const double growth = r.iterations[7].e_m / r.iterations[6].e_m;
  return judged_claim(
      "fig3.2", "Section 3.1.5, Figure 3.2",
      "learning from the previous iteration lets the VRP and DCM deviation grow",
      "30 N push: e_m " + fmt("%.1f", 1e3 * r.iterations[1].e_m) + " mm in iteration 1, " +
          fmt("%.0f", 1e3 * r.iterations[7].e_m) + " mm in iteration 7 (x" + fmt("%.2f", growth) +
          " per iteration)",
      {{"growth", "e_m of iteration 7 over that of iteration 6", growth}},
      {{{"holds", {{"growth", Test::kAbove, 1.0}}}}, "fails"},
      "oilc simulate --set walking.iterations=8 --set learning.learner=previous-iteration --set "
      "disturbance.force_lateral=30");
}

Claim dcm_model() {  // Section 4.2.1: DCM-model measurement
  SimulationConfig c = pushed_walk(12);
  c.measurement.kind = MeasurementKind::kDcmModel;
  c.measurement.lowpass_cutoff = 2.0;
  c.gains.kf_double_support = 0.5;
  c.gains.kl_lateral = 0.5;
  c.dt_ilc = 0.1;
  const SimulationResult r = simulate(c);
  const double early = r.iterations[2].e_true, late = r.iterations.back().e_true;
  return judged_claim(
      "dcm-model", "Sections 4.2.1 and 5",
      "learning from a VRP computed with the DCM model from strongly filtered signals diverges",
      "point mass, 2 Hz filters, k_l,la = 0.5, dt_ILC = 0.1 s: true e_m " + fmt("%.1f", 1e3 * early) +
          " mm in iteration 2, " + fmt("%.1f", 1e3 * late) + " mm in iteration 11",
      {{"growth", "the true e_m of iteration 11 over that of iteration 2", late / early}},
      {{{"holds", {{"growth", Test::kAbove, 1.0}}}}, "not reproduced"},
      "oilc simulate --set walking.iterations=12 --set disturbance.force_lateral=30 --set "
      "measurement=dcm-model "
      "--set measurement.lowpass_cutoff=2 --set walking.dt_ilc=0.1 --set learning.kf_ds=0.5 --set "
      "learning.kl_lateral=0.5");
}

}  // namespace

const std::vector<ClaimEntry>& claims_table() {
  static const std::vector<ClaimEntry> table = {
      {"eigen-limit", eigen_limit},
      {"fig3.4-i", fig34_i},
      {"fig3.4-ii", fig34_ii},
      {"fig3.4-iii", fig34_iii},
      {"fig3.5", fig35},
      {"fig3.6", fig36},
      {"fig3.7", fig37},
      {"fig3.8", fig38},
      {"rule-any-n", rule_any_n},
      {"rotation", rotation},
      {"modes", modes},
      {"fixed-point-forms", fixed_point_forms},
      {"kf-one", kf_one},
      {"kl-below-1.5", kl_below_15},
      {"fig4.5", fig45},
      {"fig4.4", fig44},
      {"fig3.2", fig32},
      {"dcm-model", dcm_model},
      {"prelearn-fig4.6", prelearn_claim},  // reports/prelearn_report.cc
      {"fig4.5-mismatch", fig45_mismatch_claim},
      {"fig4.4-mismatch", fig44_mismatch_claim},
      {"dcm-model-lifted", dcm_model_lifted_claim},
  };
  return table;
}

std::vector<Claim> evaluate_claims() {
  std::vector<Claim> out;
  for (const ClaimEntry& e : claims_table()) out.push_back(e.evaluate());
  return out;
}

nlohmann::json claims_json(const std::vector<Claim>& claims) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : claims) {
    nlohmann::json values = nlohmann::json::array();
    for (const Measurement& m : c.values)
      values.push_back({{"key", m.key}, {"what", m.what}, {"value", m.value}});
    j.push_back({{"id", c.id},
                 {"source", c.source},
                 {"statement", c.statement},
                 {"measured", c.measured},
                 {"values", values},
                 {"criterion", c.criterion_text},
                 {"verdict", c.verdict},
                 {"command", c.command}});
  }
  return j;
}

void print_claims_markdown(std::ostream& out, const std::vector<Claim>& claims) {
  out << "| claim | thesis | toolkit measured | criterion | verdict |\n|---|---|---|---|---|\n";
  for (const auto& c : claims) {
    out << "| " << c.statement << " | " << c.source << " | " << c.measured << " (`" << c.command << "`) | "
        << c.criterion_text << " | **" << c.verdict << "** |\n";
  }
}

void print_claims_text(std::ostream& out, const std::vector<Claim>& claims) {
  for (const auto& c : claims) {
    out << "[" << c.verdict << "] " << c.source << ": " << c.statement << "\n    measured: " << c.measured
        << "\n    criterion: " << c.criterion_text << "\n    reproduce: " << c.command << "\n";
  }
}

}  // namespace oilc

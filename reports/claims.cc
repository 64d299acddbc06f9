#include "reports/claims.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "analysis/fixed_point.h"
#include "analysis/iteration_model.h"
#include "reports/prelearn_report.h"
#include "reports/robustness_report.h"
#include "reports/scenarios.h"
#include "sweeps/boundary.h"

namespace oilc {
namespace {

std::string fmt(const char* f, double a) {
  char b[128];
  std::snprintf(b, sizeof b, f, std::abs(a) < 1e-12 ? 0.0 : a);  // ends found at 0 print as 0
  return b;
}

double rho(int n, double t_iter, double kf, double kl) { return spectral_radius_of(constant_gain_model(n, t_iter, kf, kl)); }

GainInterval stable_kl(const IterationModel& m, double lo = -3.0, double hi = 4.0, int scan = 0) {
  const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, lo, hi, 1e-9, scan);
  return s.intervals.empty() ? GainInterval{} : s.intervals.front();
}

const double kGains[] = {0.1, 0.5, 1.0};

// Largest T_iter on the thesis grid (0.01 s steps) where some (k_f, k_l) of the 3 x 3 grid is
// unstable, for one k_f (or all when kf < 0).
double last_unstable_t(int n, double kf, double kl) {
  double last = 0.0;
  for (int i = 1; i <= 240; ++i) {
    if (rho(n, 0.01 * i, kf, kl) >= 1.0) last = 0.01 * i;
  }
  return last;
}


double mean_tail(const SimulationResult& r, int k, bool true_error = false) {
  double s = 0.0;
  for (int i = static_cast<int>(r.iterations.size()) - k; i < static_cast<int>(r.iterations.size()); ++i) {
    s += true_error ? r.iterations[i].e_true : r.iterations[i].e_m;
  }
  return s / k;
}

}  // namespace

std::vector<Claim> evaluate_claims() {
  std::vector<Claim> out;

  {  // (3.37), (3.38)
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
    out.push_back({"eigen-limit", "(3.37), (3.38)",
                   "when e^{-k_xi T_iter} -> 0, n eigenvalues go to k_f - k_l and one to 0",
                   "T_iter = 12 s, k_f - k_l = 0.5, n = 1, 2, 240: max |lambda_i - 0.5| = " + fmt("%.1e", worst) +
                       ", smallest |lambda| = " + fmt("%.1e", zero) + "; at T_iter = 2.4 s (n = 240) rho - 0.5 = " +
                       fmt("%.1e", at24),
                   "holds", "oilc eig --waypoints 240 --t-iter 12 --kf 0.9 --kl 0.4"});
  }
  {  // Figure 3.4 (i)
    double kf1 = 0.0;
    for (double kl : kGains) kf1 = std::max(kf1, last_unstable_t(1, 1.0, kl));
    const double other = last_unstable_t(1, 0.5, 1.0);
    out.push_back({"fig3.4-i", "Section 3.2.1, Figure 3.4 (i)",
                   "one |lambda| > 1 for k_f = 1 and T < 0.2 s; otherwise (k_f, k_l in {0.1, 0.5, 1}) all |lambda| < 1",
                   "k_f = 1 is unstable up to T = " + fmt("%.2f", kf1) + " s, but k_f = 0.5, k_l = 1 is unstable too, up to T = " +
                       fmt("%.2f", other) + " s (rho(T = 0.02 s) = " + fmt("%.4f", rho(1, 0.02, 0.5, 1.0)) + ")",
                   "fails", "oilc eig --waypoints 1 --t-iter 0.02 --kf 0.5 --kl 1"});
  }
  {  // Figure 3.4 (ii)
    double worst12 = 0.0, worst24 = 0.0;
    for (double kf : kGains) {
      for (double kl : kGains) {
        worst12 = std::max(worst12, std::abs(rho(1, 1.2, kf, kl) - std::abs(kf - kl)));
        worst24 = std::max(worst24, std::abs(rho(1, 2.4, kf, kl) - std::abs(kf - kl)));
      }
    }
    out.push_back({"fig3.4-ii", "Section 3.2.1, Figure 3.4 (ii)",
                   "both |lambda| have converged (to |k_f - k_l| and 0) for T >= 1.2 s",
                   "max |rho - |k_f - k_l|| over the 3 x 3 grid: " + fmt("%.1e", worst12) + " at T = 1.2 s, " +
                       fmt("%.1e", worst24) + " at T = 2.4 s",
                   "approximately", "oilc sweep --waypoints 1 --t-iter 1.2 --kf 0.1,0.5,1 --kl 0.1,0.5,1 --output fig34.csv"});
  }
  {  // Figure 3.4 (iii) and the conclusion of 3.2.1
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
    out.push_back({"fig3.4-iii", "Section 3.2.1, Figure 3.4 (iii) and conclusion",
                   "for 0.2 s <= T < 1.2 s all |lambda| < 1 when |k_f - k_l| < 1; one waypoint is stable for T > 0.2 s and |k_f - k_l| < 1",
                   "max rho on the 3 x 3 grid for 0.2 <= T < 1.2 s: " + fmt("%.4f", worst) +
                       std::string("; for T = 0.25 ... 2.4 s and k_f = 0.1, 0.5, 1 the true k_l interval ") +
                       (contains ? "contains" : "does not contain") + " the rule's (k_f - 1, k_f + 1)",
                   contains && worst < 1.0 ? "holds" : "fails", "oilc boundary --waypoints 1 --t-iter 0.3 --kf 1"});
  }
  {  // Figure 3.5
    double worst = 0.0, dev12 = 0.0;
    for (double kf : kGains) {
      for (double kl : kGains) {
        for (int i = 21; i <= 240; ++i) worst = std::max(worst, rho(2, 0.01 * i, kf, kl));
        dev12 = std::max(dev12, std::abs(rho(2, 1.2, kf, kl) - std::abs(kf - kl)));
      }
    }
    out.push_back({"fig3.5", "Section 3.2.2, Figure 3.5",
                   "two waypoints: for T_iter > 0.2 s all three |lambda| < 1 when |k_f - k_l| < 1; converged for T_iter >= 1.2 s",
                   "max rho for T_iter in (0.2, 2.4] s on the 3 x 3 grid: " + fmt("%.4f", worst) + "; k_f = 1 is unstable up to T_iter = " +
                       fmt("%.2f", last_unstable_t(2, 1.0, 0.5)) + " s; max |rho - |k_f - k_l|| at T_iter = 1.2 s: " +
                       fmt("%.1e", dev12),
                   worst < 1.0 ? "holds" : "fails", "oilc sweep --waypoints 2 --t 0.01:1.2:0.01 --kf 0.1,0.5,1 --kl 0.1,0.5,1 --eigenvalues --output fig35.csv"});
  }
  {  // Figure 3.6
    const GainInterval two = stable_kl(constant_gain_model(2, 2.4, 1.0, 0.0));
    out.push_back({"fig3.6", "Section 3.2.2, Figure 3.6",
                   "k_f = 1, T_iter = 2.4 s: the maximum-eigenvalue locus crosses the unit circle at k_l = 0 and k_l = 2",
                   "two waypoints: crossings at k_l = " + fmt("%.2g", two.lo) + " and " + fmt("%.7f", two.hi),
                   std::abs(two.hi - 2.0) < 1e-4 ? "holds" : "fails",
                   "oilc locus --waypoints 2 --t-iter 2.4 --kf 1 --from -1.2 --to 2.2"});
  }
  {  // Figure 3.7
    double worst = 0.0;
    for (int i = 21; i <= 240; ++i) worst = std::max(worst, rho(240, 0.01 * i, 0.8, 1.0));
    out.push_back({"fig3.7", "Section 3.2.3, Figure 3.7",
                   "240 waypoints, k_f = 0.8, k_l = 1: all |lambda| < 1 for T_iter > 0.2 s; they converge to |k_f - k_l| = 0.2 for T_iter >= 1.2 s",
                   "max rho for T_iter > 0.2 s: " + fmt("%.4f", worst) + "; rho = " + fmt("%.4f", rho(240, 1.2, 0.8, 1.0)) +
                       " at T_iter = 1.2 s, " + fmt("%.5f", rho(240, 2.4, 0.8, 1.0)) + " at 2.4 s",
                   "approximately", "oilc sweep --waypoints 240 --t-iter 0.01:2.4:0.01 --kf 0.8 --kl 1 --eigenvalues --output fig37.csv"});
  }
  {  // Figure 3.8
    const GainInterval many = stable_kl(constant_gain_model(240, 2.4, 1.0, 0.0)), two = stable_kl(constant_gain_model(2, 2.4, 1.0, 0.0));
    out.push_back({"fig3.8", "Section 3.2.3, Figure 3.8",
                   "the 240-waypoint locus is exactly that of two waypoints (Figure 3.6)",
                   "the 240-waypoint locus leaves the unit circle at k_l = " + fmt("%.5f", many.hi) + ", two waypoints at " +
                       fmt("%.7f", two.hi) + ": k_l in (" + fmt("%.5f", many.hi) + ", 2) is stable for n = 2 only",
                   "fails", "oilc locus --waypoints 240 --t-iter 2.4 --kf 1 --from -1.2 --to 2.2"});
  }
  {  // Section 3.2.3: the rule for any n
    std::ostringstream m;
    double worst_accept = 0.0;
    for (int n : {1, 2, 240}) {
      for (double t : {1.2, 1.8, 2.4}) {
        double accept = 0.0;  // widest k_l stretch the rule accepts that is unstable
        for (int i = 1; i <= 20; ++i) {  // the thesis's 0 < k_f <= 1
          const double kf = 0.05 * i;
          const GainInterval iv = stable_kl(constant_gain_model(n, t, kf, 0.0));
          accept = std::max({accept, std::max(0.0, iv.lo - (kf - 1.0)), std::max(0.0, (kf + 1.0) - iv.hi)});
        }
        if (n == 240 || t == 1.2) m << "n = " << n << ", T_iter = " << t << " s: " << fmt("%.4f", accept) << "; ";
        worst_accept = std::max(worst_accept, accept);
      }
    }
    out.push_back({"rule-any-n", "Sections 3.2.3 and 6",
                   "|k_f - k_l| < 1 is the only stability condition for T_iter >= 1.2 s, whatever the number of waypoints",
                   "widest unstable k_l stretch inside the rule (0 < k_f <= 1): " + m.str() +
                       "e.g. n = 240, T_iter = 1.2 s, k_f = 1 is unstable from k_l = " +
                       fmt("%.4f", stable_kl(constant_gain_model(240, 1.2, 1.0, 0.0)).hi),
                   worst_accept > 1e-6 ? "fails" : "holds", "oilc region --waypoints 240 --t-iter 1.2"});
  }
  {  // R_Delta
    auto planar_rho = [](double T, double turn) {
      IterationModel m = constant_gain_model(1, T, 1.0, 0.5);
      m.planar = true;
      m.turn_angle = turn;
      return spectral_radius_of(m);
    };
    const double turn = 10.0 * M_PI / 180.0;
    const double d_short = planar_rho(0.1, turn) - planar_rho(0.1, 0.0);
    const double d_long = planar_rho(2.4, turn) - planar_rho(2.4, 0.0);
    out.push_back({"rotation", "Section 3.2.1, (3.40)",
                   "|lambda(R_Delta)| = 1, so turning does not affect the stability",
                   "10 deg per iteration, one waypoint, k_f = 1, k_l = 0.5: rho changes by " + fmt("%+.4f", d_short) +
                       " at T_iter = 0.1 s and by " + fmt("%+.1e", d_long) + " at 2.4 s",
                   "approximately", "oilc eig --waypoints 1 --t-iter 0.1 --kf 1 --kl 0.5 --turn-angle 10"});
  }
  {  // (3.44), (3.62)
    LiftedSpec s = lifted_spec(constant_gain_model(240, 2.4, 0.8, 1.2));
    s.mode = ErrorSignal::kMeasured;
    const Eigen::MatrixXd a = iteration_matrix(s);
    s.mode = ErrorSignal::kCommanded;
    const double diff = (a - iteration_matrix(s)).cwiseAbs().maxCoeff();
    out.push_back({"modes", "(3.44), (3.62)",
                   "measurement- and commanded-error learning have the same homogeneous matrix",
                   "n = 240: max |A_measured - A_commanded| = " + fmt("%.1e", diff), diff == 0.0 ? "holds" : "fails",
                   "oilc eig --mode commanded"});
  }
  {  // (3.72)/(3.73) closed forms
    double worst = 0.0;
    const double d = disturbance_of_force(30.0, 0.3112, 77.5);
    for (double t : {0.3, 1.2, 2.4}) {
      for (auto [kf, kl] : {std::pair{0.8, 1.0}, {0.5, 0.3}, {0.95, 1.5}}) {
        for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
          LiftedSpec s = lifted_spec(constant_gain_model(1, t, kf, kl));
          s.mode = mode;
          const VrpOffsets cf = closed_form_fixed_point(t, 0.3112, 4.0, kf, kl, mode, d);
          const VrpOffsets lp = lifted_fixed_point(s, d).per_waypoint[0];
          worst = std::max({worst, std::abs(cf.measured - lp.measured), std::abs(cf.commanded - lp.commanded)});
        }
      }
    }
    out.push_back({"fixed-point-forms", "(3.65)-(3.73)",
                   "the converged v_m (3.72) and v_c (3.73) of one waypoint walking in place",
                   "with the undefined rho-with-tail read as e of (3.71): max |closed form - (I - A)^{-1} c| = " +
                       fmt("%.1e", worst) + " m over 18 cases",
                   worst < 1e-10 ? "holds" : "fails", "oilc fixed-point --waypoints 1 --kf 0.8 --kl 1"});
  }
  {  // k_f = 1 drives v_m or v_c to v_d
    const double d = disturbance_of_force(30.0, 0.3112, 77.5);
    double worst = 0.0;
    for (double kl : {0.3, 1.0, 1.6}) {
      for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
        LiftedSpec s = lifted_spec(constant_gain_model(240, 2.4, 1.0, kl));
        s.mode = mode;
        for (const VrpOffsets& o : sparse_periodic_fixed_point(s, d).per_waypoint) {
          worst = std::max(worst, std::abs(mode == ErrorSignal::kMeasured ? o.measured : o.commanded));
        }
      }
    }
    SimulationConfig c = pushed_walk(6);
    const double sim = mean_tail(simulate(c), 3);
    c.ilc_enabled = false;
    const double none = mean_tail(simulate(c), 3);
    out.push_back({"kf-one", "Section 3.3, after (3.72) and (3.73)",
                   "with k_f = 1, v_m -> v_d (measured mode) and v_c -> v_d (commanded mode)",
                   "n = 240, 30 N push: largest converged offset " + fmt("%.1e", worst) +
                       " m at any waypoint; walking simulation: e_m " + fmt("%.2f", 1e3 * none) + " mm without learning, " +
                       fmt("%.3f", 1e3 * sim) + " mm with it",
                   worst < 1e-12 ? "holds" : "fails", "oilc fixed-point --waypoints 240 --kf 1 --kl 1"});
  }
  {  // Section 4.1.1: 0 < k_l < 1.5 with 0.5 <= k_f <= 1
    IterationModel m = constant_gain_model(240, 2.4, 1.0, 0.0);
    m.kf_ds = 0.5;
    const GainInterval iv = stable_kl(m, -0.5, 2.5, 30);
    out.push_back({"kl-below-1.5", "Section 4.1.1",
                   "with k_f = 1 in SS and 0.5 in DS the framework converges for 0 < k_l < 1.5",
                   "n = 240, T_iter = 2.4 s: rho < 1 for k_l in (" + fmt("%.1g", iv.lo) + ", " + fmt("%.5f", iv.hi) + ")",
                   iv.hi > 1.49 && iv.hi < 1.5 ? "holds" : "fails", "oilc boundary --kf 1 --kf-ds 0.5"});
  }
  {  // Figure 4.5: learning speed vs k_l
    std::ostringstream m;
    std::vector<double> finals, speeds;
    for (double kl : {0.4, 0.6, 0.8, 1.0, 1.2, 1.4}) {
      SimulationConfig c = pushed_walk(14);
      c.gains.kf_double_support = 0.5;
      c.gains.kl_lateral = c.gains.kl_sagittal = kl;
      const SimulationResult r = simulate(c);
      int reach = -1;
      for (const auto& e : r.iterations) {
        if (reach < 0 && e.e_m < 0.3 * r.iterations[0].e_m) reach = e.index;
      }
      finals.push_back(mean_tail(r, 4));
      speeds.push_back(reach);
      m << "k_l = " << kl << ": " << reach << " it., " << fmt("%.2f", 1e3 * finals.back()) << " mm; ";
    }
    const bool larger_final = finals.back() > finals.front();
    IterationModel v = constant_gain_model(240, 2.4, 1.0, 1.4);
    v.kf_ds = 0.5;
    out.push_back({"fig4.5", "Section 4.1.1, Figure 4.5",
                   "a higher k_l converges faster but ends with a larger average VRP error; k_l = 1.4 diverges",
                   "point mass, 30 N push, k_f = 1/0.5: iterations to 30 % of the first error and final e_m: " + m.str() +
                       "rho(k_l = 1.4) = " + fmt("%.4f", spectral_radius_of(v)),
                   larger_final ? "holds" : "not reproduced", "oilc simulate --set walk.iterations=14 --set disturbance.force_lateral=30 --set ilc.kf_ds=0.5 --set ilc.kl_lateral=1.4 --set ilc.kl_sagittal=1.4"});
  }
  {  // Figure 4.4: constant vs varying k_f under non-repetitive touchdowns
    SimulationConfig c = pushed_walk(20);
    c.disturbances.touchdown_impulse_std = 2.0;
    const double constant = mean_tail(simulate(c), 8);
    c.gains.kf_double_support = 0.5;
    const double varying = mean_tail(simulate(c), 8);
    out.push_back({"fig4.4", "Section 4.1.1, Figures 4.3, 4.4",
                   "with a constant k_f = 1 the non-repetitive DS discontinuities make the error grow again; k_f = 0.5 in DS suppresses it",
                   "point mass, 30 N push, random touchdown impulses (2 N s): mean e_m of iterations 12-19 " +
                       fmt("%.2f", 1e3 * constant) + " mm (constant) vs " + fmt("%.2f", 1e3 * varying) + " mm (varying)",
                   varying < constant ? "holds" : "not reproduced",
                   "oilc simulate --set walk.iterations=20 --set disturbance.force_lateral=30 --set disturbance.touchdown_impulse_std=2 --set ilc.kf_ds=0.5"});
  }
  {  // Figure 3.2
    SimulationConfig c = pushed_walk(8);
    c.learner = LearnerKind::kPreviousIteration;
    const SimulationResult r = simulate(c);
    const double growth = r.iterations[7].e_m / r.iterations[6].e_m;
    out.push_back({"fig3.2", "Section 3.1.5, Figure 3.2",
                   "learning from the previous iteration lets the VRP and DCM deviation grow",
                   "30 N push: e_m " + fmt("%.1f", 1e3 * r.iterations[1].e_m) + " mm in iteration 1, " +
                       fmt("%.0f", 1e3 * r.iterations[7].e_m) + " mm in iteration 7 (x" + fmt("%.2f", growth) + " per iteration)",
                   growth > 1.0 ? "holds" : "fails", "oilc simulate --set walk.iterations=8 --set ilc.learner=previous-iteration --set disturbance.force_lateral=30"});
  }
  {  // Section 4.2.1: DCM-model measurement
    SimulationConfig c = pushed_walk(12);
    c.measurement.kind = MeasurementKind::kDcmModel;
    c.measurement.lowpass_cutoff = 2.0;
    c.gains.kf_double_support = 0.5;
    c.gains.kl_lateral = 0.5;
    c.dt_ilc = 0.1;
    const SimulationResult r = simulate(c);
    out.push_back({"dcm-model", "Sections 4.2.1 and 5",
                   "learning from a VRP computed with the DCM model from strongly filtered signals diverges",
                   "point mass, 2 Hz filters, k_l,la = 0.5, dt_ILC = 0.1 s: true e_m " +
                       fmt("%.1f", 1e3 * r.iterations[2].e_true) + " mm in iteration 2, " +
                       fmt("%.1f", 1e3 * r.iterations.back().e_true) + " mm in iteration 11",
                   r.iterations.back().e_true > r.iterations[2].e_true ? "holds" : "not reproduced",
                   "oilc simulate --set walk.iterations=12 --set disturbance.force_lateral=30 --set measurement=dcm-model --set measurement.lowpass_cutoff=2 --set ilc.dt=0.1 --set ilc.kf_ds=0.5 --set ilc.kl_lateral=0.5"});
  }
  out.push_back(prelearn_claim());  // reports/prelearn_report.cc
  for (Claim& c : robustness_claims()) out.push_back(std::move(c));
  return out;
}

nlohmann::json claims_json(const std::vector<Claim>& claims) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : claims) {
    j.push_back({{"id", c.id}, {"source", c.source}, {"statement", c.statement}, {"measured", c.measured},
                 {"verdict", c.verdict}, {"command", c.command}, {"criterion", c.criterion}});
  }
  return j;
}

void print_claims_markdown(std::ostream& out, const std::vector<Claim>& claims) {
  out << "| claim | thesis | toolkit measured | verdict |\n|---|---|---|---|\n";
  for (const auto& c : claims) {
    out << "| " << c.statement << " | " << c.source << " | " << c.measured << " (`" << c.command << "`) | **"
        << c.verdict << "** |\n";
  }
}

void print_claims_text(std::ostream& out, const std::vector<Claim>& claims) {
  for (const auto& c : claims) {
    out << "[" << c.verdict << "] " << c.source << ": " << c.statement << "\n    measured: " << c.measured
        << (c.criterion.empty() ? "" : "\n    criterion: " + c.criterion) << "\n    reproduce: " << c.command << "\n";
  }
}

}  // namespace oilc

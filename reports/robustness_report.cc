#include "reports/robustness_report.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "model/choice_names.h"
#include "model/defaults.h"
#include "reports/scenarios.h"
#include "sweeps/region.h"

namespace oilc {
namespace {

constexpr double kControlPeriod = defaults::kSampleTime;  // [s] the simulator's and TORO's 1 kHz loop

std::string num(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string growth_text(double g) {
  return g == 0.0 ? std::string("converged to rounding") : "x" + num("%.4f", g) + " per iteration";
}

// The values of one error the report plots (continuous errors in continuous time; the delay in
// samples of the 1 kHz loop). Each range holds every tolerance of robust_tolerance.csv that lies
// inside the key's range (the mass: the key's whole range, -0.5 to 1; the lag to 0.15 s, past the
// largest tolerated 0.119 s; the delay to 90 samples, past the first unstable 80, every sample
// up to 10, where measured-error learning turns unstable).
std::vector<double> report_values(const std::string& error) {
  std::vector<double> v;
  auto span = [&v](double lo, double hi, int n) {
    for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / (n - 1));
  };
  if (error == "mass_error") span(-0.5, 1.0, 31);
  if (error == "height_error") span(-0.3, 0.3, 25);
  if (error == "actuation_lag") span(0.0, 0.15, 31);
  if (error == "delay_samples") {
    span(0.0, 10.0, 11);
    span(15.0, 90.0, 16);
  }
  return v;
}

IterationModel for_error(IterationModel m, const std::string& error) {
  if (error == "delay_samples") m.plant.sample_time = kControlPeriod;
  return m;
}

double rho_with(const IterationModel& m, const std::string& error, double value) {
  IterationModel x = for_error(m, error);
  x.plant = with_error(x.plant, error, value);
  return spectral_radius_of(x);
}

// Long enough that the non-normal transients of the learning have passed (with k_f = 0.5 in DS
// they last about 200 iterations: a pulse travelling through the waypoint list) before the
// windows compared below, and ending before the plan stops.
constexpr int kRateWindow = 150;  // iterations per window of the long-run rate
// The last iterations of a walk are not the learning's: the learner's look-ahead reaches the
// end of the plan and the stop phase (a converged walk changes e_m by 1e-10 m three iterations
// before its end and by 1e-6 m in the last one); the rate leaves them out.
constexpr int kEndIterations = 5;
constexpr int kLongRun = 2 * kRateWindow + 300 + kEndIterations;  // learning iterations of the long runs
constexpr const char* kGrowthWindow =
    " (from the largest |e_{i+1} - e_i| over iterations 449-599 against 299-449)";

// The long-run rate per iteration of the iteration-to-iteration change of the average error:
// > 1 when a mode grows (the learning diverges), < 1 when every mode decays, 0 when the changes
// have reached rounding level. It compares the envelopes (the largest change) of the last two
// windows of kRateWindow iterations: a stable but non-normal iteration moves its changes in
// humps that rise and fall over more than a hundred iterations (k_f = 1 / 0.5 with a 4 ms delay:
// the lifted model's offset amplification peaks at iteration 161, and a second, smaller hump
// follows near 335), so sums over a few iterations compare points on a hump, not its decay.
// Over windows longer than a hump the envelope ratio is about rho^window: the rate estimates
// the dominant |lambda| from the simulation alone.
double change_growth(const SimulationResult& r, bool true_error) {
  auto e = [&](int i) {
    const IterationErrors& it = r.iterations[static_cast<size_t>(i)];
    return true_error ? it.e_true : it.e_m;
  };
  // The last change used, e(last + 1) - e(last), before the walk's end.
  const int last = static_cast<int>(r.iterations.size()) - 2 - kEndIterations;
  if (last + 1 < 2 * kRateWindow) throw std::logic_error("change_growth: the run is too short");
  auto envelope = [&](int from, int to) {
    double m = 0.0;
    for (int i = from; i < to; ++i) m = std::max(m, std::abs(e(i + 1) - e(i)));
    return m;
  };
  const double late = envelope(last + 1 - kRateWindow, last + 1);
  const double early = envelope(last + 1 - 2 * kRateWindow, last + 1 - kRateWindow);
  // Changes at rounding level have converged: they neither grow nor shrink.
  constexpr double kConverged = 1e-12;  // [m]
  if (late < kConverged) return 0.0;
  return std::pow(late / early, 1.0 / kRateWindow);
}

}  // namespace

std::vector<std::pair<std::string, IterationModel>> thesis_gain_sets() {
  IterationModel toro = constant_gain_model(240, 2.4, 1.0, 0.5);
  toro.kl_sagittal = 1.0;
  toro.kf_ds = 0.5;
  return {{"toro", toro}, {"section-4.1", constant_gain_model(240, 2.4, 1.0, 1.0)}};
}

std::vector<std::string> write_robustness_data(const std::string& folder) {
  struct Row {
    std::string gains, error;
    ErrorSignal mode;
    double value, rho = 0.0;
  };
  std::vector<Row> rows;
  std::vector<IterationModel> models;
  for (const auto& [name, base] : thesis_gain_sets()) {
    for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
      for (const std::string& error : plant_error_names()) {
        for (double v : report_values(error)) rows.push_back({name, error, mode, v});
      }
    }
  }
  auto model_of = [](const std::string& gains, ErrorSignal mode) {
    for (auto [name, m] : thesis_gain_sets()) {
      if (name == gains) {
        m.mode = mode;
        return m;
      }
    }
    return IterationModel{};
  };
  tbb::parallel_for(size_t{0}, rows.size(), [&](size_t i) {
    rows[i].rho = rho_with(model_of(rows[i].gains, rows[i].mode), rows[i].error, rows[i].value);
  });
  write_file_atomically(folder + "/robust_sensitivity.csv", [&](std::ostream& os) {
    os << "gains,mode,error,value,spectral_radius\n";
    for (const Row& r : rows) {
      os << r.gains << ',' << error_signal_name(r.mode) << ',' << r.error << ',' << num("%.10g", r.value)
         << ',' << num("%.17g", r.rho) << '\n';
    }
  });

  struct Limit {
    std::string gains, error;
    ErrorSignal mode;
    double direction;
    Tolerance t;
  };
  std::vector<Limit> limits;
  for (const auto& [name, base] : thesis_gain_sets()) {
    for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
      for (const std::string& error : plant_error_names()) {
        const bool both = error == "mass_error" || error == "height_error";
        for (double d : both ? std::vector<double>{-1.0, 1.0} : std::vector<double>{1.0})
          limits.push_back({name, error, mode, d, {}});
      }
    }
  }
  tbb::parallel_for(size_t{0}, limits.size(), [&](size_t i) {
    Limit& l = limits[i];
    l.t = tolerance(for_error(model_of(l.gains, l.mode), l.error), l.error, l.direction, 12, 1e-3);
  });
  write_file_atomically(folder + "/robust_tolerance.csv", [&](std::ostream& os) {
    os << "gains,mode,error,direction,limit,within_range\n";
    for (const Limit& l : limits) {
      os << l.gains << ',' << error_signal_name(l.mode) << ',' << l.error << ','
         << (l.direction > 0 ? "+" : "-") << ',' << num("%.6g", l.t.limit) << ','
         << (l.t.within_range ? 1 : 0) << '\n';
    }
  });

  RegionSpec region;
  region.base = constant_gain_model(240, 2.4, 1.0, 1.0);
  // The window of the nominal maps (regions.png) on region's default grid, a step of 0.01: 151 x
  // 351 cells, each the worst case over the box: about 75 s of CPU (docs/robustness.md).
  region.kf = "0:1.5:0.01";
  region.kl = "-1:2.5:0.01";
  region.progress = false;
  UncertaintyBox box;
  box.actuation_lag = {0.0, 0.02};
  box.mass_error = {-0.1, 0.2};
  box.height_error = {-0.05, 0.05};
  region.box = box;
  write_region_csv(region, compute_region(region, false), folder + "/robust_region_2.4.csv");
  return {"robust_sensitivity.csv", "robust_tolerance.csv", "robust_region_2.4.csv"};
}

Claim fig45_mismatch_claim() {  // Figure 4.5: k_l = 1.4 diverges in the thesis's simulation
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.4);
  m.kf_ds = 0.5;
  m.plant.sample_time = kControlPeriod;  // the loop as the simulator and the robot run it
  const Tolerance t = tolerance(m, "height_error", 1.0, 40, 1e-4);
  IterationModel lower = m;
  lower.kl_lateral = lower.kl_sagittal = 1.2;
  lower.plant.height_error = t.limit;
  const double rho_lower = spectral_radius_of(lower);
  const double h = t.limit + 0.03;  // clearly past the limit
  double growth[2] = {0.0, 0.0};
  int k = 0;
  for (double kl : {1.4, 1.2}) {
    SimulationConfig c = pushed_walk(kLongRun);
    c.gains.kf_double_support = 0.5;
    c.gains.kl_lateral = c.gains.kl_sagittal = kl;
    c.model_errors.height_error = h;
    growth[k++] = change_growth(simulate(c), false);
  }
  // dz_vrp = b^2 g: the height error that scales the realised force by 1 + error / dz_vrp.
  const double dz = defaults::kTimeConstant * defaults::kTimeConstant * defaults::kGravity;
  return judged_claim(
      "fig4.5-mismatch", "Section 4.1.1, Figure 4.5 (revisited with plant errors)",
      "the framework starts to diverge for k_l = 1.4 (while smaller k_l converge)",
      "lifted model of the 1 kHz loop, k_f = 1/0.5, n = 240: k_l = 1.4 diverges once the realised force "
      "exceeds "
      "the commanded one by " +
          num("%.1f", 100.0 * t.limit / dz) + " % (CoM height error " + num("%.4f", t.limit) +
          " m, or a robot " + num("%.1f", 100.0 * (1.0 - dz / (dz + t.limit))) +
          " % lighter than its model), where k_l = 1.2 still has rho = " + num("%.3f", rho_lower) +
          "; simulated at " + num("%.3f", h) + " m: the change of e_m between iterations " +
          growth_text(growth[0]) + " (k_l = 1.4) and " + growth_text(growth[1]) + " (k_l = 1.2)" +
          kGrowthWindow,
      {{"limit_within_range", "rho(k_l = 1.4) reaches 1 inside the height-error range",
        t.within_range ? 1.0 : 0.0},
       {"height_error_limit", "the height error where rho(k_l = 1.4) reaches 1 [m]", t.limit},
       {"rho_kl_1.2_at_limit", "rho(k_l = 1.2) at that height error", rho_lower},
       {"growth_kl_1.4",
        "the long-run rate per iteration of the simulated changes past the limit, k_l = 1.4 (0: converged)",
        growth[0]},
       {"growth_kl_1.2",
        "the long-run rate per iteration of the simulated changes past the limit, k_l = 1.2 (0: converged)",
        growth[1]}},
      {{{"reproduced by a force-scale error",
         {{"limit_within_range", Condition::Test::kYes, 0.0},
          {"rho_kl_1.2_at_limit", Condition::Test::kBelow, 1.0},
          {"growth_kl_1.4", Condition::Test::kAbove, 1.0},
          {"growth_kl_1.2", Condition::Test::kBelow, 1.0}}}},
       "not reproduced"},
      "oilc eig --waypoints 240 --kf 1 --kf-ds 0.5 --kl 1.4 --sample-time 0.001 --height-error " +
          num("%.3f", h));
}

Claim fig44_mismatch_claim() {       // Figure 4.4: constant k_f drifts, varying k_f does not
  constexpr int kLargestDelay = 10;  // [control samples]
  int found = 0;
  double rho_constant = 0.0, rho_varying = 0.0;
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.0);
  m.plant.sample_time = kControlPeriod;
  for (int K = 1; K <= kLargestDelay && !found; ++K) {
    m.plant.delay_samples = K;
    IterationModel v = m;
    v.kf_ds = 0.5;
    rho_constant = spectral_radius_of(m);
    rho_varying = spectral_radius_of(v);
    if (rho_constant >= 1.0 && rho_varying < 1.0) found = K;
  }
  double growth[2] = {0.0, 0.0}, early[2] = {0.0, 0.0};
  if (found) {
    int k = 0;
    for (double kf_ds : {1.0, 0.5}) {
      SimulationConfig c = pushed_walk(kLongRun);
      c.gains.kf_double_support = kf_ds;
      c.model_errors.delay_samples = found;
      const SimulationResult r = simulate(c);
      growth[k] = change_growth(r, false);
      early[k++] = r.iterations[11].e_m / r.iterations[2].e_m;  // the thesis's horizon
    }
  }
  using T = Condition::Test;
  const std::vector<Condition> asymptotic = {{"delay_samples", T::kAtLeast, 1.0},
                                             {"growth_constant", T::kAbove, 1.0},
                                             {"growth_varying", T::kBelow, 1.0}};
  std::vector<Condition> both = asymptotic;
  both.push_back({"early_constant", T::kAbove, 1.0});
  both.push_back({"early_varying", T::kAtMost, 1.0});
  return judged_claim(
      "fig4.4-mismatch", "Section 4.1.1, Figures 4.3, 4.4 (revisited with plant errors)",
      "with a constant k_f = 1 the average error grows again from the second iteration; k_f = 0.5 in DS "
      "keeps it from drifting",
      found
          ? "lifted model of the 1 kHz loop, k_l = 1: a contact-force delay of " + std::to_string(found) +
                " ms gives rho = " + num("%.4f", rho_constant) + " with constant k_f and " +
                num("%.4f", rho_varying) + " with k_f = 0.5 in DS; simulated: e_m from iteration 2 to 11 x" +
                num("%.3f", early[0]) + " (constant) and x" + num("%.3f", early[1]) +
                " (varying); in the long run the change of e_m between iterations " + growth_text(growth[0]) +
                " (constant) and " + growth_text(growth[1]) + " (varying)" + kGrowthWindow
          : "no delay of 1-" + std::to_string(kLargestDelay) + " ms separates constant from varying k_f",
      {{"delay_samples",
        "the smallest delay (1 kHz samples) that makes constant k_f unstable and varying k_f stable (0: "
        "none)",
        static_cast<double>(found)},
       {"growth_constant",
        "the long-run rate per iteration of the simulated changes with constant k_f (0: converged)",
        growth[0]},
       {"growth_varying",
        "the long-run rate per iteration of the simulated changes with varying k_f (0: converged)",
        growth[1]},
       {"early_constant", "e_m of iteration 11 over iteration 2 with constant k_f", early[0]},
       {"early_varying", "e_m of iteration 11 over iteration 2 with varying k_f", early[1]}},
      {{{"reproduced by an actuation delay", both}, {"asymptotically only: both drift at first", asymptotic}},
       "not reproduced"},
      "oilc eig --waypoints 240 --kf 1 --kl 1 --sample-time 0.001 --delay-samples " + std::to_string(found));
}

Claim dcm_model_lifted_claim() {  // Section 4.2.1: the DCM-model measurement diverges
  IterationModel m = constant_gain_model(24, 2.4, 1.0, 0.5);  // the claim's dt_ILC = 0.1 s
  m.kl_sagittal = 1.0;
  m.kf_ds = 0.5;
  m.plant.measurement = MeasurementKind::kDcmModel;
  m.plant.lowpass_cutoff = 2.0;
  m.plant.sample_time = kControlPeriod;
  const double predicted = spectral_radius_of(m);
  // The highest cutoff at which the filters still destabilise k_f = k_l = 1 at dt_ILC = 0.01 s
  // (rho is not monotone in the cutoff: search down from 1 kHz, then bisect).
  IterationModel f = constant_gain_model(240, 2.4, 1.0, 1.0);
  f.plant.measurement = MeasurementKind::kDcmModel;
  f.plant.sample_time = kControlPeriod;
  auto unstable_at = [&](double fc) {
    f.plant.lowpass_cutoff = fc;
    return !(spectral_radius_of(f) < 1.0);
  };
  double hi = 1000.0, lo = hi;
  while (lo > 0.2 && !unstable_at(lo)) {
    hi = lo;
    lo /= 1.25;
  }
  const bool found = unstable_at(lo) && !unstable_at(hi);
  while (found && hi / lo > 1.001) {
    const double mid = std::sqrt(lo * hi);
    (unstable_at(mid) ? lo : hi) = mid;
  }
  double growth[2] = {0.0, 0.0};
  int k = 0;
  for (double fc : {0.5 * hi, 2.0 * hi}) {
    SimulationConfig c = pushed_walk(kLongRun);
    c.measurement.kind = MeasurementKind::kDcmModel;
    c.measurement.lowpass_cutoff = fc;
    c.measurement.noise_position = c.measurement.noise_velocity = 0.0;  // the filters alone
    growth[k++] = change_growth(simulate(c), true);
  }
  using T = Condition::Test;
  return judged_claim(
      "dcm-model-lifted", "Sections 4.2.1 and 5 (predicted by the lifted model)",
      "the VRP computed with the DCM model from strongly filtered signals makes the learning diverge",
      "lifted model of the 1 kHz loop with the filters: rho = " + num("%.4f", predicted) +
          " for the claim's 2 Hz filters (dt_ILC = 0.1 s, k_f = 1/0.5, k_l,la = 0.5); with k_f = k_l = 1 at "
          "dt_ILC = 0.01 s it diverges for cutoffs up to " +
          num("%.1f", hi) + " Hz; simulated without noise: the change of the true error between iterations " +
          growth_text(growth[0]) + " at " + num("%.0f", 0.5 * hi) + " Hz and " + growth_text(growth[1]) +
          " at " + num("%.0f", 2.0 * hi) + " Hz" + kGrowthWindow,
      {{"rho_2hz", "rho of the lifted model with the claim's 2 Hz filters", predicted},
       {"critical_cutoff_found", "a critical cutoff below 1 kHz was found", found ? 1.0 : 0.0},
       {"critical_cutoff", "the highest cutoff at which k_f = k_l = 1 diverges [Hz]", hi},
       {"growth_below",
        "the long-run rate per iteration of the simulated changes at half the critical cutoff (0: converged)",
        growth[0]},
       {"growth_above",
        "the long-run rate per iteration of the simulated changes at twice the critical cutoff (0: "
        "converged)",
        growth[1]}},
      {{{"holds",
         {{"rho_2hz", T::kAbove, 1.0},
          {"critical_cutoff_found", T::kYes, 0.0},
          {"growth_below", T::kAbove, 1.0},
          {"growth_above", T::kBelow, 1.0}}}},
       "not reproduced"},
      "oilc eig --waypoints 240 --kf 1 --kl 1 --measurement dcm-model --sample-time 0.001 --lowpass-cutoff " +
          num("%.0f", 0.5 * hi));
}

}  // namespace oilc

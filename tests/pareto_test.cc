// `oilc tune --objective pareto` (analysis/pareto.h): the front is the set of non-dominated
// gains (checked by brute force against every point evaluated), its numbers are those of the
// noise, spectrum and transient functions called directly and of `oilc noise`, `oilc check`,
// `oilc robust` and `oilc eig`, they do not change when dt_ILC is refined, and bad input is
// refused by its flag without a file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/noise.h"
#include "analysis/pareto.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "analysis/transient_metrics.h"
#include "io/checksum.h"
#include "model/errors.h"
#include "tests/sanitized_build.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::Outcome;
using testing_support::ScratchDir;

// (a, b) dominates (c, d): no worse in both, better in one.
bool dominates(const std::pair<double, double>& x, const std::pair<double, double>& y) {
  return x.first <= y.first && x.second <= y.second && (x.first < y.first || x.second < y.second);
}

TEST(NonDominated, KeepsExactlyThePointsNoOtherDominatesByBruteForce) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    // Values on a coarse lattice, so that ties in either objective and equal pairs occur.
    std::uniform_int_distribution<int> value(0, trial % 2 ? 6 : 1000), size(1, 60);
    std::vector<std::pair<double, double>> v(static_cast<size_t>(size(rng)));
    for (auto& p : v) p = {value(rng), value(rng)};
    if (trial % 7 == 0) v.front().first = std::numeric_limits<double>::infinity();  // a diverging gain
    const std::vector<size_t> kept = non_dominated(v);
    const std::set<size_t> on(kept.begin(), kept.end());
    EXPECT_EQ(on.size(), kept.size());
    for (size_t i = 0; i < v.size(); ++i) {
      bool dominated = false;
      for (size_t j = 0; j < v.size(); ++j) dominated = dominated || dominates(v[j], v[i]);
      const bool finite = std::isfinite(v[i].first) && std::isfinite(v[i].second);
      EXPECT_EQ(on.count(i) == 1, finite && !dominated) << "trial " << trial << " point " << i;
    }
    for (size_t k = 1; k < kept.size(); ++k) EXPECT_LE(v[kept[k - 1]], v[kept[k]]);
  }
}

// The thesis's TORO schedule (k_f = 1 in SS, 0.5 in DS, commanded-error learning), one timing.
ParetoSpec toro(double t_iter, double dt_ilc) {
  ParetoSpec s;
  IterationModel& m = s.tuning.base;
  m.kf_ss = 1.0;
  m.kf_ds = 0.5;
  m.kl_lateral = m.kl_sagittal = 0.5;
  m.mode = ErrorSignal::kCommanded;
  m.t_iter = t_iter;
  m.n = static_cast<int>(std::lround(t_iter / dt_ilc));
  s.tuning.t_iters = {t_iter};
  s.tuning.dt_ilc = dt_ilc;
  s.tuning.kl_lo = 0.05;
  s.tuning.kl_hi = 1.7;
  s.noise_sigma = 2e-3;
  s.points = 12;
  return s;
}

std::vector<std::pair<double, double>> objectives(const ParetoSpec& s, const ParetoResult& r) {
  std::vector<std::pair<double, double>> v;
  for (const ParetoPoint& p : r.points) {
    v.emplace_back(convergence_value(s, p),
                   p.stochastic_rms ? *p.stochastic_rms : std::numeric_limits<double>::infinity());
  }
  return v;
}

// Property of the result: the front is non-dominated among every point evaluated, and every
// converging point not on it is dominated by a point of the front; diverging gains never are.
void expect_a_front(const ParetoSpec& s, const ParetoResult& r) {
  const auto v = objectives(s, r);
  ASSERT_FALSE(r.front.empty());
  long off = 0;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const bool on = r.points[i].on_front;
    EXPECT_EQ(on, std::find(r.front.begin(), r.front.end(), i) != r.front.end());
    if (on) {
      EXPECT_TRUE(r.points[i].converges);
      for (size_t j = 0; j < r.points.size(); ++j) EXPECT_FALSE(dominates(v[j], v[i])) << i << " by " << j;
    } else if (r.points[i].converges && std::isfinite(v[i].first)) {
      ++off;
      bool dominated = false;
      for (size_t f : r.front) dominated = dominated || dominates(v[f], v[i]);
      EXPECT_TRUE(dominated) << "k_l " << r.points[i].kl << ", k_f in DS " << r.points[i].kf_ds;
    }
  }
  EXPECT_GT(off, 0) << "no point off the front: the property checks nothing";
  for (size_t k = 1; k < r.front.size(); ++k) {
    EXPECT_LE(v[r.front[k - 1]].first, v[r.front[k]].first);
    EXPECT_GE(v[r.front[k - 1]].second, v[r.front[k]].second);  // the trade-off: one gets worse
  }
}

TEST(ParetoFront, IsNonDominatedAndDominatesTheRestInOneAndTwoGains) {
  ParetoSpec s = toro(1.2, 0.02);  // 60 waypoints: cheap
  std::vector<std::string> stages;
  long calls = 0, last_done = 0;
  s.tuning.progress = [&](const std::string& stage, long done, long total) {
    if (stages.empty() || stages.back() != stage) {
      stages.push_back(stage);
      last_done = 0;
    }
    EXPECT_EQ(done, last_done + 1);
    EXPECT_LE(done, total);
    last_done = done;
    ++calls;
  };
  s.refine = 2;
  const ParetoResult one = pareto_front(s);
  expect_a_front(s, one);
  EXPECT_EQ(calls, static_cast<long>(one.points.size()));  // one call per point evaluated
  ASSERT_GE(stages.size(), 2u);
  EXPECT_EQ(stages[0], "grid");
  EXPECT_EQ(stages[1], "refinement 1");
  // The refinement evaluated points between the grid's, at a quarter of its spacing.
  EXPECT_GT(one.points.size(), 12u);
  EXPECT_NEAR(one.kl_spacing, (1.7 - 0.05) / 11 / 4, 1e-12);
  // Above k_l = 1.5 the DS phase diverges (|0.5 - k_l| > 1): never on the front.
  for (const ParetoPoint& p : one.points) {
    if (p.kl > 1.55) {
      EXPECT_FALSE(p.converges) << p.kl;
    }
  }

  ParetoSpec both = toro(1.2, 0.02);
  both.tuning.tune_kf_ds = true;
  both.tuning.kf_ds_lo = 0.3;
  both.tuning.kf_ds_hi = 1.0;
  both.points = 5;
  both.refine = 1;
  both.convergence = ConvergenceObjective::kIterationsTo10x;
  const ParetoResult two = pareto_front(both);
  expect_a_front(both, two);
  std::set<double> kf;
  for (const ParetoPoint& p : two.points) kf.insert(p.kf_ds);
  EXPECT_GT(kf.size(), 5u);  // the grid's five and refined ones between them
}

// The numbers are those of the functions `oilc noise`, `oilc check` and `oilc eig` call, on a
// model built here by hand (not by tuning_model).
TEST(ParetoFront, ObjectivesAreTheNoiseSpectrumAndTransientFunctionsNumbers) {
  OILC_RELEASE_ONLY("noise and transients at every front point");
  ParetoSpec s = toro(1.2, 0.01);
  s.tuning.t_iters = {1.2, 1.8};
  s.points = 6;
  const ParetoResult r = pareto_front(s);
  int checked = 0;
  for (const ParetoPoint& p : r.points) {
    if (!p.converges) continue;
    double worst_rho = 0.0, worst_rms = 0.0;
    int worst_iterations = 0;
    for (size_t k = 0; k < 2; ++k) {
      IterationModel m;
      m.t_iter = k == 0 ? 1.2 : 1.8;
      m.n = k == 0 ? 120 : 180;
      m.kf_ss = 1.0;
      m.kf_ds = 0.5;
      m.kl_lateral = m.kl_sagittal = p.kl;
      m.mode = ErrorSignal::kCommanded;
      const double rho = spectral_radius_of(m);
      EXPECT_EQ(p.spectral_radius_per_t_iter[k], rho);
      NoiseOptions no;
      no.sigma = 2e-3;
      const double rms = noise_statistics(m, no).rms_measured_error;
      EXPECT_EQ(p.stochastic_rms_per_t_iter[k], rms);
      const TransientMetrics t = transient_metrics(m);
      ASSERT_TRUE(t.iterations_to_10x.has_value());
      worst_rho = std::max(worst_rho, rho);
      worst_rms = std::max(worst_rms, rms);
      worst_iterations = std::max(worst_iterations, *t.iterations_to_10x);
    }
    EXPECT_EQ(p.worst_spectral_radius, worst_rho);
    EXPECT_EQ(*p.stochastic_rms, worst_rms);
    EXPECT_EQ(*p.iterations_to_10x, worst_iterations);
    // The noise is linear in sigma (a white input of a linear loop), so the front's gains do
    // not depend on sigma, only the RMS axis scales.
    ParetoSpec half = s;
    half.noise_sigma = 1e-3;
    EXPECT_NEAR(*evaluate_pareto_point(half, p.kl, 0.5).stochastic_rms / *p.stochastic_rms, 0.5, 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// A second route for the noise objective: for long iterations (e^{-T_iter/b} = 4.5e-4 at
// T_iter = 2.4 s) each waypoint's offset is the AR(1) process of its phase's k_f, Var = k_l^2
// sigma^2 / (1 - (k_f - k_l)^2) (analysis/noise.h), and v_m - v_d of commanded-error learning is
// the offset: the front's RMS is the square root of the mean of these over the waypoints.
TEST(ParetoFront, LongIterationNoiseIsThePerPhaseLimit) {
  ParetoSpec s = toro(2.4, 0.02);
  s.points = 6;
  s.tuning.kl_hi = 1.3;
  const ParetoResult r = pareto_front(s);
  const std::vector<bool> ss = single_support_pattern(120, 2.4, 0.25);
  int checked = 0;
  for (const ParetoPoint& p : r.points) {
    ASSERT_TRUE(p.converges) << p.kl;
    double mean = 0.0;
    for (bool single : ss)
      mean += offset_variance_asymptote(single ? 1.0 : 0.5, p.kl, s.noise_sigma) / ss.size();
    EXPECT_NEAR(*p.stochastic_rms / std::sqrt(mean), 1.0, 1e-3) << p.kl;
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// Over an uncertainty box the convergence objective is the worst case of the full search,
// the number `oilc check` and `oilc robust` report; the noise stays at the nominal plant.
TEST(ParetoFront, OverABoxRhoIsTheFullWorstCase) {
  ParetoSpec s = toro(1.2, 0.02);
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  s.tuning.box = box;
  const ParetoPoint p = evaluate_pareto_point(s, 0.6, 0.5);
  IterationModel m = s.tuning.base;
  m.kl_lateral = m.kl_sagittal = 0.6;
  const double worst = worst_case(m, box, RobustOptions{}).spectral_radius;
  EXPECT_EQ(p.worst_spectral_radius, worst);
  EXPECT_GT(worst, spectral_radius_of(m));  // the box matters at these gains
  NoiseOptions no;
  no.sigma = s.noise_sigma;
  EXPECT_EQ(*p.stochastic_rms, noise_statistics(m, no).rms_measured_error);
}

// The objectives are physical: rho of the iteration map, iterations and the RMS of v_m - v_d
// per update (the noise has the same std at every update) converge as dt_ILC -> 0. Halving
// dt_ILC changes them by less than 1 %, and leaves the front's gains as they were.
TEST(ParetoFront, ObjectivesDoNotChangeWhenDtIlcIsRefined) {
  OILC_RELEASE_ONLY("two fronts, at two dt_ILC");
  ParetoSpec coarse = toro(1.2, 0.01), fine = toro(1.2, 0.005);
  coarse.points = fine.points = 7;
  coarse.tuning.kl_hi = fine.tuning.kl_hi = 1.25;
  const ParetoResult a = pareto_front(coarse), b = pareto_front(fine);
  ASSERT_EQ(a.points.size(), b.points.size());
  int compared = 0;
  for (size_t i = 0; i < a.points.size(); ++i) {
    const ParetoPoint &p = a.points[i], &q = b.points[i];
    ASSERT_EQ(p.kl, q.kl);
    ASSERT_TRUE(p.converges && q.converges) << p.kl;
    EXPECT_NEAR(q.worst_spectral_radius / p.worst_spectral_radius, 1.0, 0.01) << p.kl;
    EXPECT_NEAR(*q.stochastic_rms / *p.stochastic_rms, 1.0, 0.01) << p.kl;
    EXPECT_EQ(p.iterations_to_10x, q.iterations_to_10x) << p.kl;
    EXPECT_EQ(p.on_front, q.on_front) << p.kl;
    ++compared;
  }
  EXPECT_EQ(compared, 7);
}

TEST(ParetoFront, RefusesBadOptionsByTheirFlags) {
  auto refusal = [](const ParetoSpec& s) -> std::string {
    try {
      pareto_front(s);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  ParetoSpec s = toro(1.2, 0.02);
  s.noise_sigma = 0.0;
  EXPECT_EQ(refusal(s), "--noise-sigma: must lie in (0, 1] m, got 0");
  s.noise_sigma = std::nan("");
  EXPECT_EQ(refusal(s).rfind("--noise-sigma: must lie in (0, 1] m", 0), 0u);
  s = toro(1.2, 0.02);
  s.points = 1;
  EXPECT_EQ(refusal(s), "--points: must be an integer in [2, 1001], got 1");
  s = toro(1.2, 0.02);
  s.refine = 11;
  EXPECT_EQ(refusal(s), "--refine: must be an integer in [0, 10], got 11");
  s = toro(1.2, 0.02);
  s.tuning.kl_lo = -7;
  EXPECT_EQ(refusal(s).rfind("--kl-range: must lie within [-5, 5]", 0), 0u);
}

// ---- The command line.

Outcome oilc(const std::string& args) {
  return testing_support::run_shell(std::string(OILC_BINARY) + " " + args + " 2>&1");
}

nlohmann::json json_of(const Outcome& r) { return nlohmann::json::parse(r.out.substr(r.out.find('{'))); }

const std::string kGains = OILC_SOURCE_DIR "/examples/toro_gains.yaml";

// The gains file with both k_l set to `kl` and k_f in DS to `kf_ds`, and `extra` appended.
std::string gains_with(const ScratchDir& dir, const std::string& name, double kl, double kf_ds,
                       const std::string& extra = "") {
  std::ostringstream f;
  f.precision(17);
  f << "walking: {t_ss: 0.9, t_ds: 0.3, dt_ilc: 0.01}\nmodel: {b: 0.3112, kxi: 4.0}\n"
    << "learning: {kf_ss: 1.0, kf_ds: " << kf_ds << ", kl_sagittal: " << kl << ", kl_lateral: " << kl
    << ", mode: commanded}\n"
    << extra;
  std::ofstream(dir / name) << f.str();
  return dir / name;
}

// The front's numbers are what `oilc check`, `oilc noise` and `oilc eig` print for its gains,
// and the CSV and sidecar hold every point evaluated.
TEST(ParetoCli, TheFrontsNumbersAreThoseOfCheckNoiseAndEig) {
  ScratchDir dir("pareto_cli");
  const std::string csv = dir / "front.csv";
  const Outcome r = oilc("tune --quiet --objective pareto --gains " + kGains +
                         " --kl-range 0.2:1.2 --points 5 --noise-sigma 0.002 --json --output " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = json_of(r);
  ASSERT_GE(j["front"].size(), 2u);
  EXPECT_EQ(j["evaluated"], 5);
  for (const auto& p : j["front"]) {
    const double kl = p["kl"], kf_ds = p["kf_ds"];
    const Outcome check = oilc("check --json --gains " + gains_with(dir, "g.yaml", kl, kf_ds));
    ASSERT_EQ(check.status, 0) << check.out;
    EXPECT_EQ(json_of(check)["spectral_radius"].get<double>(), p["worst_spectral_radius"].get<double>());
    std::ostringstream gains;
    gains.precision(17);
    gains << " --kf 1 --kf-ds " << kf_ds << " --kl " << kl;
    const std::string model =
        "--waypoints 240 --t-iter 2.4 --mode commanded --b 0.3112 --kxi 4" + gains.str();
    const Outcome noise = oilc("noise --json --sigma 0.002 " + model);
    ASSERT_EQ(noise.status, 0) << noise.out;
    EXPECT_EQ(json_of(noise)["stochastic_rms"].get<double>(), p["stochastic_rms"].get<double>());
    const Outcome eig = oilc("eig --json " + model);
    ASSERT_EQ(eig.status, 0) << eig.out;
    EXPECT_EQ(json_of(eig)["transient_metrics"]["iterations_to_10x"], p["iterations_to_10x"]);
  }
  // The CSV: a header and one row per point evaluated, as its sidecar records.
  std::ifstream in(csv);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string text = bytes.str();
  EXPECT_EQ(
      text.rfind("kl,kf_ds,converges,worst_spectral_radius,iterations_to_10x,stochastic_rms,on_front,round\n",
                 0),
      0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 6);
  const nlohmann::json side = nlohmann::json::parse(std::ifstream(csv + ".json"));
  Fnv1a64 sum;
  sum.update(text);
  EXPECT_EQ(side["csv"]["rows"], 5);
  EXPECT_EQ(side["csv"]["fnv1a64"], sum.hex());
  EXPECT_EQ(side["front"], j["front"]);
}

TEST(ParetoCli, OverABoxRhoIsWhatRobustAndCheckPrint) {
  OILC_RELEASE_ONLY("a front over a box, checked by robust and check processes");
  ScratchDir dir("pareto_box");
  const std::string box = "uncertainty: {mass_error: [-0.1, 0.2]}\n";
  const Outcome r = oilc("tune --quiet --objective pareto --json --points 3 --kl-range 0.4:0.8 --gains " +
                         gains_with(dir, "boxed.yaml", 0.5, 0.5, box));
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = json_of(r);
  EXPECT_TRUE(j["over_uncertainty_box"].get<bool>());
  const auto& p = j["front"][0];
  const std::string file = gains_with(dir, "g.yaml", p["kl"], p["kf_ds"], box);
  const Outcome robust = oilc("robust --quiet --json --gains " + file);
  ASSERT_EQ(robust.status, 0) << robust.out;
  EXPECT_EQ(json_of(robust)["worst_spectral_radius"].get<double>(), p["worst_spectral_radius"].get<double>());
  const Outcome check = oilc("check --json --gains " + file);
  ASSERT_EQ(check.status, 0) << check.out;
  EXPECT_EQ(json_of(check)["worst_spectral_radius"].get<double>(), p["worst_spectral_radius"].get<double>());
}

TEST(ParetoCli, BadInputIsRefusedByTheFlagWithItsRangeAndNoFile) {
  ScratchDir dir("pareto_bad");
  const std::string out = " --output " + (dir / "f.csv");
  const std::string pareto = "tune --objective pareto --gains " + kGains;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {pareto + " --noise-sigma 0" + out, "oilc: --noise-sigma: must lie in (0, 1] m, got 0"},
      {pareto + " --noise-sigma 1.5" + out, "oilc: --noise-sigma: must lie in (0, 1] m, got 1.5"},
      {pareto + " --noise-sigma nan" + out, "oilc: --noise-sigma"},
      {pareto + " --points 1" + out, "oilc: --points: must be an integer in [2, 1001], got 1"},
      {pareto + " --points 5000" + out, "oilc: --points: must be an integer in [2, 1001], got 5000"},
      {pareto + " --refine -1" + out, "oilc: --refine: must be an integer in [0, 10], got -1"},
      {pareto + " --kl-range 3:9" + out, "oilc: --kl-range: must lie within [-5, 5]"},
      {pareto + " --tune kf-ds --kf-ds-range 0:3" + out, "oilc: --kf-ds-range: must lie within [-2, 2]"},
      {pareto + " --convergence fast" + out, "oilc: --convergence"},
      {pareto + " --max-evaluations 50" + out, "oilc: --max-evaluations: applies to --objective rho only"},
      {pareto + " --output " + dir.path(), "oilc: --output"},
      {"tune --gains " + kGains + " --points 5", "oilc: --points: applies to --objective pareto only"},
      {"tune --gains " + kGains + out, "oilc: --output: applies to --objective pareto only"},
      {"tune --gains " + kGains + " --noise-sigma 0.01",
       "oilc: --noise-sigma: applies to --objective pareto only"},
      {"tune --objective front --gains " + kGains, "oilc: --objective"},
  };
  for (const auto& [args, prefix] : cases) {
    const Outcome r = oilc(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << args << ": " << r.out;
  }
  EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
}  // namespace oilc

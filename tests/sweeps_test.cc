// Sweeps, loci, boundaries and regions: grids parse as documented; output bytes do not depend
// on the thread count or on sharding; the theta route and the scan route find the same
// boundary; the locus crossings are the boundary ends; branch tracking is continuous.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/iteration_model.h"
#include "model/errors.h"
#include "sweeps/boundary.h"
#include "sweeps/grid.h"
#include "sweeps/locus.h"
#include "sweeps/region.h"
#include "sweeps/sweep.h"

namespace oilc {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/oilc_sweeps_" + name; }


TEST(Grid, RangesIncludeBothEndsWhenTheStepLandsOnThem) {
  const ParameterValues a = parse_values("kl", "-1.2:2.2:0.01");
  ASSERT_EQ(a.values.size(), 341u);
  EXPECT_DOUBLE_EQ(a.values.front(), -1.2);
  EXPECT_DOUBLE_EQ(a.values.back(), 2.2);
  EXPECT_EQ(parse_values("kl", "0:1:0.3").values.size(), 4u);  // 0, .3, .6, .9
  EXPECT_EQ(parse_values("kl", "1:0:-0.25").values.size(), 5u);
  const ParameterValues l = parse_values("kf", "0.1,0.5,1");
  EXPECT_EQ(l.values, (std::vector<double>{0.1, 0.5, 1.0}));
  EXPECT_EQ(parse_values("n", "240").values, std::vector<double>{240});
}

TEST(Grid, BadTextIsRefusedByName) {
  for (const char* bad : {"", "1:2", "1:2:0", "1:0:0.1", "a", "1,,2", "0:1:nan"}) {
    try {
      parse_values("kl", bad);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.parameter(), "kl") << bad;
    }
  }
  EXPECT_THROW(parse_values("kl", "0:1e9:1e-3", 1000000), InputError);
}

TEST(Grid, ProductOrderAndShardsCoverEverything) {
  const Grid g({parse_values("a", "1,2"), parse_values("b", "10,20,30")});
  EXPECT_EQ(g.size(), 6);
  EXPECT_EQ(g.at(0), (std::vector<double>{1, 10}));
  EXPECT_EQ(g.at(4), (std::vector<double>{2, 20}));
  long covered = 0;
  for (int i = 0; i < 4; ++i) {
    const ShardRange r = shard_range(1001, i, 4);
    EXPECT_EQ(r.begin, covered);
    covered = r.end;
  }
  EXPECT_EQ(covered, 1001);
  int index = 0, count = 0;
  parse_shard("2/5", index, count);
  EXPECT_EQ(index, 2);
  EXPECT_EQ(count, 5);
  EXPECT_THROW(parse_shard("5/5", index, count), InputError);
}

SweepSpec small_sweep() {
  SweepSpec s;
  s.waypoints = "1,2,60";
  s.duration = "0.2:2.4:0.4";
  s.kf = "0.5,1";
  s.kl = "-0.5:2:0.5";
  s.progress = false;
  return s;
}

TEST(Sweep, OutputBytesDoNotDependOnTheThreadCount) {
  SweepSpec s = small_sweep();
  s.threads = 1;
  run_sweep(s, tmp("t1.csv"));
  s.threads = 2;
  run_sweep(s, tmp("t2.csv"));
  EXPECT_EQ(slurp(tmp("t1.csv")), slurp(tmp("t2.csv")));
  EXPECT_EQ(slurp(tmp("t1.csv.json")), slurp(tmp("t2.csv.json")));
}

TEST(Sweep, MergedShardsAreByteIdenticalToTheUnshardedRun) {
  for (bool eigenvalues : {false, true}) {
    SweepSpec s = small_sweep();
    s.eigenvalues = eigenvalues;
    run_sweep(s, tmp("whole.csv"));
    std::vector<std::string> parts;
    s.shard_count = 3;
    for (int i = 2; i >= 0; --i) {  // any order
      s.shard_index = i;
      parts.push_back(tmp("part" + std::to_string(i) + ".csv"));
      run_sweep(s, parts.back());
    }
    merge_shards(parts, tmp("merged.csv"));
    EXPECT_EQ(slurp(tmp("merged.csv")), slurp(tmp("whole.csv")));
    EXPECT_EQ(slurp(tmp("merged.csv.json")), slurp(tmp("whole.csv.json")));
    parts.pop_back();
    EXPECT_THROW(merge_shards(parts, tmp("bad.csv")), InputError);  // a shard missing
  }
}

TEST(Sweep, RowsHoldTheSpectralRadiusOfTheirConfiguration) {
  SweepSpec s = small_sweep();
  s.method = SpectrumMethod::kDense;
  run_sweep(s, tmp("rows.csv"));
  std::ifstream f(tmp("rows.csv"));
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "config,waypoints,t_iter,T,kf,kl,b,kxi,spectral_radius");
  int checked = 0;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
    ASSERT_EQ(v.size(), 9u);
    const double rho = spectral_radius_of(constant_gain_model(static_cast<int>(v[1]), v[2], v[4], v[5]), SpectrumMethod::kPolynomial);
    EXPECT_NEAR(v[8], rho, 1e-9);  // dense rows against the polynomial route
    ++checked;
  }
  EXPECT_EQ(checked, 3 * 6 * 2 * 6);
}

TEST(Sweep, BadInputLeavesNoFileBehind) {
  SweepSpec s = small_sweep();
  s.kl = "0,nan";
  const std::string path = tmp("never.csv");
  std::remove(path.c_str());
  EXPECT_THROW(run_sweep(s, path), InputError);
  EXPECT_FALSE(std::ifstream(path).good());
  s = small_sweep();
  s.waypoints = "0";
  EXPECT_THROW(run_sweep(s, path), InputError);
  EXPECT_FALSE(std::ifstream(path).good());
  s = small_sweep();
  s.waypoints = "1,2.5,60";  // a bad value in the middle of an axis
  EXPECT_THROW(run_sweep(s, path), InputError);
  EXPECT_FALSE(std::ifstream(path).good());
}

TEST(Boundary, ThetaRouteAndScanRouteAgree) {
  for (int n : {1, 2, 60}) {
    for (double t_iter : {0.3, 1.2, 2.4}) {
      for (double kf : {0.5, 1.0}) {
        const IterationModel m = constant_gain_model(n, t_iter, kf, 0.0);
        const StabilityIntervals theta = stability_intervals(m, FreeGain::kLearningGain, -3, 4);
        // The scan route with dense eigenvalues shares nothing with the theta equation.
        const StabilityIntervals scan = stability_intervals(m, FreeGain::kLearningGain, -3, 4, 1e-9,
                                                            n == 60 ? 700 : 3000, true,
                                                            SpectrumMethod::kDense);
        EXPECT_EQ(theta.route, "theta");
        EXPECT_EQ(scan.route, "scan");
        ASSERT_EQ(theta.intervals.size(), scan.intervals.size()) << n << " " << t_iter << " " << kf;
        for (size_t i = 0; i < theta.intervals.size(); ++i) {
          EXPECT_NEAR(theta.intervals[i].lo, scan.intervals[i].lo, 2e-9);
          EXPECT_NEAR(theta.intervals[i].hi, scan.intervals[i].hi, 2e-9);
        }
      }
    }
  }
}

TEST(Boundary, EndsSeparateStableFromUnstableWithinTheTolerance) {
  const IterationModel m = constant_gain_model(240, 2.4, 1.0, 0.0);
  const StabilityIntervals s = stability_intervals(m, FreeGain::kLearningGain, -2, 3);
  ASSERT_EQ(s.intervals.size(), 1u);
  for (double end : {s.intervals[0].lo, s.intervals[0].hi}) {
    const double inside = end == s.intervals[0].lo ? end + 1e-9 : end - 1e-9;
    const double outside = end == s.intervals[0].lo ? end - 1e-9 : end + 1e-9;
    EXPECT_LT(spectral_radius_of(constant_gain_model(240, 2.4, 1.0, inside)), 1.0);
    EXPECT_GT(spectral_radius_of(constant_gain_model(240, 2.4, 1.0, outside)), 1.0);
  }
  // With k_f = 1 and k_l = 0 nothing is learned and the eigenvalue 1 sits on the circle.
  EXPECT_NEAR(s.intervals[0].lo, 0.0, 1e-9);
}

TEST(Boundary, CriticalIterationDurationSeparatesUnstableFromStable) {
  const IterationModel m = constant_gain_model(240, 2.4, 1.0, 0.5);
  const CriticalDuration c = critical_iteration_duration(m, 0.02, 10.0);
  ASSERT_TRUE(c.stable_at_upper_end);
  IterationModel below = m, above = m;
  below.t_iter = c.critical - 1e-6;
  above.t_iter = c.critical + 1e-6;
  EXPECT_GT(spectral_radius_of(below), 1.0);
  EXPECT_LT(spectral_radius_of(above), 1.0);
  EXPECT_LT(c.critical, 0.2);  // Figure 3.7's "stable for T_iter > 0.2 s" holds
}

TEST(Locus, CrossingsAreTheBoundaryEnds) {
  for (int n : {2, 240}) {
    LocusSpec s;
    s.base = constant_gain_model(n, 2.4, 1.0, 1.0);
    const LocusResult r = compute_locus(s);
    const StabilityIntervals b = stability_intervals(s.base, FreeGain::kLearningGain, -1.2, 2.2);
    ASSERT_EQ(r.crossings.size(), 2u);
    ASSERT_EQ(b.intervals.size(), 1u);
    EXPECT_NEAR(r.crossings[0].parameter, b.intervals[0].lo, 2e-9);
    EXPECT_NEAR(r.crossings[1].parameter, b.intervals[0].hi, 2e-9);
    EXPECT_FALSE(r.crossings[0].leaving);
    EXPECT_TRUE(r.crossings[1].leaving);
    EXPECT_EQ(r.branches.size(), static_cast<size_t>(n + 1));
  }
}

TEST(Locus, BranchesMoveContinuously) {
  LocusSpec s;
  s.base = constant_gain_model(12, 0.6, 1.0, 1.0);
  s.steps = 200;
  const LocusResult r = compute_locus(s);
  // Between steps no branch jumps further than the grid allows: with 200 steps over a range
  // of 3.4 in k_l, a branch moves a few hundredths at most.
  for (const auto& branch : r.branches) {
    for (size_t k = 1; k < branch.size(); ++k) EXPECT_LT(std::abs(branch[k] - branch[k - 1]), 0.1);
  }
}

TEST(Locus, OptimalAssignmentFindsThePermutation) {
  const std::vector<Complex> a = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const std::vector<int> perm = {2, 0, 3, 1};
  std::vector<std::vector<double>> cost(4, std::vector<double>(4));
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) cost[i][j] = std::norm(a[i] - (a[perm[j]] + Complex(0.05, -0.02)));
  }
  const std::vector<int> got = optimal_assignment(cost);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(perm[got[i]], i);
}

TEST(Region, CellCountsAgreeWithTheExactRows) {
  RegionSpec s;
  s.base = constant_gain_model(240, 2.4, 1.0, 1.0);
  s.kf = "0.5:1:0.25";
  s.kl = "1.9:2.1:0.0001";
  s.progress = false;
  const RegionMap map = compute_region(s);
  ASSERT_EQ(map.rows.size(), 3u);
  // Each wrongly accepted cell lies in a row's rule-only stretch, and vice versa.
  const double dk = 0.0001;
  long expected = 0;
  for (const auto& row : map.rows) expected += std::lround(row.rule_only / dk);
  EXPECT_NEAR(static_cast<double>(map.false_stable), static_cast<double>(expected), 3.0);
  EXPECT_GT(map.false_stable, 0);
  EXPECT_GT(map.max_rule_only, 1e-3);  // at k_f = 1 the rule accepts k_l in (1.99858, 2)
}

}  // namespace
}  // namespace oilc

// Sweeps, loci, boundaries and regions: grids parse as documented; output bytes do not depend
// on the thread count or on sharding; the theta route and the scan route find the same
// boundary; the locus crossings are the boundary ends; branch tracking is continuous.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "model/errors.h"
#include "sweeps/boundary.h"
#include "sweeps/grid.h"
#include "sweeps/locus.h"
#include "sweeps/region.h"
#include "sweeps/sweep.h"
#include "sweeps/threads.h"
#include "tests/sanitized_build.h"
#include "tests/shard_support.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::slurp;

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
    const double rho = spectral_radius_of(constant_gain_model(static_cast<int>(v[1]), v[2], v[4], v[5]),
                                          SpectrumMethod::kPolynomial);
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
  OILC_RELEASE_ONLY("dense scans against the theta route over 18 models");
  for (int n : {1, 2, 60}) {
    for (double t_iter : {0.3, 1.2, 2.4}) {
      for (double kf : {0.5, 1.0}) {
        const IterationModel m = constant_gain_model(n, t_iter, kf, 0.0);
        const StabilityIntervals theta = stability_intervals(m, FreeGain::kLearningGain, -3, 4);
        // The scan route with dense eigenvalues shares nothing with the theta equation.
        const StabilityIntervals scan = stability_intervals(
            m, FreeGain::kLearningGain, -3, 4, 1e-9, n == 60 ? 700 : 3000, true, SpectrumMethod::kDense);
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

TEST(Bisection, ConvergesOnAWideBracket) {
  // 200 halvings of [1e-3, 1e60] left a bracket wider than 0.1; the bisection runs to tol.
  const double x = bisect_sign_change([](double t) { return t - 0.1789; }, 1e-3, 1e60, 1e-12);
  EXPECT_NEAR(x, 0.1789, 1e-12);
}

TEST(Locus, AWideStepStillResolvesTheCrossingOnTheUnitCircle) {
  LocusSpec s;
  s.base = constant_gain_model(24, 2.4, 1.0, 1.0);
  s.over = LocusParameter::kIterationDuration;
  s.from = 1e-3;
  s.to = 1e60;
  s.steps = 2;
  const LocusResult r = compute_locus(s);
  ASSERT_EQ(r.crossings.size(), 1u);
  EXPECT_NEAR(std::abs(r.crossings[0].eigenvalue), 1.0, s.crossing_residual);
  const CriticalDuration c = critical_iteration_duration(s.base, 0.01, 10.0);
  EXPECT_NEAR(r.crossings[0].parameter, c.critical, 1e-6);
  // A crossing that does not bisect onto the unit circle is refused, not reported.
  s.crossing_tolerance = 1e-2;
  s.crossing_residual = 1e-12;
  EXPECT_THROW(compute_locus(s), NumericalError);
}

TEST(Locus, TwoStepsFindTheCrossingsBetweenThem) {
  // Was: "no crossing" with --steps 2 (rho > 1 at both ends), where --steps 3 found 0.42759 and
  // 0.78418 as `boundary --critical-t-iter` does. The crossings are searched between every
  // value with a spectrum and a coarse locus adds the scan of kLocusCrossingScan values.
  LocusSpec s;
  s.base = constant_gain_model(12, 0.6, 1.0, 1.9);
  s.over = LocusParameter::kIterationDuration;
  s.from = 0.2;
  s.to = 1.0;
  s.steps = 2;
  const LocusResult r = compute_locus(s);
  const CriticalDuration c = critical_iteration_duration(s.base, 0.2, 1.0);
  ASSERT_EQ(c.crossings.size(), 2u);
  ASSERT_EQ(r.crossings.size(), 2u);
  for (size_t i = 0; i < 2; ++i) EXPECT_NEAR(r.crossings[i].parameter, c.crossings[i], 1e-8) << i;
  EXPECT_TRUE(r.crossings[0].leaving);
  EXPECT_FALSE(r.crossings[1].leaving);
  EXPECT_GE(r.crossing_probes, kLocusCrossingScan);
  EXPECT_LE(r.crossing_gap, (s.to - s.from) / (kLocusCrossingScan - 1) * (1.0 + 1e-12));
  // Over k_l: the upper end of the stable interval, against the exact boundary.
  s.over = LocusParameter::kLearningGain;
  s.from = 0.5;
  s.to = 3.0;
  const LocusResult k = compute_locus(s);
  const StabilityIntervals b = stability_intervals(s.base, FreeGain::kLearningGain, 0.5, 3.0);
  ASSERT_EQ(b.intervals.size(), 1u);
  ASSERT_EQ(k.crossings.size(), 1u);
  EXPECT_NEAR(k.crossings[0].parameter, b.intervals[0].hi, 2e-9);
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

TEST(Region, TheAreasDoNotDependOnTheOrderOfTheGrid) {
  RegionSpec s;
  s.base = constant_gain_model(240, 2.4, 1.0, 1.0);
  s.progress = false;
  s.kl = "0:1:0.5";
  s.kf = "0,0.5,1";
  const RegionMap up = compute_region(s);
  for (const char* kf : {"1,0.5,0", "1:0:-0.5", "0.5,1,0"}) {
    s.kf = kf;
    const RegionMap other = compute_region(s);
    EXPECT_DOUBLE_EQ(other.area_rule_only, up.area_rule_only) << kf;
    EXPECT_DOUBLE_EQ(other.area_true_only, up.area_true_only) << kf;
    EXPECT_DOUBLE_EQ(other.cell_area, up.cell_area) << kf;
  }
  EXPECT_GT(up.area_rule_only, 0.0);
  EXPECT_DOUBLE_EQ(up.cell_area, 0.25);
}

// ---- Output files: refused targets, symlinks, sets committed together, thread counts.

using testing_support::input_error_of;
using testing_support::put;
using testing_support::ScratchDir;

std::function<void(std::ostream&)> text(const std::string& s) {
  return [s](std::ostream& os) { os << s; };
}

TEST(Region, ARepeatedGridValueIsRefusedAndListCellsHaveTheirWidths) {
  // Was: k_f 0,0,0.5,1,1.5 counted the k_f = 0 row twice and gave another false-stable area
  // than 0:1.5:0.5.
  RegionSpec s;
  s.base = constant_gain_model(240, 1.2, 1.0, 1.0);
  s.progress = false;
  s.kl = "1.5:2.5:0.01";
  for (const char* kf : {"0,0,0.5,1,1.5", "1,0.5,1"}) {
    s.kf = kf;
    EXPECT_EQ(input_error_of([&] { compute_region(s); }).rfind("kf: gives the value", 0), 0u) << kf;
  }
  s.kf = "1";
  s.kl = "1.9,2,1.9";
  EXPECT_EQ(input_error_of([&] { compute_region(s); }).rfind("kl: gives the value 1.8999", 0), 0u);
  // A list of a range's values has the range's areas; an uneven list weights each cell by its width.
  s.kl = "1.5:2.5:0.01";
  s.kf = "0:1.5:0.5";
  const RegionMap range = compute_region(s);
  s.kf = "0,0.5,1,1.5";
  const RegionMap list = compute_region(s);
  ASSERT_GT(range.false_stable, 0);
  EXPECT_NEAR(list.false_stable_area, range.false_stable_area, 1e-12);
  EXPECT_NEAR(range.false_stable_area, range.false_stable * range.cell_area, 1e-12);
  // Uneven k_f: each false-stable cell weighs its k_f width (half the distance to each
  // neighbour, a whole one at the ends: 1, 0.75 and 0.5 here) times the k_l step, counted by hand.
  s.kf = "0,1,1.5";
  const RegionMap uneven = compute_region(s);
  const std::map<double, double> width = {{0.0, 1.0}, {1.0, 0.75}, {1.5, 0.5}};
  const long nl = static_cast<long>(uneven.kl.values.size());
  double area = 0.0;
  long cells = 0;
  for (long c = 0; c < uneven.cells; ++c) {
    const double kf = uneven.kf.values[static_cast<size_t>(c / nl)];
    const double kl = uneven.kl.values[static_cast<size_t>(c % nl)];
    if (std::abs(kf - kl) < 1.0 && !(uneven.rho[static_cast<size_t>(c)] < 1.0) &&
        !uneven.marginal_cell[static_cast<size_t>(c)]) {
      area += width.at(kf) * 0.01;
      ++cells;
    }
  }
  ASSERT_EQ(cells, uneven.false_stable);
  ASSERT_GT(cells, 0);
  EXPECT_NEAR(uneven.false_stable_area, area, 1e-12);
}

TEST(AtomicFile, RefusesAnOutputThatIsNotARegularFile) {
  ScratchDir dir("atomic_refuse");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  ASSERT_EQ(::mkdir((dir / "folder").c_str(), 0700), 0);
  ASSERT_EQ(::symlink("fifo", (dir / "to_fifo").c_str()), 0);
  ASSERT_EQ(::symlink("folder", (dir / "to_folder").c_str()), 0);
  ASSERT_EQ(::symlink("nothing", (dir / "dangling").c_str()), 0);
  const auto before = dir.entries();
  for (const char* name : {"fifo", "folder", "to_fifo", "to_folder", "dangling"}) {
    const std::string msg = input_error_of([&] { write_file_atomically(dir / name, text("x")); });
    EXPECT_NE(msg.find("--output"), std::string::npos) << name << ": " << msg;
    EXPECT_NE(msg.find(dir / name), std::string::npos) << name << ": " << msg;
  }
  EXPECT_NE(input_error_of([&] { write_file_atomically(dir / "fifo", text("x")); }).find("FIFO"),
            std::string::npos);
  EXPECT_NE(input_error_of([&] { write_file_atomically(dir / "folder", text("x")); }).find("directory"),
            std::string::npos);
  EXPECT_EQ(dir.entries(), before);  // nothing replaced, created or left behind
  struct stat st;
  ASSERT_EQ(::lstat((dir / "fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(::lstat((dir / "to_fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

TEST(AtomicFile, WritesThroughASymlinkAndKeepsTheLink) {
  ScratchDir dir("atomic_link");
  put(dir / "target.csv", "old\n");
  ::chmod((dir / "target.csv").c_str(), 0640);
  ASSERT_EQ(::symlink("target.csv", (dir / "link.csv").c_str()), 0);
  write_file_atomically(dir / "link.csv", text("new\n"));
  struct stat st;
  ASSERT_EQ(::lstat((dir / "link.csv").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  char buf[64] = {};
  ASSERT_GT(::readlink((dir / "link.csv").c_str(), buf, sizeof buf - 1), 0);
  EXPECT_EQ(std::string(buf), "target.csv");
  EXPECT_EQ(slurp(dir / "target.csv"), "new\n");
  ASSERT_EQ(::stat((dir / "target.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);  // the replaced file keeps its permissions
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"link.csv", "target.csv"}));
}

TEST(AtomicFile, AFailingWriterLeavesTheOldFileAndNoTemporary) {
  ScratchDir dir("atomic_throw");
  put(dir / "out.csv", "old\n");
  EXPECT_THROW(write_file_atomically(dir / "out.csv",
                                     [](std::ostream& os) {
                                       os << "partial";
                                       throw NumericalError("boom");
                                     }),
               NumericalError);
  EXPECT_EQ(slurp(dir / "out.csv"), "old\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, ASetIsPutBackWhenALaterRenameFails) {
  ScratchDir dir("atomic_set");
  put(dir / "a.csv", "A old\n");
  ASSERT_EQ(::mkdir((dir / "sub").c_str(), 0700), 0);
  {
    AtomicFileSet files;
    files.add(dir / "a.csv", text("A new\n"));
    files.add(dir / "c.csv", text("C new\n"));  // no file there before
    files.add(dir / "sub/b.json", text("B new\n"));
    std::filesystem::remove_all(dir / "sub");  // the last rename fails: a.csv and c.csv are put back
    const std::string msg = input_error_of([&] { files.commit(); });
    EXPECT_NE(msg.find("b.json"), std::string::npos) << msg;
  }
  EXPECT_EQ(slurp(dir / "a.csv"), "A old\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.csv"});  // no c.csv, no temporary, no backup
  {
    AtomicFileSet files;  // the same set, committed, replaces both
    files.add(dir / "a.csv", text("A new\n"));
    files.add(dir / "c.csv", text("C new\n"));
    files.commit();
  }
  EXPECT_EQ(slurp(dir / "a.csv"), "A new\n");
  EXPECT_EQ(slurp(dir / "c.csv"), "C new\n");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.csv", "c.csv"}));
  {
    AtomicFileSet files;  // never committed: the destructor removes the temporaries
    files.add(dir / "a.csv", text("A newer\n"));
  }
  EXPECT_EQ(slurp(dir / "a.csv"), "A new\n");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.csv", "c.csv"}));
}

TEST(Sweep, TheOldPairStaysWhenTheSidecarCannotBeWritten) {
  ScratchDir dir("sweep_pair");
  put(dir / "out.csv", "old csv\n");
  ASSERT_EQ(::mkdir((dir / "out.csv.json").c_str(), 0700), 0);
  const std::string msg = input_error_of([&] { run_sweep(small_sweep(), dir / "out.csv"); });
  EXPECT_NE(msg.find("out.csv.json"), std::string::npos) << msg;
  EXPECT_EQ(slurp(dir / "out.csv"), "old csv\n");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.csv", "out.csv.json"}));
}

TEST(Sweep, NegativeThreadCountsAreRefused) {
  ScratchDir dir("threads");
  SweepSpec s = small_sweep();
  for (int threads : {-1, -8, kMaxThreads + 1}) {
    s.threads = threads;
    try {
      run_sweep(s, dir / "t.csv");
      FAIL() << threads;
    } catch (const InputError& e) {
      EXPECT_EQ(e.parameter(), "--threads");
      EXPECT_NE(std::string(e.what()).find("[0, 1024]"), std::string::npos) << e.what();
    }
    RegionSpec r;
    r.kf = "0.5";
    r.kl = "1";
    r.progress = false;
    r.threads = threads;
    EXPECT_EQ(input_error_of([&] { compute_region(r); }).rfind("--threads", 0), 0u);
  }
  EXPECT_TRUE(dir.entries().empty());
}

// ---- Merge: every shard's sidecar and CSV are checked before they are used.

// A sweep in 3 shards (and unsharded) in a scratch directory.
struct Shards {
  explicit Shards(const std::string& tag, bool eigenvalues = false) : dir(tag) {
    SweepSpec s = small_sweep();
    s.eigenvalues = eigenvalues;
    run_sweep(s, dir / "whole.csv");
    s.shard_count = 3;
    for (int i = 0; i < 3; ++i) {
      s.shard_index = i;
      parts.push_back(dir / ("s" + std::to_string(i) + ".csv"));
      run_sweep(s, parts.back());
    }
  }
  std::string merge_error() {
    const std::string msg = input_error_of([&] { merge_shards(parts, dir / "merged.csv"); });
    EXPECT_FALSE(std::ifstream(dir / "merged.csv").good()) << msg;
    return msg;
  }
  // Rewrites a shard's CSV and makes its sidecar agree with the new bytes (as a faulty
  // producer would): only the checks of the content itself can catch it.
  void replace_and_resign(int i, const std::string& csv) {
    testing_support::replace_and_resign(parts[i], csv);
  }
  ScratchDir dir;
  std::vector<std::string> parts;
};

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line + "\n");
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l;
  return s;
}

TEST(Checksum, Fnv1a64MatchesItsReferenceValues) {
  const auto hex = [](const std::string& s) {
    Fnv1a64 h;
    h.update(s);
    return h.hex();
  };
  EXPECT_EQ(hex(""), "cbf29ce484222325");
  EXPECT_EQ(hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(hex("foobar"), "85944171f73967e8");
}

TEST(Merge, TheSidecarRecordsTheRowsBytesAndChecksumOfItsCsv) {
  Shards sh("merge_record");
  for (const std::string& csv : {sh.dir / "whole.csv", sh.parts[1]}) {
    const std::string bytes = slurp(csv);
    const auto j = nlohmann::json::parse(slurp(csv + ".json"));
    Fnv1a64 h;
    h.update(bytes);
    EXPECT_EQ(j["csv"]["fnv1a64"], h.hex());
    EXPECT_EQ(j["csv"]["bytes"], bytes.size());
    EXPECT_EQ(j["csv"]["rows"], std::count(bytes.begin(), bytes.end(), '\n') - 1);
  }
  EXPECT_EQ(nlohmann::json::parse(slurp(sh.parts[1] + ".json"))["csv"]["rows"], 72);
}

TEST(Merge, RefusesATruncatedShardNamingIt) {
  Shards sh("merge_truncated");
  const auto lines = lines_of(slurp(sh.parts[1]));
  put(sh.parts[1], joined({lines.begin(), lines.begin() + 30}));  // head -30
  const std::string msg = sh.merge_error();
  EXPECT_NE(msg.find(sh.parts[1]), std::string::npos) << msg;
  sh.replace_and_resign(1, joined({lines.begin(), lines.begin() + 30}));  // even with a matching checksum
  EXPECT_NE(sh.merge_error().find(sh.parts[1]), std::string::npos);
}

TEST(Merge, RefusesAShardHoldingAnotherShardsRows) {
  Shards sh("merge_copied");
  put(sh.parts[2], slurp(sh.parts[0]));
  EXPECT_NE(sh.merge_error().find(sh.parts[2]), std::string::npos);
  sh.replace_and_resign(2, slurp(sh.parts[0]));
  EXPECT_NE(sh.merge_error().find("outside the shard's configurations"), std::string::npos);
}

TEST(Merge, RefusesEmptyGarbageAndNonFiniteShards) {
  for (bool resign : {false, true}) {
    Shards sh(resign ? "merge_bad_resigned" : "merge_bad");
    const std::string good = slurp(sh.parts[1]);
    auto lines = lines_of(good);
    std::string with_nan = lines[5];
    with_nan.replace(with_nan.rfind(','), std::string::npos, ",nan\n");
    std::string with_inf = lines[5];
    with_inf.replace(with_inf.rfind(','), std::string::npos, ",inf\n");
    std::string with_text = lines[5];
    with_text.replace(with_text.rfind(','), std::string::npos, ",0.5x\n");
    std::string short_row = lines[5].substr(0, lines[5].rfind(',')) + "\n";
    auto with = [&](const std::string& row) {
      auto l = lines;
      l[5] = row;
      return joined(l);
    };
    for (const std::string& bad :
         {std::string(), std::string("garbage\n"), std::string("\x01\x02\xff"), with(with_nan),
          with(with_inf), with(with_text), with(short_row), good.substr(0, good.size() - 1)}) {
      if (resign) {
        sh.replace_and_resign(1, bad);
      } else {
        put(sh.parts[1], bad);
      }
      const std::string msg = sh.merge_error();
      EXPECT_NE(msg.find(sh.parts[1]), std::string::npos) << msg;
    }
    if (resign) {
      sh.replace_and_resign(1, with(with_nan));
      EXPECT_NE(sh.merge_error().find("not a finite number"), std::string::npos);
    }
  }
}

TEST(Merge, RefusesRowsOutOfOrderOrTwiceEvenWithAMatchingChecksum) {
  for (bool eigenvalues : {false, true}) {
    Shards sh(eigenvalues ? "merge_order_eig" : "merge_order", eigenvalues);
    const auto lines = lines_of(slurp(sh.parts[1]));
    auto swapped = lines;
    std::swap(swapped[3], swapped[4]);
    auto twice = lines;
    twice[4] = twice[3];
    auto missing_last = lines;
    missing_last.pop_back();
    auto extra = lines;
    extra.push_back(lines.back());
    for (const auto& bad : {swapped, twice, missing_last, extra}) {
      sh.replace_and_resign(1, joined(bad));
      const std::string msg = sh.merge_error();
      EXPECT_NE(msg.find(sh.parts[1]), std::string::npos) << msg;
    }
    sh.replace_and_resign(1, joined(lines));  // the same bytes again: accepted
    merge_shards(sh.parts, sh.dir / "merged.csv");
    EXPECT_EQ(slurp(sh.dir / "merged.csv"), slurp(sh.dir / "whole.csv"));
  }
}

TEST(Merge, RefusesMalformedSidecarFieldsNamingFileAndField) {
  Shards sh("merge_fields");
  const nlohmann::json good = nlohmann::json::parse(slurp(sh.parts[1] + ".json"));
  struct Case {
    const char* field;
    std::function<void(nlohmann::json&)> change;
  };
  const std::vector<Case> cases = {
      {"shard", [](nlohmann::json& j) { j["shard"] = nullptr; }},
      {"shard", [](nlohmann::json& j) { j["shard"] = "1/3"; }},
      {"shard.count", [](nlohmann::json& j) { j["shard"]["count"] = "3"; }},
      {"shard.count", [](nlohmann::json& j) { j["shard"]["count"] = -3; }},
      {"shard.count", [](nlohmann::json& j) { j["shard"]["count"] = 0; }},             // parsed as unsigned
      {"shard.count", [](nlohmann::json& j) { j["shard"]["count"] = 4294967299LL; }},  // 3 as a 32-bit int
      {"shard.count", [](nlohmann::json& j) { j["shard"].erase("count"); }},
      {"shard.index", [](nlohmann::json& j) { j["shard"]["index"] = 3; }},
      {"shard.index", [](nlohmann::json& j) { j["shard"]["index"] = 1.0; }},
      {"shard.begin", [](nlohmann::json& j) { j["shard"]["begin"] = 70; }},
      {"configurations", [](nlohmann::json& j) { j["configurations"] = -216; }},
      {"configurations", [](nlohmann::json& j) { j["configurations"] = 1e30; }},
      {"configurations", [](nlohmann::json& j) { j["configurations"] = 18446744073709551615ULL; }},
      {"csv", [](nlohmann::json& j) { j.erase("csv"); }},
      {"csv.rows", [](nlohmann::json& j) { j["csv"]["rows"] = -1; }},
      {"csv.rows", [](nlohmann::json& j) { j["csv"]["rows"] = nullptr; }},
      {"csv.bytes", [](nlohmann::json& j) { j["csv"]["bytes"] = 9223372036854775808ULL; }},
      {"csv.fnv1a64", [](nlohmann::json& j) { j["csv"]["fnv1a64"] = 12345; }},
      {"csv.fnv1a64", [](nlohmann::json& j) { j["csv"]["fnv1a64"] = "XYZ"; }},
      {"columns", [](nlohmann::json& j) { j["columns"] = nullptr; }},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    c.change(j);
    put(sh.parts[1] + ".json", j.dump(2));
    const std::string msg = sh.merge_error();
    EXPECT_NE(msg.find(sh.parts[1] + ".json"), std::string::npos) << c.field << ": " << msg;
    EXPECT_NE(msg.find("'" + std::string(c.field) + "'"), std::string::npos) << c.field << ": " << msg;
  }
  put(sh.parts[1] + ".json", "{\"shard\": ");
  EXPECT_NE(sh.merge_error().find(sh.parts[1] + ".json"), std::string::npos);
  put(sh.parts[1] + ".json", good.dump(2) + "\n");
  merge_shards(sh.parts, sh.dir / "merged.csv");
  EXPECT_EQ(slurp(sh.dir / "merged.csv.json"), slurp(sh.dir / "whole.csv.json"));
}

TEST(Merge, ASingleShardZeroOfOneMergesToTheUnshardedRun) {
  ScratchDir dir("merge_one");
  SweepSpec s = small_sweep();
  run_sweep(s, dir / "whole.csv");
  s.sharded = true;  // --shard 0/1
  run_sweep(s, dir / "only.csv");
  merge_shards({dir / "only.csv"}, dir / "merged.csv");
  EXPECT_EQ(slurp(dir / "merged.csv"), slurp(dir / "whole.csv"));
  EXPECT_EQ(slurp(dir / "merged.csv.json"), slurp(dir / "whole.csv.json"));
}

}  // namespace
}  // namespace oilc

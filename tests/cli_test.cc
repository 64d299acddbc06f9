// End to end through the `oilc` binary: exit status 2 with the parameter named for bad input,
// no output file left behind, JSON that parses with the promised fields; outputs that are not
// regular files refused, merges that check their shards, 130 / 143 on SIGINT / SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "analysis/spectrum_routes.h"
#include "bench/bench.h"
#include "model/errors.h"
#include "sweeps/progress.h"
#include "sweeps/region.h"
#include "sweeps/threads.h"
#include "sweeps/work_cost.h"
#include "tests/sanitized_build.h"
#include "tests/test_support.h"

namespace {

using oilc::testing_support::Outcome;

// oilc with `args`, its stdout and stderr together; `env` prefixes assignments (e.g. "A=1 ").
Outcome run_env(const std::string& env, const std::string& args) {
  return oilc::testing_support::run_shell(env + std::string(OILC_BINARY) + " " + args + " 2>&1");
}

Outcome run(const std::string& args) { return run_env("", args); }

bool exists(const std::string& path) { return std::ifstream(path).good(); }

using oilc::testing_support::ScratchDir;

TEST(Cli, UnknownKeyIsRefusedWithExitTwoAndNoOutputFile) {
  const std::string csv = ::testing::TempDir() + "/oilc_cli_unknown.csv";
  std::remove(csv.c_str());
  const Outcome r = run("simulate --set walk.tss=0.9 --trajectory-csv " + csv);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("walk.tss"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(csv));
}

// An old key name (docs/configuration.md, "Old key names") runs as its key, with one note on
// stderr however often it is given; the JSON on stdout is the key's.
TEST(Cli, AnOldKeyNameRunsAsItsKeyWithOneNote) {
  ScratchDir dir("cli_old_key");
  std::ofstream(dir / "old.yaml") << "walk: {iterations: 2}\nilc: {kl_lateral: 0.4}\n";
  std::ofstream(dir / "new.yaml") << "walking: {iterations: 2}\nlearning: {kl_lateral: 0.4}\n";
  const auto stdout_of = [](const std::string& args) {
    return oilc::testing_support::run_shell(std::string(OILC_BINARY) + " " + args + " 2>/dev/null");
  };
  const Outcome both = run("simulate --json --config " + dir / "old.yaml" + " --set walk.iterations=2");
  EXPECT_EQ(both.status, 0) << both.out;
  size_t notes = 0;
  for (size_t at = both.out.find("`walk.iterations` is the old name of `walking.iterations`");
       at != std::string::npos; at = both.out.find("`walk.iterations` is the old name", at + 1))
    ++notes;
  EXPECT_EQ(notes, 1u) << both.out;
  EXPECT_NE(both.out.find("`ilc.kl_lateral` is the old name of `learning.kl_lateral`"), std::string::npos);
  const Outcome by_old = stdout_of("simulate --json --config " + dir / "old.yaml");
  const Outcome by_new = stdout_of("simulate --json --config " + dir / "new.yaml");
  EXPECT_EQ(by_old.status, 0);
  auto old_json = nlohmann::json::parse(by_old.out), new_json = nlohmann::json::parse(by_new.out);
  for (auto* j : {&old_json, &new_json}) j->erase("wall_time"), j->erase("real_time_factor");
  EXPECT_EQ(new_json["parameters"]["walking.iterations"], 2);
  EXPECT_EQ(old_json, new_json);
  const Outcome quiet = run("simulate --json --config " + dir / "new.yaml");
  EXPECT_EQ(quiet.out.find("note:"), std::string::npos) << quiet.out;
}

TEST(Cli, OutOfRangeValueNamesTheRange) {
  const Outcome r = run("simulate --set learning.kf_ss=7");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("learning.kf_ss"), std::string::npos);
  EXPECT_NE(r.out.find("[-2, 2]"), std::string::npos) << r.out;
}

TEST(Cli, SimulateJsonHasTheIterationErrors) {
  const Outcome r = run("simulate --json --set walking.iterations=3 --set disturbance.force_lateral=30");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["iterations"].size(), 3u);
  EXPECT_EQ(j["iterations"][0]["index"], 0);
  EXPECT_GT(j["iterations"][0]["e_m"].get<double>(), j["iterations"][2]["e_m"].get<double>());
  EXPECT_TRUE(j["iterations"][1].contains("e_c"));
}

// The trajectory CSV holds every row of the run and only those: with --decimation 1 one row per
// control tick (as many as the JSON's ticks), times on the 1 ms grid, every field a finite number,
// the largest |xi - xi_l| over the rows the run's own max_dcm_tracking_error (computed in the
// simulation loop, not from the file); with --decimation 10 exactly every tenth of those rows.
TEST(Cli, TrajectoryCsvIsWrittenWhole) {
  const ScratchDir dir("cli_traj");
  const std::string all = dir / "all.csv", tenth = dir / "tenth.csv";
  const std::string walk = "simulate --json --set walking.iterations=1 --set disturbance.force_lateral=30";
  const Outcome r = run(walk + " --trajectory-csv " + all + " --decimation 1");
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_EQ(run(walk + " --trajectory-csv " + tenth + " --decimation 10").status, 0);
  const auto j = nlohmann::json::parse(r.out);
  const long ticks = j["ticks"].get<long>();
  const double dt = j["parameters"]["sim.dt"].get<double>();
  ASSERT_GT(ticks, 1000);
  auto lines_of = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string bytes = ss.str();
    EXPECT_FALSE(bytes.empty());
    EXPECT_EQ(bytes.back(), '\n') << path;  // the last row is complete
    std::vector<std::string> lines;
    std::stringstream in(bytes);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  };
  const std::vector<std::string> rows = lines_of(all), decimated = lines_of(tenth);
  ASSERT_EQ(rows.front().substr(0, 10), "t,v_d_x,v_");
  ASSERT_EQ(static_cast<long>(rows.size()) - 1, ticks);
  double max_dcm = 0.0, t0 = 0.0;
  for (size_t i = 1; i < rows.size(); ++i) {
    std::vector<double> v;
    std::stringstream ss(rows[i]);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 25u) << "row " << i;
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << "row " << i;
    if (i == 1) t0 = v[0];
    EXPECT_NEAR(v[0], t0 + (i - 1) * dt, 1e-9) << "row " << i;
    // columns: t, v_d, v_l, v_c, v_m, xi_d, xi_l (16..18), xi (19..21), x
    max_dcm = std::max(max_dcm, std::sqrt(std::pow(v[19] - v[16], 2) + std::pow(v[20] - v[17], 2) +
                                          std::pow(v[21] - v[18], 2)));
  }
  const double reported = j["max_dcm_tracking_error"].get<double>();
  EXPECT_GT(reported, 1e-4);
  EXPECT_NEAR(max_dcm, reported, 1e-8 + 1e-6 * reported);  // the CSV prints 10 digits
  ASSERT_EQ(static_cast<long>(decimated.size()) - 1, (ticks + 9) / 10);
  EXPECT_EQ(decimated.front(), rows.front());
  for (size_t i = 1; i < decimated.size(); ++i) EXPECT_EQ(decimated[i], rows[1 + 10 * (i - 1)]) << i;
}

TEST(Cli, EigRefusesBadParametersByName) {
  for (const char* args : {"eig --t-iter 0", "eig --waypoints 0", "eig --kf nan", "eig --kl inf",
                           "eig --mode both", "fixed-point --t-iter -2"}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
  }
  EXPECT_NE(run("eig --t-iter 0").out.find("t-iter"), std::string::npos);
  EXPECT_NE(run("eig --kf nan").out.find("kf"), std::string::npos);
}

// NaN once meant "not given" and an empty value became 0: every real option of every command
// now refuses both by its flag (one validator, cli/model_options.cc).
TEST(Cli, NanInfinityAndEmptyValuesAreRefusedByTheirFlag) {
  ScratchDir dir("cli_finite");
  const std::string csv = dir / "s.csv";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"eig --kf-ds nan", "--kf-ds"},
      {"eig --kl-sagittal nan", "--kl-sagittal"},
      {"region --quiet --kf 0.5 --kl 1 --kl-sagittal nan", "--kl-sagittal"},
      {"locus --kf-ds nan", "--kf-ds"},
      {"boundary --kf 1 --kf-ds nan", "--kf-ds"},
      {"sweep --quiet --kl-sagittal nan --output " + csv, "--kl-sagittal"},
      {"fixed-point --kf-ds nan --no-simulation", "--kf-ds"},
      {"eig --kf ''", "--kf"},
      {"eig --waypoints ''", "--waypoints"},
      {"check --margin '' --gains " OILC_SOURCE_DIR "/examples/toro_gains.yaml", "--margin"},
      {"fixed-point --force-lateral ''", "--force-lateral"},
      {"locus --from ''", "--from"},
      {"boundary --kf ''", "--kf"},
      {"boundary --kl nan", "--kl"},
      {"eig --b inf", "--b"},
      {"fit --log x.csv --sigmas -inf", "--sigmas"},
      {"robust --gains x.yaml --scale-cap nan", "--scale-cap"},
  };
  for (const auto& [args, flag] : cases) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(flag + ":"), std::string::npos) << args << ": " << r.out;
  }
  EXPECT_TRUE(dir.entries().empty());
  // Not giving the option still means "equal to --kf / --kl".
  const Outcome given = run("eig --kf 0.8 --kl 1 --kf-ds 0.8 --json --no-norms");
  const Outcome absent = run("eig --kf 0.8 --kl 1 --json --no-norms");
  ASSERT_EQ(given.status, 0) << given.out;
  ASSERT_EQ(absent.status, 0) << absent.out;
  EXPECT_EQ(nlohmann::json::parse(given.out)["spectral_radius"],
            nlohmann::json::parse(absent.out)["spectral_radius"]);
}

TEST(Cli, EigJsonHasTheSpectrumFields) {
  const Outcome r = run("eig --waypoints 240 --t-iter 2.4 --kf 0.8 --kl 1 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"spectral_radius", "eigenvalues", "norm2", "transient_peak", "method"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["eigenvalues"].size(), 241u);
  EXPECT_EQ(j["eigenvalues"][0].size(), 2u);
  EXPECT_NE(j["method"].get<std::string>().find("poly"), std::string::npos);
  const Outcome dense =
      run("eig --waypoints 240 --t-iter 2.4 --kf 0.8 --kl 1 --json --method dense --no-norms");
  const auto jd = nlohmann::json::parse(dense.out);
  EXPECT_NEAR(jd["spectral_radius"].get<double>(), j["spectral_radius"].get<double>(), 1e-10);
}

TEST(Cli, FixedPointJsonComparesTheRoutes) {
  const Outcome r = run("fixed-point --waypoints 1 --t-iter 2.4 --kf 0.8 --kl 1 --force-lateral 30 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* route : {"closed_form", "lifted", "simulated"}) {
    ASSERT_TRUE(j[route].is_object()) << route;
    EXPECT_NEAR(j[route]["v_m"].get<double>(), j["lifted"]["v_m"].get<double>(), 1e-6) << route;
    EXPECT_NEAR(j[route]["v_c"].get<double>(), j["lifted"]["v_c"].get<double>(), 1e-6) << route;
  }
  const Outcome n4 = run("fixed-point --waypoints 4 --t-iter 2.4 --kf 0.8 --kl 1 --force-lateral 30 --json");
  EXPECT_TRUE(nlohmann::json::parse(n4.out)["closed_form"].is_null());  // N = 1 only
}

TEST(Cli, FixedPointOfADivergingIterationIsNotReportedAsConverged) {
  // k_f = 1, k_l = 2.3 at one waypoint: rho = 1.3.
  const Outcome text = run("fixed-point --kf 1 --kl 2.3");
  EXPECT_EQ(text.status, 1) << text.out;
  EXPECT_EQ(text.out.find("converged VRP offsets at the first waypoint"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("diverges"), std::string::npos) << text.out;
  const Outcome json = run("fixed-point --kf 1 --kl 2.3 --json");
  EXPECT_EQ(json.status, 1) << json.out;
  EXPECT_FALSE(nlohmann::json::parse(json.out)["converges"].get<bool>());
  const Outcome stable = run("fixed-point --kf 0.8 --kl 1 --no-simulation --json");
  ASSERT_EQ(stable.status, 0) << stable.out;
  EXPECT_TRUE(nlohmann::json::parse(stable.out)["converges"].get<bool>());
}

TEST(Cli, GainCheckAgreesWithEigAndBoundary) {
  OILC_RELEASE_ONLY("check, eig and boundary processes on the TORO gains");
  const std::string dir = OILC_SOURCE_DIR "/examples/";
  // The thesis's TORO gains (varying k_f, per-axis k_l): stable, exit 0.
  const Outcome toro = run("check --json --gains " + dir + "toro_gains.yaml");
  EXPECT_EQ(toro.status, 0) << toro.out;
  const auto jt = nlohmann::json::parse(toro.out.substr(toro.out.find('{')));  // after the estimate on stderr
  const Outcome eig =
      run("eig --json --no-norms --waypoints 240 --t-iter 2.4 --kf 1 --kf-ds 0.5 --kl 0.5 --kl-sagittal 1");
  EXPECT_NEAR(jt["spectral_radius"].get<double>(),
              nlohmann::json::parse(eig.out)["spectral_radius"].get<double>(), 1e-12);
  // Gains the rule |k_f - k_l| < 1 accepts but the true region rejects: exit 1, and boundary
  // places k_l = 1.999 outside the stable interval.
  const Outcome bad = run("check --json --gains " + dir + "rule_accepts_but_unstable.yaml");
  EXPECT_EQ(bad.status, 1) << bad.out;
  const auto jb = nlohmann::json::parse(bad.out);
  EXPECT_TRUE(jb["rule_kf_minus_kl_below_one"].get<bool>());
  EXPECT_GT(jb["spectral_radius"].get<double>(), 1.0);
  const auto jbd = nlohmann::json::parse(run("boundary --json --waypoints 240 --t-iter 2.4 --kf 1").out);
  EXPECT_LT(jbd["intervals"][0][1].get<double>(), 1.999);
  // A margin turns a pass into a fail; a bad file is exit 2 naming the key.
  EXPECT_EQ(run("check --gains " + dir + "toro_gains.yaml --margin 0.6").status, 1);
  const std::string bad_file = ::testing::TempDir() + "/oilc_bad_gains.yaml";
  std::ofstream(bad_file) << "walking: {dt_ilc: 0.007}\n";
  const Outcome b2 = run("check --gains " + bad_file);
  EXPECT_EQ(b2.status, 2);
  EXPECT_NE(b2.out.find("walking.dt_ilc"), std::string::npos);
  std::ofstream(bad_file) << "learning: {kl: 1}\n";
  EXPECT_EQ(run("check --gains " + bad_file).status, 2);  // unknown key
}

// ---- Output files, merge, signals and --threads, end to end.

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

const char* const kSmallSweep =
    "sweep --quiet --waypoints 1,2,60 --t-iter 0.2:2.4:0.4 --kf 0.5,1 --kl -0.5:2:0.5";

bool has_temporary(const ScratchDir& dir) {
  for (const auto& name : dir.entries()) {
    if (name.find(".tmp.") != std::string::npos || name.find(".old.") != std::string::npos) return true;
  }
  return false;
}

TEST(Cli, MergeRefusesAShardWhoseCsvDoesNotMatchItsSidecar) {
  ScratchDir dir("cli_merge");
  const std::string s[3] = {dir / "s0.csv", dir / "s1.csv", dir / "s2.csv"};
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(run(std::string(kSmallSweep) + " --shard " + std::to_string(i) + "/3 --output " + s[i]).status,
              0);
  }
  const std::string merge = "merge --output " + (dir / "m.csv") + " " + s[0] + " " + s[1] + " " + s[2];
  const std::string good = slurp(s[1]);
  std::string head30;
  std::istringstream in(good);
  std::string line;
  for (int k = 0; k < 30 && std::getline(in, line); ++k) head30 += line + "\n";
  for (const std::string& bad : {head30, slurp(s[0]), std::string(), std::string("garbage\n")}) {
    put(s[1], bad);
    const Outcome r = run(merge);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find(s[1]), std::string::npos) << r.out;
    EXPECT_FALSE(exists(dir / "m.csv"));
  }
  put(s[1], good);
  const std::string sidecar = slurp(s[1] + ".json");
  auto j = nlohmann::json::parse(sidecar);
  j["shard"] = nullptr;
  put(s[1] + ".json", j.dump());
  Outcome r = run(merge);
  EXPECT_EQ(r.status, 2) << r.out;  // was 3, a raw JSON exception
  EXPECT_NE(r.out.find(s[1] + ".json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'shard'"), std::string::npos) << r.out;
  j = nlohmann::json::parse(sidecar);
  j["shard"]["count"] = 4294967299LL;  // 3 once cast to a 32-bit int
  put(s[1] + ".json", j.dump());
  r = run(merge);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("'shard.count'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("got 4294967299"), std::string::npos) << r.out;  // not a negative count
  put(s[1] + ".json", sidecar);
  r = run(merge);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_FALSE(has_temporary(dir));
}

TEST(Cli, ShardZeroOfOneMergesIntoTheUnshardedRun) {
  ScratchDir dir("cli_shard01");
  ASSERT_EQ(run(std::string(kSmallSweep) + " --output " + (dir / "whole.csv")).status, 0);
  ASSERT_EQ(run(std::string(kSmallSweep) + " --shard 0/1 --output " + (dir / "only.csv")).status, 0);
  const Outcome r = run("merge --output " + (dir / "m.csv") + " " + (dir / "only.csv"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(dir / "m.csv"), slurp(dir / "whole.csv"));
  EXPECT_EQ(slurp(dir / "m.csv.json"), slurp(dir / "whole.csv.json"));
}

TEST(Cli, AnOutputThatIsNotARegularFileIsRefused) {
  ScratchDir dir("cli_output");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  ASSERT_EQ(::mkdir((dir / "folder").c_str(), 0700), 0);
  ASSERT_EQ(::symlink("fifo", (dir / "to_fifo").c_str()), 0);
  const auto before = dir.entries();
  for (const char* name : {"fifo", "folder", "to_fifo"}) {
    const std::string out = " --output " + (dir / name);
    for (const std::string& cmd :
         {std::string(kSmallSweep) + out, "region --quiet --kf 0.5,1 --kl 0:2:0.5 --waypoints 2" + out,
          "locus --waypoints 2 --steps 5" + out}) {
      const Outcome r = run(cmd);
      EXPECT_EQ(r.status, 2) << cmd << ": " << r.out;
      EXPECT_NE(r.out.find("--output"), std::string::npos) << cmd << ": " << r.out;
      EXPECT_NE(r.out.find(dir / name), std::string::npos) << cmd << ": " << r.out;
    }
  }
  EXPECT_EQ(dir.entries(), before);
  struct stat st;
  ASSERT_EQ(::lstat((dir / "fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(::lstat((dir / "to_fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

// A YAML input that is a FIFO (or a device) is refused by its option before it is opened: reading
// one would block until some writer came. `timeout` bounds the test should that ever regress.
TEST(Cli, AYamlInputThatIsNotARegularFileIsRefused) {
  ScratchDir dir("cli_yaml_fifo");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::string fifo = dir / "fifo";
  const std::pair<std::string, std::string> cases[] = {
      {"simulate --config " + fifo, "--config"},
      {"check --gains " + fifo, "--gains"},
      {"tune --gains " + fifo, "--gains"},
      {"prelearn build --samples " + fifo + " --output " + (dir / "db.json"), "--samples"},
  };
  for (const auto& [args, option] : cases) {
    const Outcome r = run_env("timeout 60 ", args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find("oilc: " + option + ": '" + fifo + "' is a FIFO, not a regular file"),
              std::string::npos)
        << args << ": " << r.out;
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"fifo"});
}

// An output that is the command's own input (by name, or through a link) is refused before any
// work, and the input is left as it was: a robust region over its gains file, a Pareto front
// over its gains file, a fit's uncertainty block over its log, a database over its sample set, a
// trajectory over its configuration.
TEST(Cli, AnOutputThatIsTheCommandsOwnInputIsRefusedAndTheInputKept) {
  ScratchDir dir("cli_output_input");
  const std::string uncertain = dir / "uncertain.yaml", gains = dir / "gains.yaml", log = dir / "log.csv",
                    samples = dir / "samples.yaml", config = dir / "config.yaml", link = dir / "link.yaml";
  oilc::testing_support::put(
      uncertain, oilc::testing_support::slurp(OILC_SOURCE_DIR "/examples/toro_gains_uncertain.yaml"));
  oilc::testing_support::put(gains,
                             oilc::testing_support::slurp(OILC_SOURCE_DIR "/examples/toro_gains.yaml"));
  oilc::testing_support::put(log, "t,xi_x,xi_y,v_x,v_y\n0,0,0,0,0\n");
  oilc::testing_support::put(samples, "samples:\n  - {label: a, walking.t_ss: 0.9}\n");
  oilc::testing_support::put(config, "walking:\n  iterations: 2\n");
  ASSERT_EQ(::symlink("gains.yaml", link.c_str()), 0);
  const std::pair<std::string, std::string> cases[] = {
      {"region --quiet --robust " + uncertain + " --kf 0:1:0.5 --kl 0:1:0.5 --output " + uncertain,
       "--output"},
      {"tune --gains " + gains + " --objective pareto --points 2 --output " + gains, "--output"},
      {"tune --gains " + gains + " --objective pareto --points 2 --output " + link, "--output"},
      {"fit --log " + log + " --stage both --uncertainty-out " + log, "--uncertainty-out"},
      {"prelearn build --quiet --samples " + samples + " --output " + samples, "--output"},
      {"simulate --quiet --config " + config + " --trajectory-csv " + config, "--trajectory-csv"},
  };
  const auto before = dir.entries();
  for (const std::string& f : {uncertain, gains, log, samples, config}) {
    const std::string bytes = oilc::testing_support::slurp(f);
    for (const auto& [args, option] : cases) {
      if (args.find(f) == std::string::npos) continue;
      const Outcome r = run(args);
      EXPECT_EQ(r.status, 2) << args << ": " << r.out;
      EXPECT_NE(r.out.find("oilc: " + option + ": "), std::string::npos) << args << ": " << r.out;
      EXPECT_NE(r.out.find("is the input"), std::string::npos) << args << ": " << r.out;
      EXPECT_EQ(oilc::testing_support::slurp(f), bytes) << args;
    }
  }
  EXPECT_EQ(dir.entries(), before);
}

TEST(Cli, AnOutputSymlinkIsWrittenThroughAndKept) {
  ScratchDir dir("cli_symlink");
  ASSERT_EQ(run(std::string(kSmallSweep) + " --output " + (dir / "direct.csv")).status, 0);
  put(dir / "target.csv", "old\n");
  ASSERT_EQ(::symlink("target.csv", (dir / "link.csv").c_str()), 0);
  const Outcome r = run(std::string(kSmallSweep) + " --output " + (dir / "link.csv"));
  ASSERT_EQ(r.status, 0) << r.out;
  struct stat st;
  ASSERT_EQ(::lstat((dir / "link.csv").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(slurp(dir / "target.csv"), slurp(dir / "direct.csv"));
  EXPECT_FALSE(has_temporary(dir));
}

TEST(Cli, TheOldCsvStaysWhenItsSidecarCannotBeWritten) {
  ScratchDir dir("cli_pair");
  put(dir / "out.csv", "previous csv\n");
  ASSERT_EQ(::mkdir((dir / "out.csv.json").c_str(), 0700), 0);
  for (const std::string& cmd :
       {std::string(kSmallSweep), std::string("region --quiet --kf 0.5,1 --kl 0:2:0.5 --waypoints 2"),
        std::string("locus --waypoints 2 --steps 5")}) {
    const Outcome r = run(cmd + " --output " + (dir / "out.csv"));
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("out.csv.json"), std::string::npos) << r.out;
    EXPECT_EQ(slurp(dir / "out.csv"), "previous csv\n") << cmd;
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.csv", "out.csv.json"})) << cmd;
  }
}

TEST(Cli, NegativeThreadsAreRefused) {
  ScratchDir dir("cli_threads");
  for (const std::string& cmd : {std::string(kSmallSweep) + " --output " + (dir / "t.csv") + " --threads -1",
                                 std::string("region --quiet --kf 0.5 --kl 1 --threads -2"),
                                 std::string("bench --quick --no-numpy --threads -1")}) {
    const Outcome r = run(cmd);
    EXPECT_EQ(r.status, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("--threads"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("[0, 1024]"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(dir.entries().empty());
}

// Starts `oilc ARGS` with SIGINT and SIGTERM at their defaults; its pid.
pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string binary = OILC_BINARY;
  argv.push_back(binary.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), nullptr, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

TEST(Cli, SigtermAndSigintDuringASweepRemoveTheTemporary) {
  for (const auto& [sig, status] : {std::pair<int, int>{SIGTERM, 143}, std::pair<int, int>{SIGINT, 130}}) {
    ScratchDir dir("cli_signal");
    put(dir / "out.csv", "previous csv\n");
    put(dir / "out.csv.json", "{}\n");
    // About 24 million configurations: minutes of work, stopped as soon as the temporary exists.
    const pid_t pid =
        spawn({"sweep", "--quiet", "--force", "--threads", "1", "--waypoints", "240", "--t-iter",
               "0.01:2.4:0.00001", "--kf", "0:1:0.01", "--kl", "1", "--output", dir / "out.csv"});
    ASSERT_GT(pid, 0);
    bool started = false;
    for (int k = 0; k < 6000 && !started; ++k) {
      started = has_temporary(dir);
      if (!started) ::usleep(10000);
    }
    ASSERT_TRUE(started) << "no temporary appeared";
    ASSERT_EQ(::kill(pid, sig), 0);
    int rc = 0;
    ASSERT_EQ(::waitpid(pid, &rc, 0), pid);
    ASSERT_TRUE(WIFEXITED(rc)) << "ended by signal " << (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
    EXPECT_EQ(WEXITSTATUS(rc), status);
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.csv", "out.csv.json"}));
    EXPECT_EQ(slurp(dir / "out.csv"), "previous csv\n");
    EXPECT_EQ(slurp(dir / "out.csv.json"), "{}\n");
  }
}

// A small gains file (n = 12) for the robustness commands, with an optional extra block.
std::string write_gains(const std::string& name, const std::string& extra) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path)
      << "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
         "learning: {kf_ss: 1.0, kf_ds: 1.0, kl_sagittal: 1.6, kl_lateral: 1.6, mode: measured}\n"
      << extra;
  return path;
}

TEST(Cli, CheckWithAnUncertaintyBoxFailsWhereTheNominalPlantPasses) {
  const std::string plain = write_gains("oilc_cli_plain.yaml", "");
  const std::string boxed = write_gains("oilc_cli_boxed.yaml",
                                        "uncertainty: {actuation_lag: [0, 0.06], mass_error: [-0.1, 0.1]}\n");
  EXPECT_EQ(run("check --gains " + plain).status, 0);
  const Outcome r = run("check --json --gains " + boxed);
  ASSERT_EQ(r.status, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["spectral_radius"].get<double>(), 1.0);
  const double worst = j["worst_spectral_radius"].get<double>();
  EXPECT_GT(worst, 1.0);
  // A second route to the worst point: oilc eig with the same timing, gains and errors.
  const auto& w = j["worst_point"];
  std::ostringstream args;
  args.precision(17);
  args << "eig --json --no-norms --waypoints 12 --t-iter 0.6 --kf 1 --kl 1.6 --mass-error "
       << w["mass_error"].get<double>() << " --height-error " << w["height_error"].get<double>()
       << " --actuation-lag " << w["actuation_lag"].get<double>();
  const Outcome e = run(args.str());
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NEAR(nlohmann::json::parse(e.out)["spectral_radius"].get<double>(), worst, 1e-12);
}

TEST(Cli, RobustReportsTheWorstCaseTheMarginScaleAndTheSensitivities) {
  const std::string boxed = write_gains("oilc_cli_robust.yaml",
                                        "uncertainty: {actuation_lag: [0, 0.01], mass_error: [-0.1, 0.1]}\n");
  const Outcome r = run("robust --json --quiet --gains " + boxed);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"worst_spectral_radius", "worst_point", "nominal_spectral_radius", "margin_scale",
                          "sensitivities", "uncertainty", "search", "model"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GE(j["worst_spectral_radius"].get<double>(), j["nominal_spectral_radius"].get<double>());
  EXPECT_LT(j["worst_spectral_radius"].get<double>(), 1.0);
  EXPECT_GT(j["margin_scale"].get<double>(), 1.0);             // the box itself is stable
  EXPECT_TRUE(j["sensitivities"]["delay_samples"].is_null());  // continuous time
  EXPECT_GT(j["sensitivities"]["actuation_lag"].get<double>(), 0.0);
}

TEST(Cli, TunedLinesPastedIntoTheGainsFileGiveCheckTheTunedRhoPerAxis) {
  // Per-axis gains: the sagittal k_l = 1 and the lateral 0.3 are two loops; tune the lateral.
  const std::string head =
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
      "uncertainty: {mass_error: [-0.1, 0.2], actuation_lag: [0, 0.01]}\n"
      "learning:\n  kf_ss: 1.0\n  kf_ds: 0.5\n  kl_sagittal: 1.0\n  mode: commanded\n";
  const std::string file = ::testing::TempDir() + "/oilc_cli_axis.yaml";
  put(file, head + "  kl_lateral: 0.3\n");
  const Outcome text = run("tune --quiet --axis lateral --max-evaluations 40 --gains " + file);
  ASSERT_EQ(text.status, 0) << text.out;
  // The printed lines, as a user would paste them under learning:.
  const std::string marker = "    learning:\n";
  const size_t at = text.out.find(marker);
  ASSERT_NE(at, std::string::npos) << text.out;
  std::istringstream lines(text.out.substr(at + marker.size()));
  std::string line, pasted;
  while (std::getline(lines, line) && line.rfind("      ", 0) == 0) pasted += "  " + line.substr(6) + "\n";
  ASSERT_EQ(pasted.rfind("  kl_lateral: ", 0), 0u) << pasted;  // only the tuned key
  const std::string tuned = ::testing::TempDir() + "/oilc_cli_axis_tuned.yaml";
  put(tuned, head + pasted);

  const Outcome json = run("tune --quiet --json --axis lateral --max-evaluations 40 --gains " + file);
  ASSERT_EQ(json.status, 0) << json.out;
  const auto t = nlohmann::json::parse(json.out);
  EXPECT_EQ(t["objective_axis"], "lateral");
  const Outcome c = run("check --json --gains " + tuned);
  ASSERT_EQ(c.status, 0) << c.out;
  const auto j = nlohmann::json::parse(c.out);
  ASSERT_EQ(j["axes"].size(), 2u);
  EXPECT_EQ(j["axes"][1]["axis"], "lateral");
  EXPECT_EQ(j["axes"][1]["kl"].get<double>(), t["gains_file"]["learning.kl_lateral"].get<double>());
  // The tuned axis's worst case is the tune's objective; the sagittal axis kept k_l = 1.
  EXPECT_NEAR(j["axes"][1]["worst_spectral_radius"].get<double>(), t["worst_spectral_radius"].get<double>(),
              1e-12);
  EXPECT_EQ(j["axes"][0]["kl"].get<double>(), 1.0);
  const double sagittal = std::max(j["axes"][0]["spectral_radius"].get<double>(),
                                   j["axes"][0]["worst_spectral_radius"].get<double>());
  const double lateral = std::max(j["axes"][1]["spectral_radius"].get<double>(),
                                  j["axes"][1]["worst_spectral_radius"].get<double>());
  EXPECT_EQ(j["deciding_axis"], sagittal >= lateral ? "sagittal" : "lateral");
  EXPECT_EQ(j["deciding_axis"], t["deciding_axis"]);
  EXPECT_NEAR(j["worst_spectral_radius"].get<double>(), std::max(sagittal, lateral), 1e-12);
  // robust says the same per axis.
  const Outcome r = run("robust --json --quiet --gains " + tuned);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rj = nlohmann::json::parse(r.out);
  EXPECT_EQ(rj["axes"], j["axes"]);
  EXPECT_EQ(rj["deciding_axis"], j["deciding_axis"]);
}

TEST(Cli, RobustAndCheckRefuseBadBoxesByTheirKeys) {
  struct Case {
    std::string extra, named;
  };
  const Case cases[] = {
      {"", "--gains"},  // robust needs a box
      {"uncertainty: {mass_error: [0.3, 0.1]}\n", "uncertainty.mass_error"},
      {"uncertainty: {mass_error: [-0.1, 5]}\n", "uncertainty.mass_error"},
      {"uncertainty: {delay_samples: [0, 2]}\n", "uncertainty.delay_samples"},
      {"uncertainty: {delay_samples: [0, 1.5]}\ncontrol: {sample_time: 0.001}\n",
       "uncertainty.delay_samples"},
      {"model: {delay_samples: 2}\n", "model.delay_samples"},
      {"control: {sample_time: 0.003}\n", "control.sample_time"},
      {"uncertainty: {actuation_lag: [0, nan]}\n", "uncertainty.actuation_lag"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = write_gains("oilc_cli_badbox_" + std::to_string(i++) + ".yaml", c.extra);
    const Outcome r = run("robust --quiet --gains " + path);
    EXPECT_EQ(r.status, 2) << c.extra << r.out;
    EXPECT_NE(r.out.find(c.named), std::string::npos) << c.extra << r.out;
  }
  const Outcome grid = run("robust --grid 1 --gains " +
                           write_gains("oilc_cli_grid.yaml", "uncertainty: {mass_error: [0, 0.1]}\n"));
  EXPECT_EQ(grid.status, 2);
  EXPECT_NE(grid.out.find("--grid"), std::string::npos) << grid.out;
}

TEST(Cli, FitRefusesWhatItCannotFitWithExitTwo) {
  ScratchDir dir("cli_fit");
  const std::string log = dir / "walk.csv";
  ASSERT_EQ(
      run("simulate --set walking.iterations=1 --set disturbance.force_lateral=30 --trajectory-csv " + log)
          .status,
      0);
  const Outcome ok = run("fit --log " + log + " --json");
  ASSERT_EQ(ok.status, 0) << ok.out;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_NEAR(j["b"].get<double>(), 0.3112, 0.002);
  const Outcome b = run("fit --log " + log + " --b-initial 1e5");
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("--b-initial: must lie in [0.05, 2] s"), std::string::npos) << b.out;
  const std::string huge = dir / "huge.csv";
  {
    std::ofstream f(huge);
    f << "t,v_c_x,v_c_y,xi_x,xi_y\n";
    for (int i = 0; i < 100; ++i) f << i * 1e-3 << ",0," << 0.01 * (i / 20) << ",0,1e300\n";
  }
  const Outcome h = run("fit --log " + huge);
  EXPECT_EQ(h.status, 2) << h.out;
  EXPECT_NE(h.out.find("--log: '" + huge + "'"), std::string::npos) << h.out;
  EXPECT_EQ(h.out.find("inf"), std::string::npos) << h.out;
}

TEST(Cli, FitWritesAnUncertaintyBlockThatCheckReads) {
  ScratchDir dir("cli_fit_plant");
  const std::string log = dir / "walk.csv", block = dir / "uncertainty.yaml", gains = dir / "gains.yaml";
  ASSERT_EQ(
      run("simulate --set walking.iterations=2 --set disturbance.force_lateral=30 --set model.mass_error=0.1 "
          "--set model.actuation_lag=0.02 --set model.delay_samples=2 --trajectory-csv " +
          log)
          .status,
      0);
  const Outcome r = run("fit --log " + log + " --json --uncertainty-out " + block);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"b", "d", "rms", "samples", "kappa", "kappa_std", "actuation_lag",
                          "actuation_lag_std", "delay_samples", "mass_error_equivalent", "units"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["delay_samples"], 2);
  EXPECT_NEAR(j["mass_error_equivalent"].get<double>(), 0.1, 1e-6);
  EXPECT_EQ(j["units"]["actuation_lag"], "s");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"uncertainty.yaml", "walk.csv"}));  // no temporary left
  {
    std::ofstream g(gains);
    g << std::ifstream(std::string(OILC_SOURCE_DIR) + "/examples/toro_gains.yaml").rdbuf()
      << std::ifstream(block).rdbuf();
  }
  // The block is the fit's estimates +- 3 of its standard deviations: kappa +- 3 sigma as a mass
  // error 1 / kappa - 1 (exact), the lag as the image of its coefficient's interval (to first order
  // lag +- 3 sigma_lag), the delay the fitted integer, the log's period as the control's; and it
  // holds the plant the log was simulated with (mass error 0.1, lag 20 ms, 2 samples).
  std::map<std::string, std::pair<double, double>> range;
  double sample_time = 0.0;
  {
    std::ifstream in(block);
    for (std::string line; std::getline(in, line);) {
      const size_t colon = line.find(':'), open = line.find('['), comma = line.find(','),
                   close = line.find(']');
      if (line.rfind("  sample_time:", 0) == 0) sample_time = std::stod(line.substr(colon + 1));
      if (open == std::string::npos || line[0] == '#') continue;
      range[line.substr(2, colon - 2)] = {std::stod(line.substr(open + 1, comma - open - 1)),
                                          std::stod(line.substr(comma + 1, close - comma - 1))};
    }
  }
  ASSERT_EQ(range.size(), 4u);
  const double kappa = j["kappa"].get<double>(), ks = j["kappa_std"].get<double>();
  EXPECT_NEAR(range["mass_error"].first, 1.0 / (kappa + 3.0 * ks) - 1.0, 1e-15);
  EXPECT_NEAR(range["mass_error"].second, 1.0 / (kappa - 3.0 * ks) - 1.0, 1e-15);
  const double lag = j["actuation_lag"].get<double>(), ls = j["actuation_lag_std"].get<double>();
  ASSERT_GT(ls, 0.0);
  const double width = range["actuation_lag"].second - range["actuation_lag"].first;
  EXPECT_NEAR(width, 6.0 * ls, 0.02 * width);
  EXPECT_NEAR(0.5 * (range["actuation_lag"].first + range["actuation_lag"].second), lag, 0.02 * width);
  EXPECT_EQ(range["height_error"], (std::pair<double, double>{0.0, 0.0}));
  EXPECT_EQ(range["delay_samples"], (std::pair<double, double>{2.0, 2.0}));
  EXPECT_EQ(sample_time, j["dt"].get<double>());
  EXPECT_LE(range["mass_error"].first, 0.1);
  EXPECT_GE(range["mass_error"].second, 0.1);
  EXPECT_LE(range["actuation_lag"].first, 0.02);
  EXPECT_GE(range["actuation_lag"].second, 0.02);
  // check reads that box: its JSON states the same ranges.
  const Outcome c = oilc::testing_support::run_shell(std::string(OILC_BINARY) + " check --json --gains " +
                                                     gains + " 2>/dev/null");
  ASSERT_NE(c.status, 2) << c.out;
  const auto jc = nlohmann::json::parse(c.out);
  for (const char* key : {"mass_error", "height_error", "actuation_lag", "delay_samples"}) {
    EXPECT_EQ(jc["uncertainty"][key][0].get<double>(), range[key].first) << key;
    EXPECT_EQ(jc["uncertainty"][key][1].get<double>(), range[key].second) << key;
  }
  // The plant stage needs the CoM; the DCM stage alone does not.
  const std::string dcm_only = dir / "dcm.csv";
  {
    std::ofstream f(dcm_only);
    std::ifstream in(log);
    std::string line;
    std::getline(in, line);
    f << "t,v_c_x,v_c_y,xi_x,xi_y\n";
    // columns of the simulator's CSV: t, v_d (3), v_l (3), v_c (3), v_m (3), xi_d (3), xi_l (3), xi (3), x
    // (3)
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      f << cells[0] << ',' << cells[7] << ',' << cells[8] << ',' << cells[19] << ',' << cells[20] << '\n';
    }
  }
  const Outcome plant = run("fit --log " + dcm_only);
  EXPECT_EQ(plant.status, 2);
  EXPECT_NE(plant.out.find("has no columns x_x, x_y"), std::string::npos) << plant.out;
  EXPECT_EQ(run("fit --stage dcm --log " + dcm_only).status, 0);
}

// `bench --python X` ran "X script file 2>&1" through a shell; now X is one program, run with an
// argument vector, and its exit status is checked.
TEST(Bench, ThePythonProgramRunsWithoutAShell) {
  ScratchDir dir("cli_bench");
  const std::string marker = dir / "marker";
  const oilc::ProgramOutput injected = oilc::run_program({"touch " + marker + "; true", "script", "file"});
  EXPECT_EQ(injected.status, -1);
  EXPECT_NE(injected.error.find("cannot run"), std::string::npos) << injected.error;
  EXPECT_FALSE(exists(marker));
  const oilc::ProgramOutput failed = oilc::run_program({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(failed.status, 3);
  EXPECT_TRUE(failed.error.empty()) << failed.error;
  EXPECT_NE(failed.output.find("out"), std::string::npos);
  EXPECT_NE(failed.output.find("err"), std::string::npos);
  const oilc::ProgramOutput literal = oilc::run_program({"/bin/echo", "a;b", "$HOME"});
  EXPECT_EQ(literal.status, 0);
  EXPECT_EQ(literal.output, "a;b $HOME\n");
}

// Gains and configuration files: a directory, a complex key, a missing file, an empty gains file
// are bad input (exit 2) naming the option that gave the file, never an exception text (exit 3).
TEST(Cli, BadFilesAreRefusedByTheOptionThatGaveThem) {
  ScratchDir dir("cli_files");
  std::ofstream(dir / "complex.yaml") << "{[a]: 1}\n";
  std::ofstream(dir / "empty.yaml") << "";
  std::ofstream(dir / "dup.yaml") << "learning:\n  kf_ss: 1\nlearning.kf_ss: 0.5\n";
  const std::string missing = dir / "missing.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"check --gains " + dir.path(), "--gains:"},
      {"simulate --config " + dir.path(), "--config:"},
      {"check --gains " + (dir / "complex.yaml"), "--gains:"},
      {"check --gains " + missing, "--gains:"},
      {"tune --gains " + missing, "--gains:"},
      {"robust --gains " + missing, "--gains:"},
      {"region --quiet --kf 1 --kl 0,1 --robust " + missing, "--robust:"},
      {"check --gains " + (dir / "empty.yaml"), "--gains:"},
      {"check --gains " + (dir / "dup.yaml"), "learning.kf_ss:"},
  };
  for (const auto& [args, name] : cases) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind("oilc: " + name, 0), 0u) << args << ": " << r.out;
  }
  // An empty configuration is every default.
  EXPECT_EQ(run("simulate --set walking.iterations=1 --config " + (dir / "empty.yaml")).status, 0);
}

// tune validated its ranges and timings inside NLopt's objective (exit 3, "NLopt ... invalid
// argument"); check suggested --method poly, an option it does not have.
TEST(Cli, TuneAndCheckRefuseWhatTheyCannotComputeByName) {
  const std::string gains = OILC_SOURCE_DIR "/examples/toro_gains.yaml";  // k_f 1 in SS, 0.5 in DS
  for (const auto& [args, prefix] : std::vector<std::pair<std::string, std::string>>{
           {"tune --gains " + gains + " --kl-range -1e7:1e7", "oilc: --kl-range: must lie within [-5, 5]"},
           {"tune --gains " + gains + " --tune kf-ds --kf-ds-range 0:3",
            "oilc: --kf-ds-range: must lie within [-2, 2]"},
           {"tune --gains " + gains + " --t-iter 200",
            "oilc: --t-iter: T_iter = 200 s"}}) {  // T_iter / b > 575
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    // The first line may be the work estimate (stderr, before the work).
    EXPECT_TRUE(r.out.rfind(prefix, 0) == 0 || r.out.find("\n" + prefix) != std::string::npos)
        << args << ": " << r.out;
    EXPECT_EQ(r.out.find("NLopt"), std::string::npos) << r.out;
  }
  ScratchDir dir("cli_check_big");
  std::ofstream(dir / "big.yaml") << "walking: {t_ss: 9, t_ds: 3, dt_ilc: 0.001}\nlearning: {kf_ds: 0.5}\n";
  // 24000 waypoints with k_f varying: too large for the dense route, checked matrix-free.
  const Outcome big = run("check --gains " + (dir / "big.yaml"));
  EXPECT_EQ(big.status, 0) << big.out;
  EXPECT_NE(big.out.find("n = 24000, T_iter = 24 s, arnoldi"), std::string::npos) << big.out;

  // Measured-error learning under a lag at n = 480 is slow to contract (rho 0.994): the dense
  // eigenvalues fit, the 400 powers of the transient search do not. The refusal names the
  // option that bounds them, and the check without the norms runs.
  std::ofstream(dir / "lag.yaml") << "walking: {t_ss: 0.9, t_ds: 0.3, dt_ilc: 0.005}\n"
                                     "model: {actuation_lag: 0.015}\n"
                                     "learning: {kf_ds: 0.5, kl_lateral: 0.5, mode: measured}\n";
  const Outcome powers = run("check --gains " + (dir / "lag.yaml"));
  EXPECT_EQ(powers.status, 2) << powers.out;
  EXPECT_EQ(powers.out.rfind("oilc: --max-power: this needs about", 0), 0u) << powers.out;
  EXPECT_NE(powers.out.find("the transient search of 400 powers: --max-power lowers it, --no-norms skips it"),
            std::string::npos)
      << powers.out;
  const Outcome without = run("check --no-norms --json --gains " + (dir / "lag.yaml"));
  ASSERT_EQ(without.status, 0) << without.out;
  const auto j = nlohmann::json::parse(without.out);
  EXPECT_TRUE(j["norm2"].is_null());
  EXPECT_GT(j["spectral_radius"].get<double>(), 0.99);
  EXPECT_EQ(run("check --no-norms --max-power 10 --gains " + (dir / "lag.yaml")).status, 2);
}

// Each refusal names what the user typed, in its units: not the derived T_iter for --t, not the
// simulator's keys for fixed-point's flags, degrees for --turn-angle.
TEST(Cli, MessagesNameTheFlagAsTypedAndItsRange) {
  ScratchDir dir("cli_names");
  const std::string out = " --output " + (dir / "s.csv");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sweep --quiet --t -1" + out, "oilc: --t: must be > 0 s, got -1"},
      {"sweep --quiet --t 0.01 --t-iter 2.4" + out, "oilc: --t-iter excludes --t"},
      {"sweep --quiet --waypoints 100000001" + out,
       "oilc: --waypoints: must be an integer in [1, 100000000]"},
      {"fixed-point --t-iter 1e300",
       "oilc: --t-iter: the closed-loop simulation needs T_iter / waypoints in [0.0001, 10] s"},
      {"fixed-point --mass 1e-300", "oilc: --mass: must lie in [1, 1000] kg"},
      {"eig --turn-angle 181", "oilc: --turn-angle: must lie in [-180, 180] deg, got 181"},
  };
  for (const auto& [args, prefix] : cases) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << args << ": " << r.out;
  }
  EXPECT_TRUE(dir.entries().empty());
  // One k_l value is a map of one column, not a "range: needs FROM < TO" error.
  const Outcome column = run("region --quiet --kf 0:1:0.5 --kl 1 --json");
  ASSERT_EQ(column.status, 0) << column.out;
  EXPECT_EQ(nlohmann::json::parse(column.out)["cells"], 3);
}

// Long work is refused before it starts unless --force (the cases of issue 9), by the
// parameter that makes it large, with the limit and the way out named; no file is written.
// Even with --force, the dense route refuses a matrix that cannot fit in memory; the refusal
// names the option as typed (the library says "waypoints"), exit 2.
TEST(Cli, AMemoryRefusalNamesTheOptionAsTyped) {
  const Outcome r = run("eig --waypoints 20000 --method dense --no-norms --force");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("oilc: --waypoints: the dense route for a 20001 x 20001 iteration matrix needs"),
            std::string::npos)
      << r.out;
}

TEST(Cli, WorkBeyondTheLimitsIsRefusedUnlessForced) {
  ScratchDir dir("cli_limits");
  std::ofstream(dir / "fine.yaml")
      << "walking: {t_ss: 0.9, t_ds: 0.3, dt_ilc: 0.001}\nlearning: {kf_ds: 0.5}\n";
  const std::string gains = OILC_SOURCE_DIR "/examples/toro_gains.yaml";  // k_f 0.5 in DS: the dense route
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"eig --waypoints 5000 --method dense --no-norms", "oilc: --waypoints: this needs about"},
      // The eigenvalues alone fit (about 108 s), but not with ||A||_2 and one power: fewer powers
      // would not help, so the size is named (and --no-norms in the hint).
      {"eig --waypoints 3000 --method dense", "oilc: --waypoints: this needs about"},
      {"tune --gains " + gains + " --t-iter 0.01:2.4:0.01", "oilc: --t-iter: this needs about"},
      {"locus --steps 10000000 --output " + (dir / "l.csv"), "oilc: --steps: this needs about"},
      {"sweep --quiet --t-iter 0.01:2.4:0.00001 --kf 0:1:0.01 --output " + (dir / "s.csv"),
       "oilc: --output: this needs about"},
      {"simulate --set walking.iterations=100000 --set sim.dt=1e-5",
       "oilc: walking.iterations: this needs about"},
      {"simulate --set walking.iterations=3000 --trajectory-csv " + (dir / "t.csv"),
       "oilc: walking.iterations: this needs about"},
  };
  for (const auto& [args, prefix] : cases) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << args << ": " << r.out;
    EXPECT_NE(r.out.find("--force runs it anyway"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("more than the limit of"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(dir.entries() == std::vector<std::string>{"fine.yaml"});
  EXPECT_NE(run("eig --waypoints 3000 --method dense")
                .out.find("||A||_2 and the powers do not: --no-norms skips them"),
            std::string::npos);
  // Large work that a fast route can do is routed there, not refused: the check with
  // dt_ilc = 1 ms and k_f 0.5 in DS (n = 2400, no polynomial) runs matrix-free.
  const Outcome routed = run("check --gains " + (dir / "fine.yaml"));
  EXPECT_EQ(routed.status, 0) << routed.out;
  EXPECT_NE(routed.out.find("n = 2400, T_iter = 2.4 s, arnoldi"), std::string::npos) << routed.out;
  // Below the limits nothing changes: the thesis's defaults run without --force.
  EXPECT_EQ(run("eig --no-norms").status, 0);
  EXPECT_EQ(run("check --gains " + gains).status, 0);
}

TEST(Cli, ATuneRefusalNamesWhatItsCostGrowsWith) {
  // One timing: the evaluations (each over the box's quick grid) make the cost; several: they too.
  const std::string tiny = "OILC_LIMIT_SECONDS=1e-9 ", gains = OILC_SOURCE_DIR "/examples/toro_gains.yaml";
  Outcome r = run_env(tiny, "tune --gains " + gains);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.rfind("oilc: --max-evaluations: this needs about", 0), 0u) << r.out;
  r = run_env(tiny, "tune --gains " + gains + " --t-iter 1.8,2.4");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.rfind("oilc: --t-iter: this needs about", 0), 0u) << r.out;
  r = run_env(tiny, "tune --gains " + gains + " --objective pareto --points 3");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.rfind("oilc: --points: this needs about", 0), 0u) << r.out;
}

TEST(Cli, ForceRunsWhatATinyLimitRefuses) {
  ScratchDir dir("cli_force");
  const std::string tiny = "OILC_LIMIT_SECONDS=1e-9 ";
  Outcome r = run_env(tiny, "eig --waypoints 24 --no-norms --json");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out.rfind("oilc: --waypoints: this needs about", 0), 0u) << r.out;
  r = run_env(tiny, "eig --waypoints 24 --no-norms --json --force");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("over the limit, run because of --force"), std::string::npos) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out.substr(r.out.find('{')))["eigenvalues"].size(), 25u);
  // An output limit: refused without a file, written whole with --force.
  const std::string csv = dir / "l.csv";
  r = run_env("OILC_LIMIT_OUTPUT_BYTES=1000 ", "locus --waypoints 4 --steps 50 --output " + csv);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("of output, more than the limit of"), std::string::npos) << r.out;
  EXPECT_TRUE(dir.entries().empty());
  r = run_env("OILC_LIMIT_OUTPUT_BYTES=1000 ", "locus --waypoints 4 --steps 50 --force --output " + csv);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("over the limit, run because of --force"), std::string::npos) << r.out;
  EXPECT_GT(slurp(csv).size(), 1000u);
  // The limit variables are input too.
  r = run_env("OILC_LIMIT_SECONDS=nan ", "eig --waypoints 24");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out.rfind("oilc: OILC_LIMIT_SECONDS:", 0), 0u) << r.out;
}

// The cost model: d^3 for the dense route, linear in n for the polynomial route, the
// transient peak by its powers; and the estimate is what refuses, not a timer.
TEST(WorkEstimate, ScalesWithTheRouteItCounts) {
  oilc::IterationModel m;
  m.n = 500;
  const double dense500 = oilc::spectrum_cost(m, oilc::SpectrumMethod::kDense).flops;
  m.n = 1000;
  const double dense1000 = oilc::spectrum_cost(m, oilc::SpectrumMethod::kDense).flops;
  EXPECT_NEAR(dense1000 / dense500, std::pow(1001.0 / 501.0, 3), 1e-9);
  const double poly1000 = oilc::spectrum_cost(m).flops;
  m.n = 4000;
  EXPECT_NEAR(oilc::spectrum_cost(m).flops / poly1000, 4.0, 1e-12);
  m.n = 240;
  m.kf_ds = 0.5;  // varying k_f: auto takes the dense route
  EXPECT_EQ(oilc::spectrum_cost(m).flops, oilc::spectrum_cost(m, oilc::SpectrumMethod::kDense).flops);
  const double one = oilc::spectrum_cost(m, oilc::SpectrumMethod::kDense, true, 1).flops;
  const double many = oilc::spectrum_cost(m, oilc::SpectrumMethod::kDense, true, 101).flops;
  // A product and an SVD per power: linear in the powers, cubic in the dimension, at the rate of
  // Eigen's dense routines.
  EXPECT_NEAR(many - one,
              100.0 * oilc::kPowerFlopsPerCubedDimension * std::pow(241.0, 3) * oilc::kAssumedFlopRate /
                  oilc::kDenseFlopRate,
              1.0);
  oilc::WorkLimits limits;
  limits.seconds = 1.0;
  std::ostringstream log;
  oilc::WorkEstimate big;
  big.flops = 2.0 * oilc::kAssumedFlopRate;
  big.route = "test";
  EXPECT_THROW(oilc::require_feasible(big, "--x", false, log, "t", limits), oilc::WorkLimitError);
  EXPECT_NO_THROW(oilc::require_feasible(big, "--x", true, log, "t", limits));
  EXPECT_NE(log.str().find("run because of --force"), std::string::npos);
}

// Parallel work (a region's cells) is timed over the threads it gets; its arithmetic is not.
TEST(WorkEstimate, ParallelWorkIsSharedOverTheThreadsItGets) {
  oilc::RegionSpec s;
  s.base = oilc::constant_gain_model(240, 2.4, 1.0, 1.0);
  s.kf = "0:1.5:0.01";
  s.kl = "-1:2.5:0.01";
  oilc::WorkEstimate one, two;
  {
    const auto limit = oilc::limit_threads(1);
    one = oilc::region_cost(s, false);
  }
  {
    const auto limit = oilc::limit_threads(2);
    two = oilc::region_cost(s, false);
  }
  EXPECT_EQ(one.workers, 1.0);
  EXPECT_DOUBLE_EQ(one.seconds(), one.cpu_seconds());
  EXPECT_DOUBLE_EQ(two.cpu_seconds(), one.cpu_seconds());
  EXPECT_GE(two.workers, 1.0);
  EXPECT_DOUBLE_EQ(two.seconds() * two.workers, two.cpu_seconds());
  // A dense spectrum runs on one thread whatever the limit.
  {
    const auto limit = oilc::limit_threads(2);
    oilc::IterationModel m = oilc::constant_gain_model(240, 2.4, 1.0, 0.5);
    m.kf_ds = 0.5;
    EXPECT_EQ(oilc::spectrum_cost(m).workers, 1.0);
  }
}

// The spectral radius alone costs what the radius-only routes cost, about constant in n, and a
// robust map pays each plant's polynomials once: the default robust region (about 100 s of CPU on
// the shared 2-core machine, docs/configuration.md) and a 1001 x 1001 nominal map (about 8 s) are
// under the default limit of 2 min, the map of every eigenvalue is not cheaper than that of rho.
TEST(WorkEstimate, ARadiusAloneCostsTheRadiusOnlyRoute) {
  oilc::IterationModel m;  // the thesis's defaults: n = 240, constant gains
  const double radius240 = oilc::radius_cost(m).flops;
  EXPECT_LT(radius240, oilc::spectrum_cost(m).flops);
  m.n = 1000000;
  EXPECT_EQ(oilc::radius_cost(m).flops, radius240);  // a few roots and their count at any n
  EXPECT_EQ(oilc::radius_cost(m, oilc::SpectrumMethod::kDense).flops,
            oilc::spectrum_cost(m, oilc::SpectrumMethod::kDense).flops);
  m.n = 240;
  m.plant.actuation_lag = 0.02;  // the mismatch polynomial: its plant's polynomials apart
  EXPECT_GT(oilc::radius_cost(m).flops, oilc::radius_cost(m, oilc::SpectrumMethod::kAuto, true).flops);

  oilc::RegionSpec nominal;
  nominal.kf = "0:1.5:0.0015";
  nominal.kl = "-1:2.5:0.0035";
  EXPECT_LT(oilc::region_cost(nominal, false).seconds(), 30.0);
  oilc::RegionSpec robust;  // the default grid, the box of examples/toro_gains_uncertain.yaml
  oilc::UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.height_error = {-0.05, 0.05};
  box.actuation_lag = {0.0, 0.02};
  robust.box = box;
  const double seconds = oilc::region_cost(robust, false).seconds();
  EXPECT_LT(seconds, 120.0);
  // 53001 cells of 3 x 3 x 3 plants; a delay box [0, 3] holds 4 values (a longer delay than 24
  // plant states takes the dense route, counted as such).
  robust.base.plant.sample_time = 0.001;
  const double sampled = oilc::region_cost(robust, false).seconds();
  box.delay_samples = {0, 3};
  robust.box = box;
  EXPECT_NEAR(oilc::region_cost(robust, false).seconds() / sampled, 4.0, 0.05);
  robust.kl = "-1:2.5:0.02";  // 176 k_l values of 351: half the cells
  box.delay_samples = {0, 0};
  robust.box = box;
  EXPECT_NEAR(oilc::region_cost(robust, false).seconds() / sampled, 176.0 / 351.0, 0.01);
}

// Progress lines: none before the quiet time, then the fraction done and a closing line;
// OILC_PROGRESS_AFTER replaces the quiet time and is input like the limit variables.
TEST(Progress, ReportsTheFractionDoneAfterTheQuietTime) {
  std::ostringstream quiet, shown;
  oilc::Progress silent(quiet, "t", 4, true, 3600.0, 0.0);
  for (long k = 1; k <= 4; ++k) silent.set_done(k);
  silent.finish();
  EXPECT_EQ(quiet.str(), "");
  oilc::Progress p(shown, "job", 4, true, 0.0, 0.0);
  p.set_done(1);
  p.set_done(4);
  p.finish();
  EXPECT_NE(shown.str().find("job:  25.0% (1/4)"), std::string::npos) << shown.str();
  EXPECT_NE(shown.str().find("job: 100.0% (4/4)"), std::string::npos) << shown.str();
  EXPECT_NE(shown.str().find("job: done, 4 in "), std::string::npos) << shown.str();
  std::ostringstream off;
  oilc::Progress disabled(off, "x", 2, false, 0.0, 0.0);
  disabled.set_done(2);
  disabled.finish();
  EXPECT_EQ(off.str(), "");
}

// `oilc args` with progress from the start (OILC_PROGRESS_AFTER=0): with --quiet (stdout and
// stderr), its stderr alone, and its stdout alone; each must exit 0, and --quiet prints nothing
// on stderr and the same stdout.
struct ProgressRuns {
  Outcome quiet, stderr_only;
};
ProgressRuns progress_runs(const std::string& args) {
  const std::string cmd = "OILC_PROGRESS_AFTER=0 " + std::string(OILC_BINARY) + " " + args;
  ProgressRuns r{oilc::testing_support::run_shell(cmd + " --quiet 2>&1"),
                 oilc::testing_support::run_shell(cmd + " 2>&1 >/dev/null")};
  const Outcome stdout_only = oilc::testing_support::run_shell(cmd + " 2>/dev/null");
  EXPECT_EQ(r.quiet.status, 0) << r.quiet.out;
  EXPECT_EQ(r.stderr_only.status, 0) << r.stderr_only.out;
  EXPECT_EQ(r.quiet.out, stdout_only.out) << args;
  return r;
}

TEST(Cli, LocusPrintsProgressOnStderrUnlessQuiet) {
  const std::string args = "locus --waypoints 24 --steps 60";
  const std::string shown = progress_runs(args).stderr_only.out;
  EXPECT_NE(shown.find("oilc locus:   3.3% (2/60)"), std::string::npos) << shown;
  EXPECT_NE(shown.find("oilc locus: done, 60 in"), std::string::npos) << shown;
  const Outcome bad = run_env("OILC_PROGRESS_AFTER=-1 ", args);
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_EQ(bad.out.rfind("oilc: OILC_PROGRESS_AFTER:", 0), 0u) << bad.out;
}

// simulate: progress lines of the control ticks on stderr.
TEST(Cli, SimulatePrintsProgressOnStderrUnlessQuiet) {
  const std::string shown = progress_runs("simulate --set walking.iterations=3").stderr_only.out;
  EXPECT_EQ(shown.rfind("oilc simulate (control ticks):   0.0% (0/", 0), 0u) << shown;
  EXPECT_NE(shown.find("oilc simulate (control ticks): done, "), std::string::npos) << shown;
}

// One marginal table through every route. k_l = 0 learns nothing: u_{k+n} = k_f u_k, so with
// |k_f| = 1 in every phase the offsets keep their modulus and rho = 1 exactly, whatever the plant
// (its own modes are stable). eig by each route that applies and `check` must all call it
// marginal: neither stable nor unstable. n = 240 and 1200, constant k_f = +-1 and per-phase
// k_f (1 in SS, -1 in DS), the nominal plant, a 20 ms lag and the 1 kHz sampled loop; the dense
// route at n = 240 only (a 1200-dimensional dense spectrum takes tens of seconds), the polynomial
// routes for constant gains only (per-phase k_f has none: refused by name). A Q-filter keeps
// constants too (the dense route with its history).
TEST(Cli, EigCallsAMarginalRadiusMarginalByEveryRoute) {
  OILC_RELEASE_ONLY("eig by every route on each marginal model");
  const ScratchDir dir("cli_marginal");
  struct Gains {
    const char* name;
    double kf_ss, kf_ds;
  };
  const Gains gains[] = {{"kf 1", 1.0, 1.0}, {"kf -1", -1.0, -1.0}, {"kf 1 / -1", 1.0, -1.0}};
  const std::pair<const char*, std::string> plants[] = {
      {"nominal", ""}, {"lag 20 ms", " --actuation-lag 0.02"}, {"sampled 1 ms", " --sample-time 0.001"}};
  int cases = 0;
  double worst_ratio = 0.0;  // the largest |rho - 1| / uncertainty: how clearly each verdict holds
  std::string worst;
  for (int n : {240, 1200}) {
    for (const Gains& g : gains) {
      for (const auto& [plant, flags] : plants) {
        std::ostringstream model;
        model << " --waypoints " << n << " --t-iter 2.4 --kl 0 --kf " << g.kf_ss << " --kf-ds " << g.kf_ds
              << flags;
        const bool constant = g.kf_ss == g.kf_ds;
        for (const char* method : {"dense", "poly", "arnoldi", "auto"}) {
          if (std::string(method) == "dense" && n > 240) continue;
          const std::string args = "eig --json --no-norms --method " + std::string(method) + model.str();
          const Outcome r = oilc::testing_support::run_shell(std::string(OILC_BINARY) + " " + args + " 2>&1");
          if (std::string(method) == "poly" && !constant) {
            EXPECT_EQ(r.status, 2) << args << ": " << r.out;
            EXPECT_EQ(r.out.rfind("oilc: --method: ", 0), 0u) << args << ": " << r.out;
            continue;
          }
          ASSERT_EQ(r.status, 0) << args << ": " << r.out;
          const auto j = nlohmann::json::parse(r.out);
          EXPECT_TRUE(j["marginal"].get<bool>())
              << args << ": rho " << j["spectral_radius"] << " +- " << j["spectral_radius_uncertainty"];
          EXPECT_FALSE(j["stable"].get<bool>()) << args;
          const double ratio = std::abs(j["spectral_radius"].get<double>() - 1.0) /
                               j["spectral_radius_uncertainty"].get<double>();
          EXPECT_LE(ratio, 1.0) << args;
          if (ratio > worst_ratio) {
            worst_ratio = ratio;
            worst = args;
          }
          ++cases;
        }
        // check: the same model from a gains file, a failed check (exit 1) that says marginal (at
        // n = 240: at 1200 check's ||A||_2 and transient peak of the dense matrix exceed the work
        // limit).
        if (n > 240) continue;
        const std::string file = dir / ("g" + std::to_string(cases) + ".yaml");
        std::ofstream(file) << "walking: {t_ss: 0.9, t_ds: 0.3, dt_ilc: " << 2.4 / n << "}\n"
                            << "learning: {kf_ss: " << g.kf_ss << ", kf_ds: " << g.kf_ds
                            << ", kl_sagittal: 0, kl_lateral: 0, mode: measured}\n";
        const std::string args = "check --json --gains " + file + flags;
        const Outcome c = oilc::testing_support::run_shell(std::string(OILC_BINARY) + " " + args + " 2>&1");
        EXPECT_EQ(c.status, 1) << args << ": " << c.out;
        if (c.status == 1) {
          const auto j = nlohmann::json::parse(c.out);
          EXPECT_TRUE(j["marginal"].get<bool>()) << args;
          EXPECT_FALSE(j["pass"].get<bool>()) << args;
        }
      }
    }
  }
  EXPECT_EQ(cases, 3 * 3 * 4 - 3 + 3 * 3 * 3 - 3);  // every route that applies, each case once
  std::printf("largest |rho - 1| / uncertainty %.3g (%s)\n", worst_ratio, worst.c_str());
  const Outcome q = oilc::testing_support::run_shell(std::string(OILC_BINARY) +
                                                     " eig --kl 0 --q-filter 2 --no-norms --json");
  ASSERT_EQ(q.status, 0) << q.out;
  const auto jq = nlohmann::json::parse(q.out);
  EXPECT_TRUE(jq["marginal"].get<bool>());
  EXPECT_FALSE(jq["stable"].get<bool>());
  const auto j = nlohmann::json::parse(
      oilc::testing_support::run_shell(std::string(OILC_BINARY) + " eig --kl 0.5 --no-norms --json").out);
  EXPECT_FALSE(j["marginal"].get<bool>());
  EXPECT_TRUE(j["stable"].get<bool>());
}

// Every analysis command reports the model it analysed, plant errors included, as `model`.
TEST(Cli, EveryAnalysisJsonHasTheModelObject) {
  const std::string model =
      " --json --waypoints 12 --t-iter 0.6 --kf 1 --actuation-lag 0.02 --mass-error 0.1";
  for (const char* command :
       {"eig --no-norms --kl 0.8", "fixed-point --kl 0.8", "noise --sigma 0.001 --kl 0.8", "boundary",
        "locus --steps 5 --from 0.5 --to 0.9", "region --kl 0.5:1:0.5 --quiet"}) {
    const Outcome r = oilc::testing_support::run_shell(std::string(OILC_BINARY) + " " + command + model);
    ASSERT_EQ(r.status, 0) << command << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("model")) << command;
    EXPECT_EQ(j["model"]["actuation_lag"], 0.02) << command;
    EXPECT_EQ(j["model"]["mass_error"], 0.1) << command;
    EXPECT_EQ(j["model"]["waypoints"], 12) << command;
  }
}

// The model object states the turn in the unit the user typed it in (degrees), for a flag and for
// a gains file's walking.turn_angle alike.
TEST(Cli, TheModelObjectStatesTheTurnInDegrees) {
  const Outcome e =
      run("eig --json --no-norms --waypoints 12 --t-iter 0.6 --kf 1 --kl 0.8 --turn-angle 12.5");
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(e.out)["model"]["turn_angle_deg"].get<double>(), 12.5);
  ScratchDir dir("cli_turn");
  const std::string gains = dir / "g.yaml";
  std::ofstream(gains) << "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05, turn_angle: -20}\n"
                          "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.8, kl_lateral: 0.8}\n";
  const Outcome c = run("check --json --gains " + gains);
  ASSERT_NE(c.status, 2) << c.out;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(c.out)["model"]["turn_angle_deg"].get<double>(), -20.0);
}

// The frequency view and its certificate cover one axis without a Q-filter: the rest is refused
// by name (exit 2), not computed for another model or reported as a numerical failure.
TEST(Cli, TheCertificateRefusesWhatTheFrequencyViewDoesNotCover) {
  const std::pair<std::string, std::string> cases[] = {
      {"boundary --kf 1 --kl-sagittal 0.5 --certificate --range 0:3", "--kl-sagittal"},
      {"boundary --kf 1 --kl-sagittal 2.5 --certificate --range 0:3 --json", "--kl-sagittal"},
      {"boundary --kf 1 --q-filter 2 --certificate --range 0:3", "--q-filter"},
      {"frequency --q-filter 2", "--q-filter"},
  };
  for (const auto& [args, flag] : cases) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind("oilc: " + flag + ":", 0), 0u) << args << ": " << r.out;
  }
}

// check and tune take the plant flags; a flag replaces the gains file's key and shows in the
// JSON's model object.
TEST(Cli, CheckAndTuneTakeThePlantFlags) {
  ScratchDir dir("cli_plant_flags");
  const std::string gains = dir / "g.yaml";
  std::ofstream(gains) << "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
                          "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.8, kl_lateral: 0.8}\n"
                          "model: {actuation_lag: 0.05}\n";
  const Outcome c = run("check --json --gains " + gains + " --actuation-lag 0.02 --mass-error 0.1");
  ASSERT_NE(c.status, 2) << c.out;
  const auto jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["model"]["actuation_lag"], 0.02);  // the flag, not the file's 0.05
  EXPECT_EQ(jc["model"]["mass_error"], 0.1);
  // Second route: eig with the same model.
  const Outcome e =
      run("eig --json --no-norms --waypoints 12 --t-iter 0.6 --kf 1 --kl 0.8 --actuation-lag 0.02 "
          "--mass-error 0.1");
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NEAR(jc["spectral_radius"].get<double>(),
              nlohmann::json::parse(e.out)["spectral_radius"].get<double>(), 1e-12);
  // Without the flag the file's key holds.
  const auto jf = nlohmann::json::parse(run("check --json --gains " + gains).out);
  EXPECT_EQ(jf["model"]["actuation_lag"], 0.05);
  // tune: the tuned gains' rho is the rho of the flagged plant.
  const Outcome t =
      run("tune --json --max-evaluations 20 --gains " + gains + " --sample-time 0.001 --delay-samples 3");
  ASSERT_NE(t.status, 2) << t.out;
  const auto jt = nlohmann::json::parse(t.out);
  // With a 50 ms lag and 3 samples of delay no k_l of the range converges: flagged, exit 1.
  EXPECT_EQ(jt["converges"].get<bool>(), jt["worst_spectral_radius"].get<double>() < 1.0);
  EXPECT_EQ(t.status, jt["converges"].get<bool>() ? 0 : 1) << t.out;
  EXPECT_EQ(jt["model"]["delay_samples"], 3);
  EXPECT_EQ(jt["model"]["sample_time"], 0.001);
  std::ostringstream args;
  args.precision(17);
  args << "eig --json --no-norms --waypoints 12 --t-iter 0.6 --kf 1 --kl " << jt["kl"].get<double>()
       << " --actuation-lag 0.05 --sample-time 0.001 --delay-samples 3";
  const Outcome te = run(args.str());
  ASSERT_EQ(te.status, 0) << te.out;
  EXPECT_NEAR(jt["worst_spectral_radius"].get<double>(),
              nlohmann::json::parse(te.out)["spectral_radius"].get<double>(), 1e-12);
  // Refusals name the flag, also for a conflict with another key.
  for (const auto& [args2, prefix] : std::vector<std::pair<std::string, std::string>>{
           {"check --gains " + gains + " --mass-error 5", "oilc: --mass-error: must lie in [-0.5, 1]"},
           {"check --gains " + gains + " --delay-samples 2", "oilc: --delay-samples: "},
           {"tune --gains " + gains + " --measurement nope", "oilc: --measurement: "},
           {"tune --gains " + gains + " --sample-time 0.003", "oilc: --sample-time: "}}) {
    const Outcome r = run(args2);
    EXPECT_EQ(r.status, 2) << args2 << ": " << r.out;
    EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << args2 << ": " << r.out;
  }
}

TEST(Cli, FrequencyPrintsTheCertificateBesideTheExactRho) {
  const Outcome r = run("frequency --waypoints 240 --t-iter 2.4 --kf 1 --kl 1.5 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["source"], "four-term");
  EXPECT_TRUE(j["h_stable"].get<bool>());
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_LT(j["max_gain"].get<double>(), 1.0);
  EXPECT_LT(j["spectral_radius"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["nyquist_frequency"].get<double>(), 50.0);
  // The same loop on a robot with a 20 ms lag: the mismatch polynomial, one allowed pole outside.
  const Outcome lag = run("frequency --waypoints 240 --kf 1 --kl 1 --actuation-lag 0.02 --json");
  ASSERT_EQ(lag.status, 0) << lag.out;
  const auto l = nlohmann::json::parse(lag.out);
  EXPECT_EQ(l["source"], "mismatch");
  EXPECT_EQ(l["poles_allowed_outside"], 1);
  // The text: 1.9985 lies above the certified edge (1 + k_f) / (1 + r) and just below the exact
  // one (1.99858): the certificate does not hold because max |H| >= 1, while the exact rho the text
  // prints is the dense route's (eig --method dense), below 1.
  const Outcome text = run("frequency --waypoints 240 --t-iter 2.4 --kf 1 --kl 1.9985");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("does not hold"), std::string::npos) << text.out;
  auto number_after = [&](const std::string& label) {
    const size_t at = text.out.find(label);
    EXPECT_NE(at, std::string::npos) << label << " in " << text.out;
    return at == std::string::npos ? NAN : std::stod(text.out.substr(at + label.size()));
  };
  const double printed_rho = number_after("exact spectral radius rho = ");
  const double max_gain = number_after("max |H(e^{i theta})| = ");
  const auto dense = nlohmann::json::parse(
      run("eig --json --no-norms --method dense --waypoints 240 --t-iter 2.4 --kf 1 --kl 1.9985").out);
  EXPECT_NEAR(printed_rho, dense["spectral_radius"].get<double>(), 1e-11);
  EXPECT_LT(printed_rho, 1.0);
  EXPECT_NE(text.out.find(printed_rho < 1.0 ? "(stable)" : "(unstable)"), std::string::npos) << text.out;
  EXPECT_GE(max_gain, 1.0);
}

TEST(Cli, FrequencyCsvHasItsSidecarAndBadInputNamesTheFlag) {
  const ScratchDir dir("frequency");
  const std::string csv = dir / "h.csv";
  const Outcome r = run("frequency --waypoints 60 --t-iter 1.2 --kf 1 --kl 1.2 --points 33 --output " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(csv);
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header, "theta,frequency_hz,magnitude,phase,re,im");
  long rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 33);
  std::ifstream side(csv + ".json");
  const auto j = nlohmann::json::parse(side);
  EXPECT_EQ(j["csv"]["rows"], 33);
  // Deadbeat gains (H = 0 everywhere) write finite numbers only.
  const std::string zero = dir / "zero.csv";
  ASSERT_EQ(run("frequency --waypoints 24 --kf 1 --kl 1 --points 5 --output " + zero).status, 0);
  std::ifstream z(zero);
  std::string all((std::istreambuf_iterator<char>(z)), std::istreambuf_iterator<char>());
  EXPECT_EQ(all.find("inf"), std::string::npos) << all;
  EXPECT_EQ(all.find("nan"), std::string::npos) << all;
  const Outcome bad = run("frequency --points 1 --output " + dir / "x.csv");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("--points"), std::string::npos) << bad.out;
  EXPECT_FALSE(exists(dir / "x.csv"));
  const Outcome turn = run("frequency --turn-angle 10");
  EXPECT_EQ(turn.status, 2) << turn.out;
  EXPECT_NE(turn.out.find("--turn-angle"), std::string::npos) << turn.out;
  const Outcome delay = run("frequency --sample-time 0.001 --delay-samples 30");  // no split polynomial
  EXPECT_EQ(delay.status, 2) << delay.out;
  EXPECT_NE(delay.out.find("--delay-samples"), std::string::npos) << delay.out;
}

TEST(Cli, BoundaryCertificateAddsCertifiedIntervalsInsideTheExactOnes) {
  const Outcome r = run("boundary --waypoints 240 --t-iter 2.4 --kf 1 --range 0:3 --certificate --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("certified_intervals"));
  ASSERT_EQ(j["certified_intervals"].size(), 1u);
  const double lo = j["certified_intervals"][0][0], hi = j["certified_intervals"][0][1];
  EXPECT_LT(lo, hi);
  EXPECT_LT(hi, j["intervals"][0][1].get<double>());
  EXPECT_GT(hi, 1.99);
  const Outcome without = run("boundary --waypoints 240 --t-iter 2.4 --kf 1 --range 0:3 --json");
  EXPECT_FALSE(nlohmann::json::parse(without.out).contains("certified_intervals"));
  const Outcome kl = run("boundary --waypoints 24 --kl 1 --certificate");
  EXPECT_EQ(kl.status, 2) << kl.out;
  EXPECT_NE(kl.out.find("--certificate"), std::string::npos) << kl.out;
}

// ---- Reliability, round 3.

// A fixed point at a marginal map is no fixed point the learning reaches: exit 1 and no offsets,
// by the rule of oilc eig (rho = 1 within its uncertainty). Was: --kl 1e-14 at n = 12 printed
// "converged" offsets whose routes differ by 0.014 mm with exit 0, and --kl 0 exit 3.
TEST(Cli, AMarginalFixedPointHasNoOffsetsAndExitsOne) {
  for (const char* kl : {"1e-14", "0"}) {
    const std::string args = std::string("fixed-point --waypoints 12 --kf 1 --kl ") + kl + " --no-simulation";
    const Outcome eig = run(std::string("eig --waypoints 12 --kf 1 --kl ") + kl + " --no-norms --json");
    ASSERT_EQ(eig.status, 0) << eig.out;
    ASSERT_TRUE(nlohmann::json::parse(eig.out)["marginal"].get<bool>()) << kl;  // the one rule
    const Outcome text = run(args);
    EXPECT_EQ(text.status, 1) << text.out;
    EXPECT_NE(text.out.find("marginal"), std::string::npos) << text.out;
    EXPECT_EQ(text.out.find("converged VRP offsets at the first waypoint"), std::string::npos) << text.out;
    const Outcome json = run(args + " --json");
    EXPECT_EQ(json.status, 1) << json.out;
    const auto j = nlohmann::json::parse(json.out);
    EXPECT_TRUE(j["marginal"].get<bool>());
    EXPECT_FALSE(j["converges"].get<bool>());
    EXPECT_TRUE(j["lifted"].is_null());
    EXPECT_TRUE(j["sparse"].is_null());
  }
  // frequency says marginal where eig does (was "(unstable)").
  const Outcome f = run("frequency --kf 1 --kl 0");
  EXPECT_EQ(f.status, 0) << f.out;
  EXPECT_NE(f.out.find("exact spectral radius rho = 1 (marginal"), std::string::npos) << f.out;
  const auto fj = nlohmann::json::parse(run("frequency --kf 1 --kl 0 --json").out);
  EXPECT_TRUE(fj["marginal"].get<bool>());
  EXPECT_FALSE(fj["stable"].get<bool>());
  const auto stable = nlohmann::json::parse(run("frequency --kf 1 --kl 1.5 --json").out);
  EXPECT_FALSE(stable["marginal"].get<bool>());
  EXPECT_TRUE(stable["stable"].get<bool>());
}

// tune returned gains that do not converge with exit 0 and nothing in the JSON to say so.
TEST(Cli, TuneFlagsAnOptimumThatDoesNotConvergeAndExitsOne) {
  ScratchDir dir("cli_tune_diverging");
  put(dir / "g.yaml",
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
      "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n");
  const Outcome high = run("tune --gains " + dir / "g.yaml" + " --kl-range 3:4 --json");
  EXPECT_EQ(high.status, 1) << high.out;
  const auto j = nlohmann::json::parse(high.out);
  EXPECT_FALSE(j["converges"].get<bool>());
  EXPECT_GE(j["worst_spectral_radius"].get<double>(), 1.0);
  const Outcome text = run("tune --gains " OILC_SOURCE_DIR "/examples/toro_gains.yaml --t-iter 0.02");
  EXPECT_EQ(text.status, 1) << text.out;
  EXPECT_NE(text.out.find("DOES NOT CONVERGE"), std::string::npos) << text.out;
  const Outcome good = run("tune --gains " + dir / "g.yaml" + " --json");
  ASSERT_EQ(good.status, 0) << good.out;
  EXPECT_TRUE(nlohmann::json::parse(good.out)["converges"].get<bool>());
}

// robust clipped the scaled box to the keys' ranges and said "10 times the box" all the same.
TEST(Cli, RobustSaysWhatRangeTheMarginScaleSearched) {
  ScratchDir dir("cli_robust_clip");
  put(dir / "b.yaml",
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
      "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n"
      "uncertainty: {mass_error: [-0.1, 0.1]}\n");
  const Outcome text = run("robust --quiet --grid 2 --gains " + dir / "b.yaml");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("stable up to 10 times the box (the cap)"), std::string::npos) << text.out;
  // 10 times [-0.1, 0.1] is [-1, 1]; model.mass_error allows [-0.5, 1].
  EXPECT_NE(text.out.find("searched is mass_error [-0.5, 1]"), std::string::npos) << text.out;
  const auto j = nlohmann::json::parse(run("robust --quiet --grid 2 --json --gains " + dir / "b.yaml").out);
  EXPECT_EQ(j["margin_scale_box_clipped"], nlohmann::json::array({"mass_error"}));
  EXPECT_EQ(j["margin_scale_box"]["mass_error"], nlohmann::json::array({-0.5, 1.0}));
  // Where the scaled box fits, nothing is clipped.
  put(dir / "s.yaml",
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
      "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n"
      "uncertainty: {mass_error: [-0.01, 0.01]}\n");
  const auto k = nlohmann::json::parse(run("robust --quiet --grid 2 --json --gains " + dir / "s.yaml").out);
  EXPECT_TRUE(k["margin_scale_box_clipped"].empty()) << k.dump();
}

// report replaced its files one by one: a SIGTERM left 11 new files beside old ones. Now they
// are written into a temporary folder and replace the old ones together.
TEST(Cli, AnInterruptedReportLeavesThePreviousReportWhole) {
  ScratchDir dir("cli_report_signal");
  const std::string out = dir / "report";
  ASSERT_EQ(::mkdir(out.c_str(), 0755), 0);
  const std::vector<std::string> old = {"fig3_4.csv",   "fig3_4.csv.json", "fig3_5.csv",
                                        "q_filter.csv", "manifest.json",   "notes.txt"};
  for (const std::string& f : old) put(out + "/" + f, "previous " + f + "\n");
  const pid_t pid = spawn({"report", "--output", out});
  ASSERT_GT(pid, 0);
  // Stopped once the first figures' files are written (into the folder before the fix).
  const auto written = [&]() {
    if (slurp(out + "/fig3_5.csv.json") != "") return true;  // written into the folder itself
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      if (e.is_directory() && std::ifstream(e.path() / "fig3_5.csv.json").good()) return true;
    }
    return false;
  };
  bool started = false;
  for (int k = 0; k < 6000 && !started; ++k) {
    started = written();
    if (!started) ::usleep(10000);
  }
  ASSERT_TRUE(started) << "the report wrote nothing";
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int rc = 0;
  ASSERT_EQ(::waitpid(pid, &rc, 0), pid);
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 143);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(out)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  std::vector<std::string> expected = old;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(left, expected);  // no new file, no temporary folder
  for (const std::string& f : old) EXPECT_EQ(slurp(out + "/" + f), "previous " + f + "\n") << f;
}

// Work without bound: each refused by its estimate unless --force (the limits of
// docs/configuration.md), instead of running for minutes or hours.
TEST(Cli, LongNoiseFixedPointAndRobustRunsAreRefusedUnlessForced) {
  ScratchDir dir("cli_round3_limits");
  put(dir / "box.yaml",
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
      "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n"
      "control: {sample_time: 0.001}\n"
      "uncertainty: {mass_error: [-0.1, 0.1], height_error: [-0.01, 0.01], actuation_lag: [0, 0.01], "
      "delay_samples: [0, 100]}\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"noise --waypoints 3000", "oilc: --waypoints: this needs about"},
      {"fixed-point --waypoints 5000 --no-simulation", "oilc: --waypoints: this needs about"},
      {"robust --quiet --grid 50 --delay-points 101 --gains " + dir / "box.yaml",
       "oilc: --grid: this needs about"},
  };
  for (const auto& [args, prefix] : cases) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind(prefix, 0), 0u) << args << ": " << r.out;
    EXPECT_NE(r.out.find("--force runs it anyway"), std::string::npos) << r.out;
  }
  // A locus within its estimate (82 s) whose step halvings make it far longer (about 10 s a step:
  // it ran for minutes) stops once the halvings so far, projected, exceed the limit (a timeout
  // guards the test against the old behaviour).
  // Not under the sanitizers (tests/sanitized_build.h): the dense spectra before the stop take
  // minutes there.
  if (!oilc::testing_support::kSanitizedBuild) {
    const Outcome locus =
        run_env("timeout 120 ", "locus --sample-time 0.001 --delay-samples 100 --steps 200");
    EXPECT_EQ(locus.status, 2) << locus.out;
    EXPECT_NE(locus.out.find("oilc: --steps: the locus halves its steps where branches come close"),
              std::string::npos)
        << locus.out;
    EXPECT_NE(locus.out.find("--force runs it anyway"), std::string::npos) << locus.out;
  }
  // --force is an option of each (a tiny limit refuses, --force runs).
  const std::string tiny = "OILC_LIMIT_SECONDS=1e-9 ";
  for (const std::string& args : {std::string("noise --waypoints 12 --t-iter 0.6"),
                                  std::string("fixed-point --waypoints 12 --no-simulation")}) {
    EXPECT_EQ(run_env(tiny, args).status, 2) << args;
    const Outcome forced = run_env(tiny, args + " --force");
    EXPECT_EQ(forced.status, 0) << args << ": " << forced.out;
    EXPECT_NE(forced.out.find("over the limit, run because of --force"), std::string::npos) << forced.out;
  }
}

// Messages that named the wrong thing, said the wrong thing or said nothing (round 3, item 14).
TEST(Cli, MessagesNameWhatWasWrong) {
  ScratchDir dir("cli_round3_messages");
  struct Case {
    std::string args;
    std::string prefix;  // what the message starts with
    std::string text;    // what it must say ("" for nothing more)
  };
  put(dir / "three.yaml",
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\nuncertainty: {mass_error: [-0.1, 0, 0.1]}\n");
  put(dir / "quoted.yaml", "walking: {t_ss: \"0.25\", t_ds: 0.05, dt_ilc: 0.05}\n");
  put(dir / "quoted_config.yaml", "walking: {t_ss: '0.7'}\n");
  const std::vector<Case> cases = {
      {"locus --mass-error 5", "oilc: --mass-error:", ""},  // was "--from: mass-error"
      {"noise --noise-velocity 0.01", "oilc: --noise-velocity:", "dcm-model"},
      {"boundary --kf 1 --range -1e300:1e300", "oilc: --range:", "not a valid k_l"},  // was --kl
      {"boundary --kf 1 --kl 1 --critical-t-iter --t-range 0:1", "oilc: --t-range:", "FROM > 0"},
      {"sweep --quiet --kl 0:1e-300:1e-310 --output " + dir / "s.csv",
       "oilc: --kl:", "smallest normal number"},
      {"check --gains " + dir / "three.yaml", "oilc: uncertainty.mass_error:", "got a list of 3 items"},
      {"check --gains " + dir / "quoted.yaml", "oilc: walking.t_ss:", "quoted"},
      {"simulate --config " + dir / "quoted_config.yaml", "oilc: walking.t_ss:", "quoted"},
      {"eig --lowpass-cutoff 10", "oilc: --lowpass-cutoff:", "dcm-model"},
      {"check --gains " OILC_SOURCE_DIR "/examples/toro_gains.yaml --lowpass-cutoff 10",
       "oilc: --lowpass-cutoff:", "dcm-model"},
      {"claims --json --format text", "oilc: --format:", "--json"},
  };
  for (const Case& c : cases) {
    const Outcome r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.out;
    EXPECT_EQ(r.out.rfind(c.prefix, 0), 0u) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.text), std::string::npos) << c.args << ": " << r.out;
  }
  EXPECT_TRUE(dir.entries() == (std::vector<std::string>{"quoted.yaml", "quoted_config.yaml", "three.yaml"}))
      << "a refused command wrote a file";
  // The same options where they apply still run.
  EXPECT_EQ(
      run("eig --waypoints 24 --measurement dcm-model --sample-time 0.001 --lowpass-cutoff 20 --no-norms")
          .status,
      0);
  // fit: --sigmas without the block it widens is refused; a log with CR LF line ends reads as LF.
  ASSERT_EQ(run("simulate --set walking.iterations=1 --set disturbance.force_lateral=30 --trajectory-csv " +
                dir / "walk.csv")
                .status,
            0);
  const Outcome sigmas = run("fit --log " + dir / "walk.csv" + " --sigmas -1");
  EXPECT_EQ(sigmas.status, 2) << sigmas.out;
  EXPECT_EQ(sigmas.out.rfind("oilc: --sigmas:", 0), 0u) << sigmas.out;
  const Outcome sigmas_alone = run("fit --log " + dir / "walk.csv" + " --sigmas 2");
  EXPECT_EQ(sigmas_alone.status, 2) << sigmas_alone.out;
  EXPECT_NE(sigmas_alone.out.find("--uncertainty-out"), std::string::npos) << sigmas_alone.out;
  std::string crlf;
  for (char ch : slurp(dir / "walk.csv")) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  put(dir / "crlf.csv", crlf);
  const Outcome lf = run("fit --json --log " + dir / "walk.csv");
  const Outcome cr = run("fit --json --log " + dir / "crlf.csv");
  ASSERT_EQ(lf.status, 0) << lf.out;
  ASSERT_EQ(cr.status, 0) << cr.out;  // was: "has no column x_x"
  EXPECT_EQ(nlohmann::json::parse(cr.out)["plant"], nlohmann::json::parse(lf.out)["plant"]);
  // A log scaled to 1e-12 m is refused in the fit's words, without Ceres' own log lines (it
  // printed "WARNING: Logging before InitGoogleLogging() ..." and a covariance_impl.cc error).
  std::istringstream rows(slurp(dir / "walk.csv"));
  std::string line, scaled;
  std::getline(rows, line);
  scaled = line + "\n";
  while (std::getline(rows, line)) {
    std::istringstream cells(line);
    std::string cell;
    for (int c = 0; std::getline(cells, cell, ','); ++c) {
      char b[40];
      std::snprintf(b, sizeof b, "%.10g", c == 0 ? std::stod(cell) : 1e-12 * std::stod(cell));
      scaled += (c ? "," : "") + std::string(b);
    }
    scaled += "\n";
  }
  put(dir / "small.csv", scaled);
  const Outcome small = run("fit --log " + dir / "small.csv");
  EXPECT_EQ(small.status, 2) << small.out;
  EXPECT_EQ(small.out.rfind("oilc: --log:", 0), 0u) << small.out;  // the first line is oilc's
  // An explicit --method arnoldi that does not converge (clustered moduli) stays a numerical
  // failure, and names the route that answers (it said nothing of it).
  const Outcome arnoldi = run("eig --waypoints 120 --actuation-lag 0.02 --method arnoldi --no-norms");
  EXPECT_EQ(arnoldi.status, 3) << arnoldi.out;
  EXPECT_NE(arnoldi.out.find("the dense route applies at dimension 123: use --method dense"),
            std::string::npos)
      << arnoldi.out;
  EXPECT_EQ(run("eig --waypoints 120 --actuation-lag 0.02 --method dense --no-norms").status, 0);
  // --quiet silences the estimate too (it printed under --quiet).
  const Outcome quiet = run_env("OILC_LIMIT_SECONDS=1e-9 ", "locus --waypoints 4 --steps 5 --force --quiet");
  EXPECT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find("estimated"), std::string::npos) << quiet.out;
  const Outcome loud = run_env("OILC_LIMIT_SECONDS=1e-9 ", "locus --waypoints 4 --steps 5 --force");
  EXPECT_NE(loud.out.find("estimated"), std::string::npos) << loud.out;
}

// robust printed a progress line for every block of the grid (1,159 lines in 25 s): now the
// progress machinery's, a line at most every 2 s per stage with the time left.
TEST(Cli, RobustProgressLinesComeAtMostEveryTwoSeconds) {
  ScratchDir dir("cli_robust_progress");
  put(dir / "box.yaml",
      "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
      "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n"
      "uncertainty: {mass_error: [-0.1, 0.1], height_error: [-0.01, 0.01], actuation_lag: [0, 0.01]}\n");
  const auto start = std::chrono::steady_clock::now();
  const std::string args = "robust --grid 12 --gains " + dir / "box.yaml";
  const std::string shown = progress_runs(args).stderr_only.out;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  long lines = 0;
  for (char c : shown) lines += c == '\n';
  // Two stages (the grid, the margin scale), each a first line, one per 2 s, a closing line; the
  // elapsed time covers the three runs of progress_runs.
  EXPECT_LE(lines, 2 * (3 + static_cast<long>(seconds / 2.0))) << shown;
  EXPECT_NE(shown.find("oilc robust (grid):"), std::string::npos) << shown;
  EXPECT_NE(shown.find("left"), std::string::npos) << shown;
  EXPECT_EQ(shown.find("oilc robust: grid "), std::string::npos) << shown;  // the old per-block lines
}

}  // namespace

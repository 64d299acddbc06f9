// End to end through the `oilc` binary: exit status 2 with the parameter named for bad input,
// no output file left behind, JSON that parses with the promised fields.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct Outcome {
  int status;
  std::string out;  // stdout and stderr together
};

Outcome run(const std::string& args) {
  const std::string cmd = std::string(OILC_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(Cli, UnknownKeyIsRefusedWithExitTwoAndNoOutputFile) {
  const std::string csv = ::testing::TempDir() + "/oilc_cli_unknown.csv";
  std::remove(csv.c_str());
  const Outcome r = run("simulate --set walk.tss=0.9 --trajectory-csv " + csv);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("walk.tss"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(csv));
}

TEST(Cli, OutOfRangeValueNamesTheRange) {
  const Outcome r = run("simulate --set ilc.kf_ss=7");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("ilc.kf_ss"), std::string::npos);
  EXPECT_NE(r.out.find("[-2, 2]"), std::string::npos) << r.out;
}

TEST(Cli, SimulateJsonHasTheIterationErrors) {
  const Outcome r = run("simulate --json --set walk.iterations=3 --set disturbance.force_lateral=30");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["iterations"].size(), 3u);
  EXPECT_EQ(j["iterations"][0]["index"], 0);
  EXPECT_GT(j["iterations"][0]["e_m"].get<double>(), j["iterations"][2]["e_m"].get<double>());
  EXPECT_TRUE(j["iterations"][1].contains("e_c"));
}

TEST(Cli, TrajectoryCsvIsWrittenWhole) {
  const std::string csv = ::testing::TempDir() + "/oilc_cli_traj.csv";
  const Outcome r = run("simulate --set walk.iterations=1 --trajectory-csv " + csv + " --decimation 10");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(csv);
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header.substr(0, 10), "t,v_d_x,v_");
  long rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_GT(rows, 300);  // 1 iteration + start and stop phases, every 10 ms
  std::remove(csv.c_str());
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
  const Outcome dense = run("eig --waypoints 240 --t-iter 2.4 --kf 0.8 --kl 1 --json --method dense --no-norms");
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

TEST(Cli, GainCheckAgreesWithEigAndBoundary) {
  const std::string dir = OILC_SOURCE_DIR "/examples/";
  // The thesis's TORO gains (varying k_f, per-axis k_l): stable, exit 0.
  const Outcome toro = run("check --json --gains " + dir + "toro_gains.yaml");
  EXPECT_EQ(toro.status, 0) << toro.out;
  const auto jt = nlohmann::json::parse(toro.out);
  const Outcome eig = run("eig --json --no-norms --waypoints 240 --t-iter 2.4 --kf 1 --kf-ds 0.5 --kl 0.5 --kl-sagittal 1");
  EXPECT_NEAR(jt["spectral_radius"].get<double>(), nlohmann::json::parse(eig.out)["spectral_radius"].get<double>(), 1e-12);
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

}  // namespace

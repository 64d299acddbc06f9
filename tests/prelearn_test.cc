// The pre-learned knowledge database (3.4)-(3.12): the file, k-NN prediction, resampling, the
// simulator key learning.prelearn, and the Figure 4.6 analog.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/input_file.h"
#include "model/errors.h"
#include "model/prelearn.h"
#include "model/prelearn_config.h"
#include "model/simulation_config.h"
#include "reports/prelearn_report.h"
#include "sweeps/prelearn_build.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::ScratchDir;

// Delta V of a sample given as a function of (phase 0..3, fraction of the phase in [0, 1)).
PrelearnSample phase_signal(double t_ss, double t_ds, double dt,
                            const std::function<Eigen::Vector2d(int, double)>& f) {
  PrelearnSample s;
  s.t_ss = t_ss;
  s.t_ds = t_ds;
  s.dt_ilc = dt;
  const int n = prelearn_waypoints({t_ss, t_ds, dt});
  const double b[5] = {0.0, t_ss, t_ss + t_ds, 2 * t_ss + t_ds, 2 * (t_ss + t_ds)};
  for (int j = 0; j < n; ++j) {
    const double t = j * dt;
    int q = 0;
    while (q < 3 && t + 1e-9 >= b[q + 1]) ++q;
    s.delta_v.push_back(f(q, (t - b[q]) / (b[q + 1] - b[q])));
  }
  return s;
}

// Linear in the phase fraction within each phase and continuous over the iteration (also from
// its end to its start): the learner's VRP is linear between waypoints, and so is this.
Eigen::Vector2d ramp(int q, double phi) {
  return {q < 2 ? q + phi : 4.0 - q - phi, q % 2 == 0 ? 0.03 * phi : 0.03 * (1.0 - phi)};
}

// --axes takes the keys' old names as the configuration files do: each is read as its key.
TEST(PrelearnAxes, AnOldKeyNameIsReadAsItsKeyAndAnUnknownOneIsRefused) {
  EXPECT_EQ(split_prelearn_axes("walk.t_ss,walking.t_ds,learning.turn_angle"),
            (std::vector<std::string>{"walking.t_ss", "walking.t_ds", "walking.turn_angle"}));
  EXPECT_THROW(split_prelearn_axes("walking.t_ss,walk.tss"), InputError);
}

TEST(PrelearnResampling, PhaseAlignedMapsASampleOntoItselfExactly) {
  for (auto [ss, ds, dt] :
       {std::tuple{0.8, 0.2, 0.01}, {0.9, 0.3, 0.01}, {0.7, 0.2, 0.005}, {0.75, 0.25, 0.05}}) {
    PrelearnSample s = phase_signal(ss, ds, dt, [](int q, double phi) {
      return Eigen::Vector2d(std::sin(7.0 * q + 3.0 * phi), std::cos(1.0 + q * phi));
    });
    for (auto mode : {PrelearnResampling::kPhase, PrelearnResampling::kIndex, PrelearnResampling::kThesis}) {
      const auto r = resample_delta_v(s, {ss, ds, dt}, mode);
      ASSERT_EQ(r.size(), s.delta_v.size());
      for (size_t j = 0; j < r.size(); ++j) {
        EXPECT_EQ(r[j], s.delta_v[j]) << "mode " << static_cast<int>(mode) << " waypoint " << j;
      }
    }
  }
}

TEST(PrelearnResampling, PhaseAlignedCarriesSSOntoSSAndDSOntoDS) {
  // A signal linear in the phase fraction is carried exactly (linear interpolation) from the
  // database timing 0.8/0.2 onto the test walk 0.7/0.2 and 0.9/0.3, at another dt_ILC as well.
  const PrelearnSample s = phase_signal(0.8, 0.2, 0.01, ramp);
  for (auto [ss, ds, dt] : {std::tuple{0.7, 0.2, 0.01}, {0.9, 0.3, 0.01}, {0.7, 0.2, 0.005}}) {
    const PrelearnSample expected = phase_signal(ss, ds, dt, ramp);
    const auto r = resample_delta_v(s, {ss, ds, dt}, PrelearnResampling::kPhase);
    ASSERT_EQ(r.size(), expected.delta_v.size());
    for (size_t j = 0; j < r.size(); ++j) EXPECT_LT((r[j] - expected.delta_v[j]).norm(), 1e-12) << j;
  }
}

TEST(PrelearnResampling, IndexRatioMisalignsThePhasesAndTheLiteralFormLeavesTheList) {
  // Indicator of DS (1) versus SS (0): the index ratio of (3.9) maps SS waypoints of the new walk
  // onto DS waypoints of the sample when T_SS / T_DS differ (0.8/0.2 onto 0.7/0.2).
  const PrelearnSample s =
      phase_signal(0.8, 0.2, 0.01, [](int q, double) { return Eigen::Vector2d(q % 2, 0.0); });
  const PrelearnSample truth =
      phase_signal(0.7, 0.2, 0.01, [](int q, double) { return Eigen::Vector2d(q % 2, 0.0); });
  for (auto mode : {PrelearnResampling::kIndex, PrelearnResampling::kThesis}) {
    const auto r = resample_delta_v(s, {0.7, 0.2, 0.01}, mode);
    int wrong = 0;
    for (size_t j = 0; j < r.size(); ++j) wrong += r[j].x() != truth.delta_v[j].x();
    EXPECT_GE(wrong, 4) << "mode " << static_cast<int>(mode);
  }
  const auto p = resample_delta_v(s, {0.7, 0.2, 0.01}, PrelearnResampling::kPhase);
  for (size_t j = 0; j < p.size(); ++j) EXPECT_EQ(p[j].x(), truth.delta_v[j].x()) << j;
  // (3.9) as printed, 1-based: j = n* gives entry n_i (the last) for the same dt_ILC; j = 1 gives
  // entry floor(T_iter,i / T_iter*) = 0, outside the list, when the sample's iteration is shorter
  // than the new walk's (2.0 s onto 2.4 s): clamped to the first entry.
  PrelearnSample counting = s;
  for (size_t j = 0; j < counting.delta_v.size(); ++j) counting.delta_v[j] = {static_cast<double>(j), 0.0};
  const auto lit = resample_delta_v(counting, {0.7, 0.2, 0.01}, PrelearnResampling::kThesis);
  EXPECT_EQ(lit.front().x(), 0.0);  // entry floor(2.0 / 1.8) = 1
  EXPECT_EQ(lit.back().x(), static_cast<double>(counting.delta_v.size() - 1));
  const auto longer = resample_delta_v(counting, {0.9, 0.3, 0.01}, PrelearnResampling::kThesis);
  EXPECT_EQ(longer[0].x(), 0.0);  // entry 0 clamped to 1
  EXPECT_EQ(longer[5].x(), 4.0);  // j = 6: floor(6 * 2.0 / 2.4) = 5, the 5th entry
  EXPECT_EQ(longer.back().x(), 199.0);
  const auto idx = resample_delta_v(counting, {0.7, 0.2, 0.01}, PrelearnResampling::kIndex);
  EXPECT_EQ(idx.front().x(), 0.0);
  EXPECT_EQ(idx.back().x(), std::floor(179.0 * 200.0 / 180.0));
}

// A small database with hand-set theta (two axes) and Delta V.
PrelearnDatabase toy_database() {
  PrelearnDatabase db;
  db.axes = {{"walking.step_length", "m"}, {"walking.turn_angle", "deg"}};
  const double theta[4][2] = {{0.15, 0.0}, {-0.10, 0.0}, {0.15, 10.0}, {0.0, -10.0}};
  for (int i = 0; i < 4; ++i) {
    PrelearnSample s = phase_signal(0.8, 0.2, 0.05, [i](int q, double phi) {
      return Eigen::Vector2d(0.001 * (i + 1) * (q + phi), -0.002 * i);
    });
    s.label = "s" + std::to_string(i);
    s.theta = {theta[i][0], theta[i][1]};
    db.samples.push_back(s);
  }
  return db;
}

TEST(PrelearnPrediction, AtADatabasePointReturnsThatSample) {
  const PrelearnDatabase db = toy_database();
  for (auto distance :
       {PrelearnDistance::kMahalanobis, PrelearnDistance::kStandardised, PrelearnDistance::kThesis}) {
    for (int i = 0; i < 4; ++i) {
      PrelearnQuery q;
      q.theta = db.samples[i].theta;
      q.timing = {0.8, 0.2, 0.05};
      q.k = 3;
      q.distance = distance;
      const PrelearnPrediction p = predict_delta_v(db, q);
      EXPECT_EQ(p.neighbours.front().sample, i);
      EXPECT_EQ(p.neighbours.front().weight, 1.0);
      ASSERT_EQ(p.delta_v.size(), db.samples[i].delta_v.size());
      for (size_t j = 0; j < p.delta_v.size(); ++j) EXPECT_EQ(p.delta_v[j], db.samples[i].delta_v[j]);
    }
  }
}

TEST(PrelearnPrediction, WeightsAreInverseDistancesAndTheSumIsWeighted) {
  const PrelearnDatabase db = toy_database();
  PrelearnQuery q;
  q.theta = {0.05, 2.0};
  q.timing = {0.8, 0.2, 0.05};
  q.k = 3;
  const PrelearnPrediction p = predict_delta_v(db, q);
  ASSERT_EQ(p.neighbours.size(), 3u);
  double sum = 0.0;
  for (const auto& n : p.neighbours) sum += n.weight;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  for (size_t a = 1; a < 3; ++a) {
    EXPECT_LE(p.neighbours[a - 1].distance, p.neighbours[a].distance);
    EXPECT_NEAR(p.neighbours[0].weight / p.neighbours[a].weight,
                p.neighbours[a].distance / p.neighbours[0].distance, 1e-12);
  }
  // (3.10) by hand from the neighbours (same timing: resampling is the identity).
  for (size_t j = 0; j < p.delta_v.size(); j += 7) {
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    for (const auto& n : p.neighbours) v += n.weight * db.samples[n.sample].delta_v[j];
    EXPECT_LT((v - p.delta_v[j]).norm(), 1e-15);
  }
}

TEST(PrelearnPrediction, MahalanobisDistanceDoesNotDependOnTheAxisUnitsButThePrintedFormDoes) {
  PrelearnDatabase db = toy_database(), scaled = db;
  for (auto& s : scaled.samples) s.theta[1] *= M_PI / 180.0;  // the same angles in rad
  PrelearnQuery q;
  q.theta = {0.05, 2.0};
  q.timing = {0.8, 0.2, 0.05};
  q.k = 4;
  PrelearnQuery qs = q;
  qs.theta[1] *= M_PI / 180.0;
  for (auto distance :
       {PrelearnDistance::kMahalanobis, PrelearnDistance::kStandardised, PrelearnDistance::kThesis}) {
    q.distance = qs.distance = distance;
    const auto a = predict_delta_v(db, q), b = predict_delta_v(scaled, qs);
    double diff = 0.0;
    for (size_t i = 0; i < 4; ++i)
      diff = std::max(diff, std::abs(a.neighbours[i].distance - b.neighbours[i].distance));
    if (distance == PrelearnDistance::kThesis) {
      EXPECT_GT(diff, 1e-2);
    } else {
      EXPECT_LT(diff, 1e-9);
    }
  }
  // Standardised by hand: sqrt(sum (dtheta_a / sigma_a)^2) with the population deviation.
  q.distance = PrelearnDistance::kStandardised;
  const auto p = predict_delta_v(db, q);
  double mean[2] = {0, 0}, var[2] = {0, 0};
  for (const auto& s : db.samples)
    for (int a = 0; a < 2; ++a) mean[a] += s.theta[a] / 4.0;
  for (const auto& s : db.samples)
    for (int a = 0; a < 2; ++a) var[a] += std::pow(s.theta[a] - mean[a], 2) / 4.0;
  for (const auto& n : p.neighbours) {
    const auto& t = db.samples[n.sample].theta;
    EXPECT_NEAR(n.distance,
                std::hypot((t[0] - q.theta[0]) / std::sqrt(var[0]), (t[1] - q.theta[1]) / std::sqrt(var[1])),
                1e-12);
  }
}

TEST(PrelearnPrediction, AConstantAxisIsRefusedByTheMahalanobisForms) {
  PrelearnDatabase db = toy_database();
  for (auto& s : db.samples) s.theta[1] = 5.0;
  PrelearnQuery q;
  q.theta = {0.05, 2.0};
  q.timing = {0.8, 0.2, 0.05};
  try {
    predict_delta_v(db, q);
    FAIL() << "a constant axis must be refused";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "axes[1]");
    EXPECT_NE(std::string(e.what()).find("walking.turn_angle"), std::string::npos);
  }
  q.distance = PrelearnDistance::kThesis;  // Sigma itself needs no inverse
  EXPECT_EQ(predict_delta_v(db, q).neighbours.size(), 3u);
}

// ---------------------------------------------------------------------------------------------
// The file.

TEST(PrelearnFile, TextRoundTripsExactly) {
  PrelearnDatabase db = toy_database();
  db.conditions = {{"disturbance.force_lateral", "30"}};
  db.samples[0].settings = {{"walking.step_length", "0.15"}};
  db.samples[1].delta_v[3] = {0.1 + 0.2, -1.0 / 3.0};  // not short decimals
  const std::string text = prelearn_database_text(db);
  const PrelearnDatabase back = parse_prelearn_database(text, "db.json", "--database");
  EXPECT_EQ(prelearn_database_text(back), text);
  EXPECT_EQ(back.samples[1].delta_v[3], db.samples[1].delta_v[3]);
}

// A database written with the old key names (docs/configuration.md, "Old key names") reads as
// the same database under the names of now: its text is that of the database written with them.
TEST(PrelearnFile, OldKeyNamesReadAsTheirKeys) {
  PrelearnDatabase db = toy_database();
  db.conditions = {{"disturbance.force_lateral", "30"}, {"walking.t_ss", "0.8"}};
  db.samples[0].settings = {{"learning.kl_lateral", "0.5"}};
  const std::string text = prelearn_database_text(db);
  nlohmann::json old = nlohmann::json::parse(text);
  old["axes"][0]["key"] = "walk.step_length";
  old["axes"][1]["key"] = "learning.turn_angle";
  old["conditions"].erase("walking.t_ss");
  old["conditions"]["walk.t_ss"] = "0.8";
  old["samples"][0]["settings"] = {{"ilc.kl_lateral", "0.5"}};
  ASSERT_NE(old.dump(), nlohmann::json::parse(text).dump());
  const PrelearnDatabase back = parse_prelearn_database(old.dump(), "old.json", "--database");
  EXPECT_EQ(prelearn_database_text(back), text);
  EXPECT_EQ(back.axes[0].key, "walking.step_length");
}

void expect_refused(const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
  const std::string text = prelearn_database_text(toy_database());
  nlohmann::json j = nlohmann::json::parse(text);
  edit(j);
  try {
    parse_prelearn_database(j.dump(), "bad.json", "--database");
    ADD_FAILURE() << "accepted a database with a bad " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--database");
    const std::string m = e.what();
    EXPECT_NE(m.find("'bad.json'"), std::string::npos) << m;
    EXPECT_NE(m.find("field '" + field + "'"), std::string::npos) << m;
  }
}

TEST(PrelearnFile, BadForeignOrIncompatibleFilesAreRefusedNamingTheField) {
  expect_refused([](auto& j) { j["format"] = "something-else"; }, "format");
  expect_refused([](auto& j) { j.erase("format"); }, "format");
  expect_refused([](auto& j) { j["version"] = 2; }, "version");
  expect_refused([](auto& j) { j.erase("axes"); }, "axes");
  expect_refused([](auto& j) { j["samples"][1].erase("delta_v"); }, "samples[1].delta_v");
  expect_refused([](auto& j) { j["samples"][2]["delta_v"].erase(0); }, "samples[2].delta_v");
  expect_refused([](auto& j) { j["samples"][0]["theta"] = {1.0}; }, "samples[0].theta");
  expect_refused([](auto& j) { j["samples"][3]["delta_v"][5] = {1.0, "x"}; }, "samples[3].delta_v[5]");
  expect_refused([](auto& j) { j["samples"][0]["t_ss"] = -0.8; }, "samples[0].t_ss");
  expect_refused([](auto& j) { j["samples"][0]["gains"].erase("kl_lateral"); },
                 "samples[0].gains.kl_lateral");
  expect_refused([](auto& j) { j["extra"] = 1; }, "extra");
  EXPECT_THROW(parse_prelearn_database("{not json", "x.json", "--database"), InputError);
  EXPECT_THROW(read_prelearn_database("/nonexistent/db.json", "--database"), InputError);
}

TEST(PrelearnFile, EveryFieldIsCheckedWhenTheDatabaseIsRead) {
  // Was accepted: predict printed "RMS Delta V: inf mm" (exit 0) for 1e308, took gains and
  // timings outside their keys' ranges, settings that are no configuration, two samples with one
  // label or one theta (validate then reported 0.000 mm for the duplicate).
  expect_refused([](auto& j) { j["samples"][0]["delta_v"][3][0] = 1e308; }, "samples[0].delta_v[3]");
  expect_refused([](auto& j) { j["samples"][2]["delta_v"][0][1] = -11.0; }, "samples[2].delta_v[0]");
  expect_refused([](auto& j) { j["samples"][0]["gains"]["kf_ss"] = 99; }, "samples[0].gains.kf_ss");
  expect_refused([](auto& j) { j["samples"][1]["gains"]["kl_lateral"] = -6; }, "samples[1].gains.kl_lateral");
  expect_refused([](auto& j) { j["samples"][0]["t_ss"] = 99.0; }, "samples[0].t_ss");
  expect_refused([](auto& j) { j["samples"][0]["dt_ilc"] = 20.0; }, "samples[0].dt_ilc");
  expect_refused([](auto& j) { j["samples"][0]["theta"][1] = 500.0; }, "samples[0].theta[1]");  // deg
  expect_refused([](auto& j) { j["samples"][1]["settings"]["walking.t_ss"] = "abc"; },
                 "samples[1].settings.walking.t_ss");
  expect_refused([](auto& j) { j["samples"][1]["settings"]["walking.no_such_key"] = "1"; },
                 "samples[1].settings.walking.no_such_key");
  expect_refused([](auto& j) { j["conditions"]["learning.kf_ss"] = "7"; }, "conditions.learning.kf_ss");
  expect_refused([](auto& j) { j["conditions"]["no.such"] = "1"; }, "conditions.no.such");
  expect_refused([](auto& j) { j["axes"][0]["key"] = "walk.no_such_key"; }, "axes[0]");
  expect_refused([](auto& j) { j["axes"][1]["unit"] = "rad"; }, "axes[1]");
  expect_refused([](auto& j) { j["samples"][2]["label"] = j["samples"][0]["label"]; }, "samples[2].label");
  expect_refused([](auto& j) { j["samples"][3]["theta"] = j["samples"][1]["theta"]; }, "samples[3].theta");
  // A key given twice in one object: a parser keeps one of them (nlohmann the last), so the
  // text is edited, not the parsed object.
  const std::string text = prelearn_database_text(toy_database());
  for (const auto& [from, to, field] : std::vector<std::array<std::string, 3>>{
           {"\"label\":\"s1\"", "\"label\":\"s1\",\"label\":\"s9\"", "samples.label"},
           {"\"kf_ss\":", "\"kf_ss\":1.0,\"kf_ss\":", "samples.gains.kf_ss"},
           {"\"extract_iteration\": 1", "\"extract_iteration\": 1, \"extract_iteration\": 2",
            "extract_iteration"}}) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    const std::string twice = text.substr(0, at) + to + text.substr(at + from.size());
    try {
      parse_prelearn_database(twice, "dup.json", "--database");
      ADD_FAILURE() << "accepted " << field << " twice";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("field '" + field + "': given twice"), std::string::npos)
          << e.what();
    }
  }
  // The file as written still reads back.
  EXPECT_EQ(parse_prelearn_database(text, "db.json", "--database").samples.size(), 4u);
}

TEST(PrelearnFile, OtherAxesAreRefusedByTheWalk) {
  ScratchDir dir("prelearn_axes");
  for (auto [key, unit] :
       {std::pair{"walk.nonsense", "m"}, {"walking.turn_angle", "rad"}, {"learning.mode", ""}}) {
    PrelearnDatabase db = toy_database();
    db.axes[1] = {key, unit};
    std::ofstream(dir / "db.json") << prelearn_database_text(db);
    ParameterSet p;
    p.set("learning.prelearn", dir / "db.json");
    try {
      load_simulation_config(p);
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.parameter(), "learning.prelearn");
      EXPECT_NE(std::string(e.what()).find("field 'axes[1]'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(dir / "db.json"), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// On the simulator.

PrelearnBuildSpec small_build(int threads) {
  PrelearnBuildSpec spec;
  apply_thesis_prelearn_defaults(spec.conditions);
  spec.conditions.set("disturbance.force_lateral", "30");
  spec.conditions.set("disturbance.cop_offset_lateral", "0.01");
  spec.axes = {"walking.t_ss", "walking.step_length"};
  spec.samples = {
      {"a", {{"walking.t_ss", "0.8"}, {"walking.t_ds", "0.2"}}, ""},
      {"b", {{"walking.t_ss", "0.9"}, {"walking.t_ds", "0.3"}, {"walking.step_length", "-0.1"}}, ""},
      {"c", {{"walking.t_ss", "0.8"}, {"walking.t_ds", "0.2"}, {"walking.step_length", "0.05"}}, ""}};
  spec.threads = threads;
  return spec;
}

TEST(PrelearnBuild, TwiceIsByteIdenticalWhateverTheThreads) {
  const std::string a = prelearn_database_text(build_prelearn_database(small_build(1)));
  const std::string b = prelearn_database_text(build_prelearn_database(small_build(2)));
  EXPECT_EQ(a, b);
  const PrelearnDatabase db = parse_prelearn_database(a, "db.json", "--database");
  ASSERT_EQ(db.samples.size(), 3u);
  EXPECT_EQ(db.samples[1].delta_v.size(), 240u);
  EXPECT_EQ(db.samples[0].delta_v.size(), 200u);
  EXPECT_EQ(db.samples[1].theta, (std::vector<double>{0.9, -0.1}));
  EXPECT_EQ(db.conditions.at("disturbance.force_lateral"), "30");
  // Delta V of iteration 1 is learned from iteration 0: not zero under a 30 N push.
  EXPECT_GT(std::abs(db.samples[0].delta_v[50].y()), 1e-3);
}

TEST(PrelearnBuild, ADatabaseThePredictionCannotUseIsRefusedBeforeAnyWalk) {
  // Was: `build --axes disturbance.force_lateral` wrote a database (every theta 0) that predict
  // then refused ("the same value in every sample").
  PrelearnBuildSpec spec;
  apply_thesis_prelearn_defaults(spec.conditions);
  spec.axes = {"disturbance.force_lateral"};
  spec.progress = false;
  try {
    build_prelearn_database(spec);
    ADD_FAILURE() << "a constant axis was built";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--axes");
    EXPECT_NE(std::string(e.what()).find("'disturbance.force_lateral' has the same value"), std::string::npos)
        << e.what();
  }
  // Two samples at one theta (a and c differ in T_DS only, which is no axis).
  spec.axes = {"walking.t_ss", "walking.step_length"};
  spec.samples = {
      {"a", {{"walking.t_ss", "0.8"}, {"walking.step_length", "0.1"}}, ""},
      {"b", {{"walking.t_ss", "0.9"}, {"walking.step_length", "0.2"}}, ""},
      {"c", {{"walking.t_ss", "0.8"}, {"walking.step_length", "0.1"}, {"walking.t_ds", "0.3"}}, ""}};
  try {
    build_prelearn_database(spec);
    ADD_FAILURE() << "two samples with one theta were built";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("samples 'a' and 'c' have the same theta"), std::string::npos)
        << e.what();
  }
}

TEST(PrelearnBuild, DeltaVIsTheLearnedMinusTheOriginalListOfIterationOne) {
  // (3.4) by a second route: the learned VRP recorded at the waypoints of iteration 1 of the
  // same walk (without learning at its waypoint instants changing the list entries of iteration 1).
  PrelearnBuildSpec spec = small_build(1);
  spec.samples.resize(1);
  const PrelearnDatabase db = build_prelearn_database(spec);
  ParameterSet p = spec.conditions;
  for (const auto& [k, v] : spec.samples[0].settings) p.set(k, v);
  SimulationOptions o;
  o.record_waypoints = true;
  const SimulationResult r = simulate(to_simulation_config(p), o);
  const int n = r.waypoints_per_iteration;
  for (int m = 0; m < n; ++m) {
    EXPECT_LT(
        (r.waypoints[static_cast<size_t>(n + m)].learned - db.samples[0].delta_v[static_cast<size_t>(m)])
            .norm(),
        1e-12)
        << m;
  }
}

// (3.4) on a circle walking: Delta V is the learned offset of iteration 1 in that iteration's own
// frame G_1, whose heading is one turn (Delta alpha = 10 deg): R_1^T (V_l,1 - V_d,1) with
// R_1^T = [cos a, sin a; -sin a, cos a], written out here, applied to the offsets the simulator
// records in the world frame.
TEST(PrelearnBuild, DeltaVOfACircleWalkIsInTheFrameOfIterationOne) {
  PrelearnBuildSpec spec = small_build(1);
  spec.axes = {"walking.turn_angle"};
  spec.samples = {
      {"circle", {{"walking.t_ss", "0.8"}, {"walking.t_ds", "0.2"}, {"walking.turn_angle", "10"}}, ""}};
  const PrelearnDatabase db = build_prelearn_database(spec);
  ParameterSet p = spec.conditions;
  for (const auto& [k, v] : spec.samples[0].settings) p.set(k, v);
  SimulationOptions o;
  o.record_waypoints = true;
  const SimulationResult r = simulate(to_simulation_config(p), o);
  const int n = r.waypoints_per_iteration;
  const double a = 10.0 * M_PI / 180.0, c = std::cos(a), sn = std::sin(a);
  double largest = 0.0;
  for (int m = 0; m < n; ++m) {
    const Eigen::Vector2d w = r.waypoints[static_cast<size_t>(n + m)].learned;  // world frame
    const Eigen::Vector2d local(c * w.x() + sn * w.y(), -sn * w.x() + c * w.y());
    EXPECT_LT((local - db.samples[0].delta_v[static_cast<size_t>(m)]).norm(), 1e-12) << m;
    largest = std::max(largest, w.norm());
  }
  EXPECT_GT(largest, 1e-3);  // under the 30 N push the frames differ by far more than rounding
}

TEST(PrelearnSimulation, KeyInitialisesTheListBy311) {
  // learning.prelearn through a file and SimulationConfig::prelearned give the same walk, and the
  // learned VRP of iteration 0 is V_d + Delta V(theta*) (3.11) at every waypoint.
  ScratchDir dir("prelearn_key");
  const PrelearnDatabase db = build_prelearn_database(small_build(0));
  std::ofstream(dir / "db.json") << prelearn_database_text(db);
  ParameterSet p = small_build(0).conditions;
  p.set("walking.t_ss", "0.7");
  p.set("walking.t_ds", "0.2");
  p.set("walking.iterations", "3");
  p.set("learning.prelearn", dir / "db.json");
  const SimulationConfig c = load_simulation_config(p);
  ASSERT_EQ(c.prelearned.size(), 180u);
  const PrelearnPrediction pred = predict_delta_v(db, prelearn_query(p, db, "db.json", "--database"));
  for (size_t j = 0; j < 180; ++j) EXPECT_EQ(c.prelearned[j], pred.delta_v[j]);
  SimulationOptions o;
  o.record_waypoints = true;
  const SimulationResult r = simulate(c, o);
  for (int m = 1; m < 180; ++m) {
    EXPECT_LT((r.waypoints[static_cast<size_t>(m)].learned - pred.delta_v[static_cast<size_t>(m)]).norm(),
              1e-12)
        << m;
  }
}

TEST(PrelearnSimulation, PredictionDoesNotChangeWhenDtIlcIsRefined) {
  // The phase-aligned prediction on a grid twice as fine agrees with the coarse one at the
  // common instants, and in between lies on the segment between them.
  const PrelearnDatabase db = build_prelearn_database(small_build(0));
  PrelearnQuery q;
  q.theta = {0.7, 0.15};
  q.timing = {0.7, 0.2, 0.01};
  const auto coarse = predict_delta_v(db, q).delta_v;
  q.timing.dt_ilc = 0.005;
  const auto fine = predict_delta_v(db, q).delta_v;
  ASSERT_EQ(fine.size(), 2 * coarse.size());
  for (size_t j = 0; j < coarse.size(); ++j) EXPECT_LT((fine[2 * j] - coarse[j]).norm(), 1e-12) << j;
}

TEST(PrelearnFigure, FastWalkStartsLowerAndIsNoWorseLater) {
  const PrelearnFigure f = compute_prelearn_figure(10);
  ASSERT_EQ(f.database.samples.size(), 12u);
  const auto& np = f.runs[0].iterations;
  const auto& p = f.runs[1].iterations;
  ASSERT_EQ(np.size(), 10u);
  EXPECT_LT(p[0].e_m, 0.8 * np[0].e_m);
  for (size_t i = 1; i < np.size(); ++i) EXPECT_LE(p[i].e_m, 1.05 * np[i].e_m) << i;
  const Claim c = prelearn_claim(f);
  EXPECT_EQ(c.verdict, "holds") << c.measured;
  EXPECT_FALSE(c.criterion_text.empty());
}

TEST(PrelearnFigure, IterationZeroErrorDoesNotChangeWhenDtIsRefined) {
  // Iteration 0 runs on the initial list alone: its e_m [m] is a property of the prediction and
  // the plant, not of dt_ILC (the database stays at 0.01 s) or dt_s.
  PrelearnBuildSpec spec;
  spec.conditions = prelearn_figure_conditions();
  const PrelearnDatabase db = build_prelearn_database(spec);
  auto e0 = [&](const char* dt_ilc, const char* dt_s) {
    ParameterSet walk = prelearn_fast_walk(spec.conditions, 2);
    walk.set("walking.dt_ilc", dt_ilc);
    walk.set("sim.dt", dt_s);
    SimulationConfig c = to_simulation_config(walk);
    c.prelearned = predict_delta_v(db, prelearn_query(walk, db, "db", "prelearn")).delta_v;
    return simulate(c).iterations.front().e_m;
  };
  const double base = e0("0.01", "0.001");
  EXPECT_NEAR(e0("0.005", "0.001"), base, 0.01 * base);
  EXPECT_NEAR(e0("0.01", "0.0005"), base, 0.01 * base);
}

TEST(PrelearnFigure, LiftedModelPredictsIterationsZeroAndOne) {
  // Two routes: the iteration map s_1 = A s_0 + c of the lifted model from the initial list, and
  // the closed-loop simulation. Waypoint means against time averages, the first waypoint of
  // iteration 1 (learned by the model, not by Algorithm 1): agreement to a few percent.
  const PrelearnLiftedComparison c = compare_prelearn_with_lifted_model();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(c.lifted_without[i], c.simulated_without[i], 0.03 * c.simulated_without[i]) << i;
    EXPECT_NEAR(c.lifted_with[i], c.simulated_with[i], 0.03 * c.simulated_with[i]) << i;
    EXPECT_LT(c.lifted_with[i], 0.8 * c.lifted_without[i]) << i;
  }
}

// ---------------------------------------------------------------------------------------------
// The command (the oilc binary beside the tests' folder: build/oilc for build/tests/prelearn_test).

struct Outcome {
  int status;
  std::string out;  // stdout
  std::string err;
};

Outcome oilc_cli(const std::string& args, const std::string& err_file) {
  const std::string binary =
      std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "oilc";
  EXPECT_TRUE(std::filesystem::exists(binary)) << binary;
  FILE* p = popen((binary + " " + args + " 2>" + err_file).c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  std::ifstream e(err_file);
  std::stringstream err;
  err << e.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out, err.str()};
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(PrelearnCli, BuildTwiceIsByteIdenticalAndPredictAtASampleReturnsIt) {
  ScratchDir dir("prelearn_cli");
  const std::string err = dir / "err.txt";
  const std::string d = " --set disturbance.force_lateral=30 --set disturbance.cop_offset_sagittal=0.01 ";
  ASSERT_EQ(oilc_cli("prelearn build --quiet --threads 1" + d + "--output " + (dir / "a.json"), err).status,
            0);
  ASSERT_EQ(oilc_cli("prelearn build --quiet --threads 2" + d + "--output " + (dir / "b.json"), err).status,
            0);
  const std::string a = slurp(dir / "a.json");
  EXPECT_EQ(a, slurp(dir / "b.json"));
  const PrelearnDatabase db = parse_prelearn_database(a, "a.json", "--database");
  ASSERT_EQ(db.samples.size(), 12u);
  // Sample 7: SSW d_sa 0.15 m at 0.9/0.3 (Table A.2 order); predicted at its own theta and timing.
  const PrelearnSample& s = db.samples[7];
  std::string at = " --set walking.t_ss=0.9 --set walking.t_ds=0.3 --set walking.step_length=0.15";
  const Outcome r = oilc_cli("prelearn predict --json --database " + (dir / "a.json") + at, err);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["neighbours"][0]["sample"], 7);
  EXPECT_EQ(j["neighbours"][0]["weight"], 1.0);
  ASSERT_EQ(j["delta_v"].size(), s.delta_v.size());
  for (size_t w = 0; w < s.delta_v.size(); ++w) {
    EXPECT_EQ(j["delta_v"][w][0].get<double>(), s.delta_v[w].x()) << w;
    EXPECT_EQ(j["delta_v"][w][1].get<double>(), s.delta_v[w].y()) << w;
  }
  const Outcome v = oilc_cli("prelearn validate --json --database " + (dir / "a.json"), err);
  ASSERT_EQ(v.status, 0) << v.err;
  const nlohmann::json jv = nlohmann::json::parse(v.out);
  ASSERT_EQ(jv["samples"].size(), 12u);
  ASSERT_EQ(jv["distance"], "standardised");
  ASSERT_EQ(jv["resampling"], "phase");
  const int k = jv["k"].get<int>();
  // The standardised distance worked out by hand. Leaving out sample 0 (SSW d_sa -0.10 m at
  // 0.8 / 0.2 s), the other eleven have step lengths 0.15 (six), 0 (four) and -0.10 (one): mean
  // 0.8 / 11, variance 0.145 / 11 - (0.8 / 11)^2 = 0.955 / 121; lateral steps +-0.08 (two each),
  // else 0: variance 4 * 0.0064 / 11 = 0.0256 / 11. The lateral walks at the same timing (samples
  // 2 and 3) differ by 0.1 m and 0.08 m on these axes only: d = sqrt(0.01 * 121 / 0.955 + 0.0064 *
  // 11 / 0.0256) = sqrt(1.21 / 0.955 + 2.75) = 2.0042494, the two nearest.
  const nlohmann::json& first = jv["samples"][0]["neighbours"];
  EXPECT_EQ(first[0]["sample"], 2);
  EXPECT_EQ(first[1]["sample"], 3);
  EXPECT_NEAR(first[0]["distance"].get<double>(), std::sqrt(1.21 / 0.955 + 2.75), 1e-12);
  EXPECT_NEAR(first[1]["distance"].get<double>(), std::sqrt(1.21 / 0.955 + 2.75), 1e-12);
  // Every row against a leave-one-out by hand: the population deviations of the other eleven,
  // the k nearest, weights 1/d, each neighbour's list mapped onto the sample's timing (3.9), the
  // RMS of the difference.
  for (int i = 0; i < 12; ++i) {
    const PrelearnSample& si = db.samples[i];
    const size_t axes = db.axes.size();
    std::vector<double> mean(axes, 0.0), var(axes, 0.0);
    for (int o = 0; o < 12; ++o)
      for (size_t a = 0; a < axes; ++a)
        if (o != i) mean[a] += db.samples[o].theta[a] / 11.0;
    for (int o = 0; o < 12; ++o)
      for (size_t a = 0; a < axes; ++a)
        if (o != i) var[a] += std::pow(db.samples[o].theta[a] - mean[a], 2) / 11.0;
    std::vector<std::pair<double, int>> d;
    for (int o = 0; o < 12; ++o) {
      if (o == i) continue;
      double q = 0.0;
      for (size_t a = 0; a < axes; ++a) q += std::pow(db.samples[o].theta[a] - si.theta[a], 2) / var[a];
      d.push_back({std::sqrt(q), o});
    }
    std::stable_sort(d.begin(), d.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    d.resize(static_cast<size_t>(k));
    double wsum = 0.0;
    for (const auto& [dist, o] : d) wsum += 1.0 / dist;
    std::vector<Eigen::Vector2d> pred(si.delta_v.size(), Eigen::Vector2d::Zero());
    for (const auto& [dist, o] : d) {
      const auto r =
          resample_delta_v(db.samples[o], {si.t_ss, si.t_ds, si.dt_ilc}, PrelearnResampling::kPhase);
      for (size_t w = 0; w < pred.size(); ++w) pred[w] += (1.0 / dist / wsum) * r[w];
    }
    double e2 = 0.0;
    for (size_t w = 0; w < pred.size(); ++w) e2 += (pred[w] - si.delta_v[w]).squaredNorm();
    const double rms = std::sqrt(e2 / pred.size());
    const nlohmann::json& row = jv["samples"][i];
    EXPECT_NEAR(row["rms_error"].get<double>(), rms, 1e-12 * rms) << i;
    EXPECT_GT(rms, 1e-5) << i;
    for (int q = 0; q < k; ++q) {
      EXPECT_EQ(row["neighbours"][q]["sample"].get<int>(), d[q].second) << i;
      EXPECT_NEAR(row["neighbours"][q]["distance"].get<double>(), d[q].first, 1e-12 * d[q].first) << i;
    }
  }
}

TEST(PrelearnCli, BadDatabaseIsExitTwoNamingTheFileAndTheField) {
  ScratchDir dir("prelearn_cli_bad");
  const std::string err = dir / "err.txt";
  nlohmann::json j = nlohmann::json::parse(prelearn_database_text(toy_database()));
  j["samples"][2].erase("gains");
  std::ofstream(dir / "missing.json") << j.dump();
  j = nlohmann::json::parse(prelearn_database_text(toy_database()));
  j["version"] = 99;
  std::ofstream(dir / "version.json") << j.dump();
  std::ofstream(dir / "foreign.json") << "{\"format\": \"oilc-sweep\"}";
  const std::pair<std::string, std::string> cases[] = {{"missing.json", "field 'samples[2].gains'"},
                                                       {"version.json", "field 'version'"},
                                                       {"foreign.json", "field 'format'"},
                                                       {"absent.json", "cannot read"}};
  for (const auto& [file, field] : cases) {
    for (const std::string& cmd :
         {"prelearn predict --database " + (dir / file),
          "simulate --set walking.iterations=2 --set learning.prelearn=" + (dir / file)}) {
      const Outcome r = oilc_cli(cmd, err);
      EXPECT_EQ(r.status, 2) << cmd;
      EXPECT_NE(r.err.find(dir / file), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(field), std::string::npos) << r.err;
    }
  }
  // A bad build leaves the previous database as it was.
  std::ofstream(dir / "db.json") << "previous";
  const Outcome b =
      oilc_cli("prelearn build --quiet --set walking.iterations=1 --output " + (dir / "db.json"), err);
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("walking.iterations"), std::string::npos) << b.err;
  EXPECT_EQ(slurp(dir / "db.json"), "previous");
}

// A sample set from a file: Table A.2 written out builds the default database byte for byte, a
// user's own walks build theirs, and a bad file is refused naming --samples, the file and the walk.
TEST(PrelearnSamples, TableA2AsAFileIsTheDefaultSet) {
  const std::string file = std::string(OILC_SOURCE_DIR) + "/examples/prelearn_samples_table_a2.yaml";
  const std::vector<PrelearnSampleSpec> read = read_prelearn_samples(file, "--samples");
  const std::vector<PrelearnSampleSpec> table = thesis_prelearn_samples();
  ASSERT_EQ(read.size(), table.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].label, table[i].label) << i;
    EXPECT_EQ(read[i].settings, table[i].settings) << i;
  }
  ScratchDir dir("prelearn_samples_a2");
  const std::string err = dir / "err.txt";
  ASSERT_EQ(oilc_cli("prelearn build --quiet --output " + (dir / "default.json"), err).status, 0);
  ASSERT_EQ(
      oilc_cli("prelearn build --quiet --samples " + file + " --output " + (dir / "file.json"), err).status,
      0);
  EXPECT_EQ(slurp(dir / "default.json"), slurp(dir / "file.json"));
}

TEST(PrelearnSamples, AUsersOwnWalksBuildTheirDatabase) {
  ScratchDir dir("prelearn_samples_own");
  const std::string err = dir / "err.txt";
  std::ofstream(dir / "own.yaml") << "samples:\n"
                                     "  - label: short steps\n"
                                     "    walking: {t_ss: 0.7, step_length: 0.05}\n"
                                     "  - label: long steps\n"
                                     "    walking.t_ss: 0.7\n"
                                     "    walking.step_length: 0.2\n"
                                     "    disturbance: {force_lateral: 10}\n";
  ASSERT_EQ(oilc_cli("prelearn build --quiet --axes walking.step_length --samples " + (dir / "own.yaml") +
                         " --output " + (dir / "own.json"),
                     err)
                .status,
            0)
      << slurp(err);
  const PrelearnDatabase db = read_prelearn_database(dir / "own.json", "--database");
  ASSERT_EQ(db.samples.size(), 2u);
  EXPECT_EQ(db.samples[0].label, "short steps");
  EXPECT_EQ(db.samples[0].theta, std::vector<double>{0.05});
  EXPECT_EQ(db.samples[1].theta, std::vector<double>{0.2});
  EXPECT_EQ(db.samples[0].t_ss, 0.7);
  EXPECT_EQ(db.samples[1].settings.at("disturbance.force_lateral"), "10");
  EXPECT_EQ(db.samples[0].settings.count("disturbance.force_lateral"), 0u);
  // The same walk from --set alone learns the same Delta V: the file only sets keys.
  PrelearnBuildSpec spec;
  apply_thesis_prelearn_defaults(spec.conditions);
  spec.axes = {"walking.step_length"};
  spec.samples = {
      {"long steps",
       {{"walking.t_ss", "0.7"}, {"walking.step_length", "0.2"}, {"disturbance.force_lateral", "10"}},
       ""}};
  spec.threads = 1;
  const PrelearnDatabase direct = build_prelearn_database(spec);
  ASSERT_EQ(direct.samples[0].delta_v.size(), db.samples[1].delta_v.size());
  for (size_t w = 0; w < direct.samples[0].delta_v.size(); ++w) {
    EXPECT_EQ(direct.samples[0].delta_v[w], db.samples[1].delta_v[w]) << w;
  }
}

TEST(PrelearnSamples, BadSampleFilesAreRefusedNamingTheWalkAndNoFileIsWritten) {
  ScratchDir dir("prelearn_samples_bad");
  const std::string err = dir / "err.txt";
  const std::pair<std::string, std::string> cases[] = {
      {"", "must hold a map with the one key 'samples'"},
      {"walks: []\n", "must hold a map with the one key 'samples'"},
      {"samples: []\nextra: 1\n", "must hold a map with the one key 'samples'"},
      {"samples: []\n", "'samples' must be a non-empty list"},
      {"samples: {a: 1}\n", "'samples' must be a non-empty list"},
      {"samples: [3]\n", "samples[0] must be a map"},
      {"samples:\n  - walking.t_ss: 0.8\n", "samples[0] has no label"},
      {"samples:\n  - {label: a}\n  - {label: a}\n", "samples[1].label 'a' is given twice"},
      {"samples:\n  - {label: [1, 2]}\n", "samples[0].label must be a non-empty name"},
      {"samples:\n  - {label: a, walk.tss: 0.8}\n", "walk.tss"},
      {"samples:\n  - {label: a, walking: {t_ss: 99}}\n", "samples[0] ('a'): walking.t_ss"},
      {"samples:\n  - {label: a, walking: {t_ss: 0.8}, walking.t_ss: 0.9}\n", "given more than once"},
      {"samples:\n  - {label: a}\n---\nsamples: []\n", "YAML documents"},
      {"samples: [\n", "malformed YAML"},
      {"samples:\n  - {label: a, label: b}\n", "samples[0]: label: is given twice"},
      {"samples:\n  - {label: \"a\\0b\", walking: {t_ss: 99}}\n", "samples[0].label must be printable text"},
      {"samples:\n  - {label: a, learning: {prelearn: db.json}}\n", "samples[0] ('a'): learning.prelearn"},
      {"samples:\n  - {label: a, walking: {iterations: 1}}\n",
       "samples[0] ('a'): walking.iterations: must be >="},
      {"samples:\n  - {label: a, walking: {t_ss: 0.8033}}\n", "samples[0] ('a'): walking.dt_ilc"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string file = dir / ("s" + std::to_string(i++) + ".yaml");
    std::ofstream(file) << text;
    const Outcome r =
        oilc_cli("prelearn build --quiet --samples " + file + " --output " + (dir / "db.json"), err);
    EXPECT_EQ(r.status, 2) << text;
    EXPECT_EQ(r.err.rfind("oilc: --samples: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << text << " -> " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "db.json")) << text;
  }
  const Outcome d =
      oilc_cli("prelearn build --quiet --samples " + dir.path() + " --output " + (dir / "db.json"), err);
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("is a directory"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace oilc

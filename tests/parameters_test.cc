// Configuration keys: bad input is refused with the key and its range named; YAML files in
// nested and dotted form; the mapping onto the simulation configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "analysis/gain_check.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/option_table.h"
#include "model/parameters.h"
#include "model/simulation_config.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, UnknownKeyIsRefusedByName) {
  ParameterSet p;
  const std::string m = message_of([&] { p.set("walk.t_sss", "0.9"); });
  EXPECT_NE(m.find("walk.t_sss"), std::string::npos);
  EXPECT_NE(m.find("unknown key"), std::string::npos);
  EXPECT_NE(m.find("did you mean `walk.t_ss`?"), std::string::npos) << m;
}

// The suggestion is the key a typo was meant to be, in either table, and none for a word that
// is near no key.
TEST(Parameters, AnUnknownKeySuggestsTheNearestKey) {
  const auto& gains = oilc::gain_file_parameters();
  EXPECT_EQ(oilc::nearest_key("learning.kl_lat", gains), "learning.kl_lateral");  // the one it begins
  EXPECT_EQ(oilc::nearest_key("learning.kl_laterl", gains), "learning.kl_lateral");
  EXPECT_EQ(oilc::nearest_key("walking.dtilc", gains), "walking.dt_ilc");
  EXPECT_EQ(oilc::nearest_key("learning.k", gains), "");      // begins several keys: no guess
  EXPECT_EQ(oilc::nearest_key("learning.kf_sd", gains), "");  // one swap from kf_ds, one edit from kf_ss
  EXPECT_EQ(oilc::nearest_key("walking.t_sd", gains), "");
  EXPECT_EQ(oilc::nearest_key("c", gains), "");  // a bare letter is no section's prefix
  EXPECT_EQ(oilc::nearest_key("ilc.kf", oilc::simulation_parameters()), "");  // ilc.kf_ss and ilc.kf_ds
  EXPECT_EQ(oilc::nearest_key("walk.iteartions", oilc::simulation_parameters()),
            "walk.iterations");  // a swap
  EXPECT_EQ(oilc::nearest_key("banana", gains), "");
  EXPECT_EQ(oilc::nearest_key("walk.iteratons", oilc::simulation_parameters()), "walk.iterations");
  for (const auto& s : gains) EXPECT_EQ(oilc::nearest_key(s.key, gains), s.key);
  ParameterSet g(gains);
  const std::string m = message_of([&] { g.set("learning.kl_lat", "0.5"); });
  EXPECT_NE(m.find("did you mean `learning.kl_lateral`?"), std::string::npos) << m;
  EXPECT_NE(m.find("oilc keys --gains"), std::string::npos) << m;
}

TEST(Parameters, MalformedAndNonFiniteValuesAreRefused) {
  ParameterSet p;
  for (const char* bad : {"", "abc", "0.9s", "nan", "inf", "1e999"}) {
    const std::string m = message_of([&] { p.set("walk.t_ss", bad); });
    EXPECT_NE(m.find("walk.t_ss"), std::string::npos) << bad;
  }
  EXPECT_NE(message_of([&] { p.set("walk.iterations", "2.5"); }).find("integer"), std::string::npos);
  EXPECT_NE(message_of([&] { p.set("ilc.enabled", "maybe"); }).find("true or false"), std::string::npos);
  EXPECT_NE(message_of([&] { p.set("ilc.mode", "both"); }).find("measured | commanded"), std::string::npos);
}

TEST(Parameters, OutOfRangeNamesTheRange) {
  ParameterSet p;
  const std::string m = message_of([&] { p.set("ilc.dt", "-0.01"); });
  EXPECT_NE(m.find("ilc.dt"), std::string::npos);
  EXPECT_NE(m.find("[0.0001, 10] s"), std::string::npos) << m;
}

// An option table's row: one name spelled for each front end, and one check of its range.
TEST(OptionTable, ARowNamesItsOptionPerFrontEndAndRefusesOutsideItsRange) {
  EXPECT_EQ(option_name(FrontEnd::kCommandLine, "max_evaluations"), "--max-evaluations");
  EXPECT_EQ(option_name(FrontEnd::kPython, "max_evaluations"), "max_evaluations");
  EXPECT_EQ(option_setting(FrontEnd::kCommandLine, "objective", "pareto"), "--objective pareto");
  EXPECT_EQ(option_setting(FrontEnd::kPython, "objective", "pareto"), "objective='pareto'");
  const std::vector<ParameterSpec> table = {parameter_specs::real("sigma", 1e-3, 0.0, 1.0, "m", "std"),
                                            parameter_specs::integer("points", 21, 2, 1001, "grid")};
  EXPECT_THROW(option_row(table, "missing"), std::logic_error);
  const auto refusal = [](const ParameterSpec& row, double v, const std::string& name = "") -> std::string {
    try {
      require_option_value(row, v, name);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  const ParameterSpec& sigma = option_row(table, "sigma");
  // Both ends are in the range; just past either end, NaN and infinity are not.
  EXPECT_EQ(refusal(sigma, 0.0), "accepted");
  EXPECT_EQ(refusal(sigma, 1.0), "accepted");
  EXPECT_EQ(refusal(sigma, std::nextafter(1.0, 2.0)).rfind("sigma: must lie in [0, 1] m", 0), 0u);
  EXPECT_EQ(refusal(sigma, -1e-300).rfind("sigma: must lie in [0, 1] m", 0), 0u);
  EXPECT_NE(refusal(sigma, std::nan("")), "accepted");
  EXPECT_NE(refusal(sigma, INFINITY), "accepted");
  EXPECT_EQ(option_help(sigma), "std ([0, 1] m)");
  // A lower end that is excluded: the range reads (0, 1], 0 and NaN are refused with it.
  ParameterSpec open = sigma;
  open.above_min = true;
  EXPECT_EQ(open.allowed(), "(0, 1] m");
  EXPECT_EQ(refusal(open, 0.0, "--noise-sigma"), "--noise-sigma: must lie in (0, 1] m, got 0");
  EXPECT_EQ(refusal(open, std::nan("")).rfind("sigma: must lie in (0, 1] m", 0), 0u);
  EXPECT_EQ(refusal(open, 1e-300), "accepted");
  // Integers: the ends are in, a value beyond any long is refused by the range, not wrapped.
  const ParameterSpec& points = option_row(table, "points");
  EXPECT_EQ(refusal(points, 2), "accepted");
  EXPECT_EQ(refusal(points, 1001), "accepted");
  EXPECT_EQ(refusal(points, 1), "points: must be an integer in [2, 1001], got 1");
  EXPECT_EQ(refusal(points, 1e300).rfind("points: must be an integer in [2, 1001]", 0), 0u);
  EXPECT_EQ(refusal(points, -1e300).rfind("points: must be an integer in [2, 1001]", 0), 0u);
}

TEST(Parameters, AssignmentNeedsAnEqualsSign) {
  ParameterSet p;
  EXPECT_THROW(p.set_assignment("walk.t_ss"), InputError);
  p.set_assignment("walk.t_ss=0.7");
  EXPECT_DOUBLE_EQ(p.real("walk.t_ss"), 0.7);
}

TEST(Parameters, EveryDefaultIsAcceptedByItsOwnRange) {
  ParameterSet p;
  for (const auto& s : p.specs()) {
    if (s.type == ParameterSpec::Type::kPath && s.default_value.empty()) {
      // A path's empty default means "not given"; given empty, it is refused by its key.
      EXPECT_THROW(p.set(s.key, s.default_value), InputError) << s.key;
      continue;
    }
    EXPECT_NO_THROW(p.set(s.key, s.default_value)) << s.key;
  }
}

TEST(Parameters, ReadsNestedAndDottedYaml) {
  const std::string path = ::testing::TempDir() + "/oilc_parameters_test.yaml";
  {
    std::ofstream f(path);
    f << "walk:\n  t_ss: 0.7\n  t_ds: 0.2\nilc.kl_lateral: 0.5\n"
         "measurement:\n  type: dcm-model\n  lowpass_cutoff: 3\n";
  }
  ParameterSet p;
  p.load_yaml(path);
  EXPECT_DOUBLE_EQ(p.real("walk.t_ss"), 0.7);
  EXPECT_DOUBLE_EQ(p.real("walk.t_ds"), 0.2);
  EXPECT_DOUBLE_EQ(p.real("ilc.kl_lateral"), 0.5);
  EXPECT_EQ(p.text("measurement"), "dcm-model");
  EXPECT_DOUBLE_EQ(p.real("measurement.lowpass_cutoff"), 3.0);
  std::remove(path.c_str());
}

TEST(Parameters, BadYamlNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/oilc_bad.yaml";
  {
    std::ofstream f(path);
    f << "walk: [1, 2\n";
  }
  ParameterSet p;
  EXPECT_NE(message_of([&] { p.load_yaml(path); }).find(path), std::string::npos);
  EXPECT_NE(message_of([&] { p.load_yaml(path + ".missing"); }).find("cannot read"), std::string::npos);
  std::remove(path.c_str());
}

// Which parameter an InputError names, and that it is one (not a yaml-cpp exception).
std::string parameter_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.parameter();
  }
  return "(no InputError)";
}

TEST(Parameters, FileErrorsNameTheOptionAndKeyErrorsTheKey) {
  testing_support::ScratchDir dir("parameters_yaml");
  auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  ParameterSet p;
  EXPECT_EQ(parameter_of([&] { p.load_yaml(dir.path(), "--gains"); }), "--gains");
  EXPECT_NE(message_of([&] { p.load_yaml(dir.path(), "--gains"); }).find("directory"), std::string::npos);
  EXPECT_EQ(parameter_of([&] { p.load_yaml(dir / "missing.yaml", "--gains"); }), "--gains");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(file("bad.yaml", "walk: [1, 2\n"), "--gains"); }), "--gains");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(file("complex.yaml", "{[a]: 1}\n"), "--gains"); }), "--gains");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(file("nested_complex.yaml", "walk: {[a]: 1}\n")); }), "walk");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(file("two.yaml", "walk.t_ss: 0.8\n---\nwalk.t_ss: 0.9\n")); }),
            "--config");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(file("dup.yaml", "walk.t_ss: 0.8\nwalk.t_ss: 0.9\n")); }),
            "walk.t_ss");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(file("both.yaml", "walk: {t_ss: 1}\nwalk.t_ss: 2\n")); }),
            "walk.t_ss");
  EXPECT_EQ(parameter_of([&] {
              p.load_yaml(file("type.yaml", "measurement: ideal\nmeasurement: {type: dcm-model}\n"));
            }),
            "measurement");
  // An empty file: every default where that is allowed (simulate), refused where not (gains).
  const std::string empty = file("empty.yaml", "# nothing\n");
  EXPECT_EQ(parameter_of([&] { p.load_yaml(empty, "--gains", false); }), "--gains");
  ParameterSet defaults;
  defaults.load_yaml(empty);
  EXPECT_EQ(defaults.text("walk.t_ss"), ParameterSet().text("walk.t_ss"));
}

TEST(Parameters, MapOntoTheSimulationConfiguration) {
  ParameterSet p;
  p.set("walk.turn_angle", "10");
  p.set("ilc.mode", "commanded");
  p.set("ilc.learner", "previous-iteration");
  p.set("disturbance.force_lateral", "30");
  p.set("measurement", "force-sensor");
  const SimulationConfig c = to_simulation_config(p);
  EXPECT_NEAR(c.walk.turn_angle, 10.0 * M_PI / 180.0, 1e-15);  // degrees in, radians inside
  EXPECT_EQ(c.signal, ErrorSignal::kCommanded);
  EXPECT_EQ(c.learner, LearnerKind::kPreviousIteration);
  EXPECT_DOUBLE_EQ(c.disturbances.force.y(), 30.0);
  EXPECT_EQ(c.measurement.kind, MeasurementKind::kForceSensor);
  EXPECT_DOUBLE_EQ(c.walk.b, defaults::kTimeConstant);
  EXPECT_DOUBLE_EQ(c.kxi, defaults::kDcmGain);
}

}  // namespace
}  // namespace oilc

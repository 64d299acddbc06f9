// Configuration keys: bad input is refused with the key and its range named; YAML files in
// nested and dotted form; the mapping onto the simulation configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/gain_check.h"
#include "io/input_file.h"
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
  EXPECT_NE(m.find("did you mean `walking.t_ss`?"), std::string::npos) << m;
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
  EXPECT_EQ(oilc::nearest_key("ilc.kf", oilc::simulation_parameters()),
            "");  // learning.kf_ss and learning.kf_ds
  EXPECT_EQ(oilc::nearest_key("walk.iteartions", oilc::simulation_parameters()),
            "walking.iterations");  // a swap
  EXPECT_EQ(oilc::nearest_key("banana", gains), "");
  EXPECT_EQ(oilc::nearest_key("walk.iteratons", oilc::simulation_parameters()), "walking.iterations");
  for (const auto& s : gains) EXPECT_EQ(oilc::nearest_key(s.key, gains), s.key);
  ParameterSet g(gains);
  const std::string m = message_of([&] { g.set("learning.kl_lat", "0.5"); });
  EXPECT_NE(m.find("did you mean `learning.kl_lateral`?"), std::string::npos) << m;
  EXPECT_NE(m.find("oilc keys --gains"), std::string::npos) << m;
}

TEST(Parameters, MalformedAndNonFiniteValuesAreRefused) {
  ParameterSet p;
  for (const char* bad : {"", "abc", "0.9s", "nan", "inf", "1e999"}) {
    const std::string m = message_of([&] { p.set("walking.t_ss", bad); });
    EXPECT_NE(m.find("walking.t_ss"), std::string::npos) << bad;
  }
  EXPECT_NE(message_of([&] { p.set("walking.iterations", "2.5"); }).find("integer"), std::string::npos);
  EXPECT_NE(message_of([&] { p.set("learning.enabled", "maybe"); }).find("true or false"), std::string::npos);
  EXPECT_NE(message_of([&] { p.set("learning.mode", "both"); }).find("measured | commanded"),
            std::string::npos);
}

TEST(Parameters, OutOfRangeNamesTheRange) {
  ParameterSet p;
  const std::string m = message_of([&] { p.set("walking.dt_ilc", "-0.01"); });
  EXPECT_NE(m.find("walking.dt_ilc"), std::string::npos);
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
  EXPECT_THROW(p.set_assignment("walking.t_ss"), InputError);
  p.set_assignment("walking.t_ss=0.7");
  EXPECT_DOUBLE_EQ(p.real("walking.t_ss"), 0.7);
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
    f << "walking:\n  t_ss: 0.7\n  t_ds: 0.2\nlearning.kl_lateral: 0.5\n"
         "measurement:\n  type: dcm-model\n  lowpass_cutoff: 3\n";
  }
  ParameterSet p;
  load_yaml_file(p, path);
  EXPECT_DOUBLE_EQ(p.real("walking.t_ss"), 0.7);
  EXPECT_DOUBLE_EQ(p.real("walking.t_ds"), 0.2);
  EXPECT_DOUBLE_EQ(p.real("learning.kl_lateral"), 0.5);
  EXPECT_EQ(p.text("measurement"), "dcm-model");
  EXPECT_DOUBLE_EQ(p.real("measurement.lowpass_cutoff"), 3.0);
  std::remove(path.c_str());
}

TEST(Parameters, BadYamlNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/oilc_bad.yaml";
  {
    std::ofstream f(path);
    f << "walking: [1, 2\n";
  }
  ParameterSet p;
  EXPECT_NE(message_of([&] { load_yaml_file(p, path); }).find(path), std::string::npos);
  EXPECT_NE(message_of([&] { load_yaml_file(p, path + ".missing"); }).find("cannot read"), std::string::npos);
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
  EXPECT_EQ(parameter_of([&] { load_yaml_file(p, dir.path(), "--gains"); }), "--gains");
  EXPECT_NE(message_of([&] { load_yaml_file(p, dir.path(), "--gains"); }).find("directory"),
            std::string::npos);
  EXPECT_EQ(parameter_of([&] { load_yaml_file(p, dir / "missing.yaml", "--gains"); }), "--gains");
  EXPECT_EQ(parameter_of([&] { load_yaml_file(p, file("bad.yaml", "walking: [1, 2\n"), "--gains"); }),
            "--gains");
  EXPECT_EQ(parameter_of([&] { load_yaml_file(p, file("complex.yaml", "{[a]: 1}\n"), "--gains"); }),
            "--gains");
  EXPECT_EQ(parameter_of([&] { load_yaml_file(p, file("nested_complex.yaml", "walking: {[a]: 1}\n")); }),
            "walking");
  EXPECT_EQ(parameter_of(
                [&] { load_yaml_file(p, file("two.yaml", "walking.t_ss: 0.8\n---\nwalking.t_ss: 0.9\n")); }),
            "--config");
  EXPECT_EQ(
      parameter_of([&] { load_yaml_file(p, file("dup.yaml", "walking.t_ss: 0.8\nwalking.t_ss: 0.9\n")); }),
      "walking.t_ss");
  EXPECT_EQ(
      parameter_of([&] { load_yaml_file(p, file("both.yaml", "walking: {t_ss: 1}\nwalking.t_ss: 2\n")); }),
      "walking.t_ss");
  EXPECT_EQ(parameter_of([&] {
              load_yaml_file(p, file("type.yaml", "measurement: ideal\nmeasurement: {type: dcm-model}\n"));
            }),
            "measurement");
  // An empty file: every default where that is allowed (simulate), refused where not (gains).
  const std::string empty = file("empty.yaml", "# nothing\n");
  EXPECT_EQ(parameter_of([&] { load_yaml_file(p, empty, "--gains", false); }), "--gains");
  ParameterSet defaults;
  load_yaml_file(defaults, empty);
  EXPECT_EQ(defaults.text("walking.t_ss"), ParameterSet().text("walking.t_ss"));
}

TEST(Parameters, MapOntoTheSimulationConfiguration) {
  ParameterSet p;
  p.set("walking.turn_angle", "10");
  p.set("learning.mode", "commanded");
  p.set("learning.learner", "previous-iteration");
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

// model/ opens no file: the database learning.prelearn names comes from the caller
// (io/input_file.h: load_simulation_config), and a caller that forgot it is stopped.
TEST(Parameters, TheSimulationConfigurationNeedsTheDatabaseItsKeyNames) {
  ParameterSet p;
  EXPECT_TRUE(to_simulation_config(p).prelearned.empty());
  p.set("learning.prelearn", "db.json");
  EXPECT_THROW(to_simulation_config(p), std::logic_error);
  EXPECT_EQ(parameter_of([&] { load_simulation_config(p); }), "learning.prelearn");  // no such file
}

// ---- old key names (docs/configuration.md, "Old key names") --------------------------------

// A value of `s` that is valid and not its default, so that reaching the key is visible.
std::string other_value(const ParameterSpec& s) {
  using T = ParameterSpec::Type;
  switch (s.type) {
    case T::kReal:
    case T::kInteger: {
      const double def = std::stod(s.default_value);
      double v = def < s.max ? def + 0.5 * (s.max - def) : def - 0.5 * (def - s.min);
      if (s.type == T::kInteger) v = std::floor(v) == def ? def + 1 : std::floor(v);
      std::ostringstream os;
      os << v;
      return os.str();
    }
    case T::kBoolean:
      return s.default_value == "true" ? "false" : "true";
    case T::kChoice:
      return s.choices.at(1);
    case T::kPath:
      return "db.json";
    default:
      return "x";
  }
}

// `key: value` as a file writes it: dotted, or nested under the key's first section.
std::string yaml_line(const std::string& key, const std::string& value, bool nested) {
  const auto dot = key.find('.');
  if (!nested || dot == std::string::npos) return key + ": " + value + "\n";
  return key.substr(0, dot) + ":\n  " + key.substr(dot + 1) + ": " + value + "\n";
}

std::map<std::string, std::string> settings_of(const ParameterSet& p) {
  std::map<std::string, std::string> out;
  for (const ParameterSpec& s : p.specs()) out[s.key] = p.text(s.key);
  return out;
}

size_t count_of(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// Each old name, in every table that holds its key, nested and dotted in a file and by --set,
// gives the settings its key gives, with one note naming both; the key itself gives no note.
TEST(KeyAliases, EachOldNameReachesTheSettingOfItsKey) {
  testing_support::ScratchDir dir("key_aliases");
  size_t checked = 0;
  for (const KeyAlias& a : key_aliases()) {
    EXPECT_NE(std::string(a.alias), a.key);
    for (const std::vector<ParameterSpec>* table : {&simulation_parameters(), &gain_file_parameters()}) {
      if (canonical_key(a.alias, *table) != a.key) continue;  // the key is not in this table
      const ParameterSpec* spec = nullptr;
      for (const ParameterSpec& s : *table) {
        if (s.key == a.key) spec = &s;
      }
      const std::string value = other_value(*spec);
      ASSERT_NE(value, spec->default_value) << a.key;
      for (const bool nested : {false, true}) {
        const std::string old_file = dir / "old.yaml", new_file = dir / "new.yaml";
        std::ofstream(old_file) << yaml_line(a.alias, value, nested);
        std::ofstream(new_file) << yaml_line(a.key, value, nested);
        std::ostringstream old_notes, new_notes, set_notes;
        ParameterSet by_old(*table), by_new(*table), by_set(*table);
        by_old.notes_to(&old_notes);
        by_new.notes_to(&new_notes);
        by_set.notes_to(&set_notes);
        load_yaml_file(by_old, old_file);
        load_yaml_file(by_new, new_file);
        by_set.set(a.alias, value);
        EXPECT_EQ(by_new.text(a.key), value) << a.key;
        EXPECT_EQ(settings_of(by_old), settings_of(by_new)) << a.alias << (nested ? " nested" : " dotted");
        EXPECT_EQ(settings_of(by_set), settings_of(by_new)) << a.alias;
        for (const std::string& notes : {old_notes.str(), set_notes.str()}) {
          EXPECT_EQ(count_of(notes, "\n"), 1u) << a.alias << ": " << notes;
          EXPECT_NE(notes.find("`" + std::string(a.alias) + "`"), std::string::npos) << notes;
          EXPECT_NE(notes.find("`" + std::string(a.key) + "`"), std::string::npos) << notes;
        }
        EXPECT_EQ(new_notes.str(), "") << a.key;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2 * key_aliases().size());  // every old name in one table at least
}

// The note on an old name comes once per set, however often and however the name is given; two
// old names, two notes.
TEST(KeyAliases, TheNoteIsPrintedOnce) {
  testing_support::ScratchDir dir("key_alias_note");
  std::ofstream(dir / "c.yaml") << "walk: {t_ss: 0.7}\nilc.kl_lateral: 0.5\n";
  std::ostringstream notes;
  ParameterSet p;
  p.notes_to(&notes);
  load_yaml_file(p, dir / "c.yaml");
  p.set("walk.t_ss", "0.8");
  p.set_assignment("walk.t_ss=0.6");
  p.set("ilc.kl_lateral", "0.4");
  EXPECT_EQ(count_of(notes.str(), "`walk.t_ss` is the old name of `walking.t_ss`"), 1u) << notes.str();
  EXPECT_EQ(count_of(notes.str(), "`ilc.kl_lateral` is the old name of `learning.kl_lateral`"), 1u);
  EXPECT_EQ(count_of(notes.str(), "\n"), 2u) << notes.str();
  EXPECT_DOUBLE_EQ(p.real("walking.t_ss"), 0.6);  // the last --set, as for the key itself
  EXPECT_DOUBLE_EQ(p.real("learning.kl_lateral"), 0.4);
  // Reading under the key's name notes nothing.
  std::ostringstream quiet;
  ParameterSet q;
  q.notes_to(&quiet);
  q.set("walking.t_ss", "0.8");
  EXPECT_DOUBLE_EQ(q.real("walk.t_ss"), 0.8);  // a lookup by the old name reads the key
  EXPECT_EQ(quiet.str(), "");
}

// A file with a key and its old name: refused, naming both, when the values differ; the same
// value is one setting.
TEST(KeyAliases, AKeyAndItsOldNameWithDifferentValuesAreRefused) {
  testing_support::ScratchDir dir("key_alias_both");
  struct Case {
    std::vector<ParameterSpec> table;
    std::string text, named, other;
  };
  const std::vector<Case> cases = {
      {simulation_parameters(), "walk.t_ss: 0.7\nwalking.t_ss: 0.8\n", "walking.t_ss", "walk.t_ss"},
      {simulation_parameters(), "walking: {t_ss: 0.7}\nwalk: {t_ss: 0.8}\n", "walk.t_ss", "walking.t_ss"},
      {simulation_parameters(), "ilc: {dt: 0.02}\nwalking.dt_ilc: 0.01\n", "walking.dt_ilc", "ilc.dt"},
      {simulation_parameters(), "controller.kxi: 3\nmodel: {kxi: 5}\n", "model.kxi", "controller.kxi"},
      {gain_file_parameters(), "learning: {turn_angle: 10}\nwalking: {turn_angle: 5}\n", "walking.turn_angle",
       "learning.turn_angle"},
      // two old names of one key
      {simulation_parameters(), "walk.turn_angle: 10\nlearning.turn_angle: 5\n", "learning.turn_angle",
       "walk.turn_angle"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "both.yaml") << c.text;
    ParameterSet p(c.table);
    p.notes_to(nullptr);
    EXPECT_EQ(parameter_of([&] { load_yaml_file(p, dir / "both.yaml"); }), c.named) << c.text;
    const std::string m = message_of([&] { load_yaml_file(p, dir / "both.yaml"); });
    EXPECT_NE(m.find("`" + c.other + "`"), std::string::npos) << m;
    EXPECT_NE(m.find(dir / "both.yaml"), std::string::npos) << m;
    EXPECT_TRUE(p.is_default(canonical_key(c.named, c.table))) << "a refused file set " << c.named;
  }
  // The same value, also when typed otherwise (a number is compared as a number).
  for (const char* text :
       {"walk.t_ss: 0.7\nwalking: {t_ss: 0.7}\n", "walking.t_ss: 0.70\nwalk.t_ss: 7e-1\n"}) {
    std::ofstream(dir / "same.yaml") << text;
    ParameterSet p;
    p.notes_to(nullptr);
    load_yaml_file(p, dir / "same.yaml");
    EXPECT_DOUBLE_EQ(p.real("walking.t_ss"), 0.7) << text;
  }
}

// Names that are neither a key nor an old name of a key of the table are refused as before: an
// old section with a new leaf, an old name whose key is in the other table, a typo.
TEST(KeyAliases, UnknownKeysAreStillRefused) {
  ParameterSet sim, gains(gain_file_parameters());
  sim.notes_to(nullptr);
  gains.notes_to(nullptr);
  for (const char* key : {"walk.dt_ilc", "ilc.turn_angle", "controller.b", "walk", "ilc.dt_ilc"}) {
    EXPECT_EQ(parameter_of([&] { sim.set(key, "0.5"); }), key);
    EXPECT_NE(message_of([&] { sim.set(key, "0.5"); }).find("unknown key"), std::string::npos) << key;
  }
  // ilc.enabled names learning.enabled, which a gains file does not have.
  EXPECT_EQ(parameter_of([&] { gains.set("ilc.enabled", "false"); }), "ilc.enabled");
  EXPECT_NE(message_of([&] { gains.set("ilc.enabled", "false"); }).find("unknown key"), std::string::npos);
  // A typo of an old name suggests its key.
  EXPECT_NE(message_of([&] { sim.set("walk.tss", "0.5"); }).find("did you mean `walking.t_ss`?"),
            std::string::npos);
  // A value out of range under an old name names the old name, as typed.
  EXPECT_EQ(parameter_of([&] { sim.set("walk.t_ss", "99"); }), "walk.t_ss");
  EXPECT_TRUE(sim.is_default("walking.t_ss"));
}

}  // namespace
}  // namespace oilc

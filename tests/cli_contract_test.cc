// The bad-input contract of every command, table-driven: each option of each command (read from
// the binary's own --help, so that a new option cannot be left out), each key of a gains file
// and of a simulator configuration, given an empty, NaN, infinite, overflowing or wrong-type
// value, must give exit status 2, a message naming the parameter as the user typed it (the flag
// `--t-iter`, the configuration key `learning.kf_ss`, the gains-file key `learning.kf_ss`), and leave
// the working directory as it was: no file created, no existing output changed (bytes and
// modification time).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "analysis/gain_check.h"
#include "model/parameters.h"
#include "tests/sanitized_build.h"
#include "tests/test_support.h"

namespace {

namespace fs = std::filesystem;
using oilc::ParameterSpec;
using oilc::testing_support::ScratchDir;

using oilc::testing_support::Outcome;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The words of a command: "eig" or a command with its subcommand, "prelearn predict".
std::vector<std::string> words(const std::string& command) {
  std::vector<std::string> w;
  std::istringstream in(command);
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// Runs oilc with `args` in `cwd` (so that a stray relative output would land there and be seen).
Outcome run(const std::string& cwd, const std::vector<std::string>& args, const std::string& env = "") {
  std::string cmd = "cd " + quote(cwd) + " && " + env + " timeout 300 " + quote(OILC_BINARY);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " 2>&1";
  return oilc::testing_support::run_shell(cmd);
}

// What a directory holds: name -> (bytes, modification time).
using Snapshot = std::map<std::string, std::pair<std::string, fs::file_time_type>>;
Snapshot snapshot(const std::string& dir) {
  Snapshot s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    std::string bytes;
    if (e.is_regular_file()) {
      std::ifstream f(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      bytes = ss.str();
    }
    s[fs::relative(e.path(), dir).string()] = {bytes, fs::last_write_time(e.path())};
  }
  return s;
}

// `name` appears in `text` as a whole name: "--kf" is not found inside "--kf-ds", "walking.dt_ilc"
// not inside "ilc.dt_x".
bool names(const std::string& text, const std::string& name) {
  auto word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  };
  for (size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
    const bool before = at == 0 || !word(text[at - 1]) || (text[at - 1] == '-' && name[0] != '-');
    const size_t end = at + name.size();
    // A trailing '.' ends a sentence, not a longer key.
    const bool after = end == text.size() || !word(text[end]) ||
                       (text[end] == '.' && (end + 1 == text.size() || !word(text[end + 1])));
    if (before && after) return true;
  }
  return false;
}

struct OptionInfo {
  std::string flag;  // "--waypoints"
  std::string type;  // INT, UINT, FLOAT, TEXT or "" for a flag
};

// The options of `oilc COMMAND --help` (CLI11's layout: "  --name TYPE[:...] [default] text").
std::vector<OptionInfo> options_of(const std::string& cwd, const std::string& command) {
  std::vector<std::string> args = words(command);
  args.push_back("--help");
  const Outcome help = run(cwd, args);
  EXPECT_EQ(help.status, 0) << command << ": " << help.out;
  std::vector<OptionInfo> out;
  const std::regex line(
      R"(^\s+(?:-[a-zA-Z],)?(--[a-z0-9][a-z0-9-]*)(?:\s+(INT|UINT|FLOAT|TEXT|BOOLEAN)(?=[\s:=]|$))?)");
  std::istringstream in(help.out);
  std::string l;
  while (std::getline(in, l)) {
    std::smatch m;
    if (std::regex_search(l, m, line) && m[1] != "--help") out.push_back({m[1], m[2]});
  }
  return out;
}

// The (sub)commands `oilc [COMMAND] --help` lists.
std::vector<std::string> commands_of(const std::string& cwd, const std::string& command = "") {
  std::vector<std::string> args = words(command);
  args.push_back("--help");
  const Outcome help = run(cwd, args);
  EXPECT_EQ(help.status, 0) << help.out;
  std::vector<std::string> out;
  const std::regex line(R"(^\s+([a-z][a-z-]*)\s{2,}\S)");
  std::istringstream in(help.out);
  std::string l;
  bool in_subcommands = false;
  while (std::getline(in, l)) {
    if (l.rfind("Subcommands:", 0) == 0) in_subcommands = true;
    std::smatch m;
    if (in_subcommands && std::regex_search(l, m, line)) out.push_back(m[1]);
  }
  return out;
}

// Files the commands read and write; the outputs exist beforehand so that a refused run that
// wrote anyway would be seen.
class Contract : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("contract");
    const std::string d = dir_->path();
    std::ofstream(*dir_ / "gains.yaml")
        << "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
           "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n";
    std::ofstream(*dir_ / "boxed.yaml")
        << "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n"
           "learning: {kf_ss: 1, kf_ds: 1, kl_sagittal: 0.5, kl_lateral: 0.5}\n"
           "uncertainty: {mass_error: [-0.1, 0.1]}\n";
    std::ofstream(*dir_ / "config.yaml") << "walking: {iterations: 1}\n";
    ASSERT_EQ(run(d, {"simulate", "--set", "walking.iterations=1", "--set", "disturbance.force_lateral=30",
                      "--trajectory-csv", "walk.csv"})
                  .status,
              0);
    ASSERT_EQ(run(d, {"sweep", "--quiet", "--waypoints", "2", "--kl", "0,1", "--shard", "0/1", "--output",
                      "s0.csv"})
                  .status,
              0);
    for (const char* f : {"out.csv", "out.csv.json", "traj.csv", "u.yaml", "merged.csv", "merged.csv.json"}) {
      std::ofstream(*dir_ / f) << "previous contents of " << f << "\n";
    }
    ASSERT_EQ(run(d, {"prelearn", "build", "--quiet", "--output", "db.json"}).status, 0);
    fs::create_directory(*dir_ / "folder");
    // Inputs that are not regular files: a FIFO would block a reader that opened it.
    for (const char* f : {"fifo.json", "fifo.csv", "fifo.csv.json"}) {
      ASSERT_EQ(::mkfifo((*dir_ / f).c_str(), 0644), 0) << f;
    }
    fs::create_symlink("s0.csv", *dir_ / "link.csv");  // an output that resolves to an input
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

 public:
  // A valid invocation of each command that would run quickly; a bad value of one option
  // replaces that option. Every command of `oilc --help` must have one (a new command is not
  // forgotten), and every command that has one gets the option contract below.
  static const std::map<std::string, std::vector<std::pair<std::string, std::string>>>& bases() {
    static const std::map<std::string, std::vector<std::pair<std::string, std::string>>> b = {
        {"simulate", {{"--set", "walking.iterations=1"}, {"--trajectory-csv", "traj.csv"}}},
        {"keys", {}},
        {"eig", {{"--waypoints", "12"}, {"--t-iter", "0.6"}}},
        {"fixed-point", {{"--no-simulation", ""}}},
        {"prelearn build", {{"--quiet", ""}, {"--output", "db.json"}}},
        {"prelearn predict", {{"--database", "db.json"}}},
        {"prelearn validate", {{"--database", "db.json"}}},
        {"noise", {{"--waypoints", "12"}, {"--t-iter", "0.6"}}},
        {"frequency", {{"--waypoints", "12"}, {"--t-iter", "0.6"}, {"--output", "h.csv"}}},
        {"sweep", {{"--quiet", ""}, {"--waypoints", "2"}, {"--output", "out.csv"}}},
        {"merge", {{"--output", "merged.csv"}, {"", "s0.csv"}}},
        {"locus", {{"--waypoints", "4"}, {"--steps", "5"}, {"--output", "out.csv"}}},
        {"boundary", {{"--waypoints", "4"}, {"--kf", "1"}}},
        {"region",
         {{"--quiet", ""},
          {"--waypoints", "4"},
          {"--kf", "0.5,1"},
          {"--kl", "0,1"},
          {"--output", "out.csv"}}},
        {"check", {{"--gains", "gains.yaml"}}},
        {"robust", {{"--quiet", ""}, {"--gains", "boxed.yaml"}, {"--grid", "2"}}},
        {"tune", {{"--gains", "gains.yaml"}, {"--max-evaluations", "10"}}},
        {"fit", {{"--log", "walk.csv"}, {"--uncertainty-out", "u.yaml"}}},
        {"validate", {{"--quiet", ""}, {"--gains", "gains.yaml"}, {"--iterations", "10"}}},
        {"claims", {}},
        {"report", {{"--output", "folder"}}},
        {"bench", {{"--quick", ""}, {"--no-numpy", ""}}},
    };
    return b;
  }

 protected:
  static std::vector<std::string> with(const std::string& command, const std::string& flag,
                                       const std::string& value) {
    std::vector<std::string> args = words(command);
    for (const auto& [f, v] : bases().at(command)) {
      if (f == flag) continue;
      if (!f.empty()) args.push_back(f);
      if (!v.empty()) args.push_back(v);
    }
    if (!flag.empty()) args.push_back(flag);
    args.push_back(value);
    return args;
  }

  // Runs the case and checks the three promises; `name` is what the message must name.
  void expect_refused(const std::vector<std::string>& args, const std::string& name,
                      const std::string& env = "") {
    const Snapshot before = snapshot(dir_->path());
    const Outcome r = run(dir_->path(), args, env);
    std::string shown;
    for (const auto& a : args) shown += " " + quote(a);
    EXPECT_EQ(r.status, 2) << "oilc" << shown << "\n" << r.out;
    EXPECT_TRUE(names(r.out, name)) << "oilc" << shown << ": the message does not name " << name << "\n"
                                    << r.out;
    EXPECT_EQ(r.out.find("terminate called"), std::string::npos) << r.out;
    const Snapshot after = snapshot(dir_->path());
    EXPECT_TRUE(before == after) << "oilc" << shown << " created or changed a file";
    if (before != after) {  // put the directory back for the next case
      for (const auto& [name, entry] : after) {
        if (!before.count(name)) fs::remove_all(*dir_ / name);
      }
      for (const auto& [name, entry] : before) {
        if (!entry.first.empty() || fs::is_regular_file(*dir_ / name)) {
          std::ofstream(*dir_ / name, std::ios::binary) << entry.first;
        }
      }
    }
  }

  static ScratchDir* dir_;
};
ScratchDir* Contract::dir_ = nullptr;

// Options whose value is a path or a program rather than a number, a list or a choice; each
// gets the path cases instead.
const std::set<std::string> kInputPaths = {"--config", "--gains", "--log", "--robust", "--database"};
const std::set<std::string> kOutputPaths = {"--output", "--trajectory-csv", "--uncertainty-out"};
// bench's Python and script are run only for the numpy comparison (the base turns it off).
const std::set<std::string> kPrograms = {"--python", "--numpy-script"};
// Options whose every text is valid: KEY=VALUE has its own cases below.
const std::set<std::string> kFreeText = {"--set", "--gains-set"};

std::vector<std::string> bad_numbers(const std::string& type) {
  std::vector<std::string> v = {"", "nan", "NaN", "inf", "-inf", "1e400", "-1e400", "abc", "1,2", "0x"};
  if (type == "INT" || type == "UINT") {
    v.insert(v.end(), {"99999999999999999999", "-99999999999999999999", "1.5", "2147483648"});
  }
  return v;
}

// A text option that is a list, range, choice, shard or similar: none of these is valid.
const std::vector<std::string> kBadTexts = {"",        "nan",   "inf",   "1e400", "abc",
                                            "1:abc:2", "nan:1", "1:2:0", ",",     ":"};

TEST_F(Contract, EveryCommandHasABaseInvocation) {
  const auto commands = commands_of(dir_->path());
  ASSERT_GE(commands.size(), 16u) << "the --help parse found too few commands";
  for (const auto& c : commands) {
    // A command with subcommands has a base invocation for each ("prelearn build", ...).
    const std::vector<std::string> subcommands = commands_of(dir_->path(), c);
    if (subcommands.empty()) {
      EXPECT_TRUE(bases().count(c)) << "no base invocation for `oilc " << c << "`";
    }
    for (const auto& sub : subcommands) {
      EXPECT_TRUE(bases().count(c + " " + sub)) << "no base invocation for `oilc " << c << " " << sub << "`";
    }
  }
  for (const auto& [c, args] : bases()) {
    EXPECT_NE(std::find(commands.begin(), commands.end(), words(c)[0]), commands.end()) << c;
  }
}

TEST_F(Contract, TheHelpParseSeesTheOptionsAndTheirTypes) {
  // Guards the parser above: if CLI11 changed its layout, the loops below would test nothing.
  const auto eig = options_of(dir_->path(), "eig");
  std::map<std::string, std::string> types;
  for (const auto& o : eig) types[o.flag] = o.type;
  EXPECT_EQ(types["--waypoints"], "INT");
  EXPECT_EQ(types["--t-iter"], "FLOAT");
  EXPECT_EQ(types["--kf-ds"], "FLOAT");
  EXPECT_EQ(types["--mode"], "TEXT");
  EXPECT_TRUE(types.count("--json"));
  EXPECT_EQ(types["--json"], "");
  EXPECT_GE(eig.size(), 20u);
}

// One test per command, so that a failure says where.
class ContractOptions : public Contract, public ::testing::WithParamInterface<std::string> {};

TEST_P(ContractOptions, BadValuesOfEveryOptionAreRefusedByTheFlag) {
  const std::string command = GetParam();
  const auto options = options_of(dir_->path(), command);
  long tested = 0;
  std::map<std::string, size_t> turns;  // per list of bad values: the options that took it
  for (const OptionInfo& o : options) {
    if (o.type.empty() || kPrograms.count(o.flag) || kFreeText.count(o.flag)) continue;
    std::vector<std::string> values;
    if (kInputPaths.count(o.flag)) {
      values = {"", "missing.yaml", "folder", "."};
    } else if (kOutputPaths.count(o.flag)) {
      values = {"", "folder", "no/such/folder/x.csv", "."};
      if (command == "report") values = {"", "gains.yaml"};  // a folder is its output
    } else if (o.type == "TEXT") {
      values = kBadTexts;
    } else {
      values = bad_numbers(o.type);
    }
    // Under the sanitizers (half a second per process of the instrumented binary) the first
    // option of each kind (its list of bad values) gets every value, the others one each, in
    // turn (tests/sanitized_build.h).
    if (oilc::testing_support::kSanitizedBuild && !values.empty()) {
      size_t& turn = turns[values.front() + "|" + values.back() + "|" + std::to_string(values.size())];
      if (turn > 0) values = {values[turn % values.size()]};
      ++turn;
    }
    for (const auto& v : values) {
      expect_refused(with(command, o.flag, v), o.flag);
      ++tested;
    }
  }
  if (command != "keys" && command != "claims") {
    EXPECT_GT(tested, 0) << command;
  }
}

std::vector<std::string> commands_with_bases() {
  std::vector<std::string> c;
  for (const auto& entry : Contract::bases()) c.push_back(entry.first);
  return c;
}

INSTANTIATE_TEST_SUITE_P(AllCommands, ContractOptions, ::testing::ValuesIn(commands_with_bases()),
                         [](const auto& info) {
                           std::string s = info.param;
                           for (char& c : s) c = (c == '-' || c == ' ') ? '_' : c;
                           return s;
                         });

// Bad values a key of either table must refuse, by its type.
std::vector<std::string> bad_values(const ParameterSpec& s) {
  using T = ParameterSpec::Type;
  switch (s.type) {
    case T::kReal:
      return {"", "nan", ".nan", "inf", ".inf", "-.inf", "1e400", "abc", "[1, 2]", "{a: 1}", "1.0.0"};
    case T::kInteger:
      return {"",    "nan", ".inf",  "1e400", "99999999999999999999", "-99999999999999999999",
              "1.5", "abc", "[1, 2]"};
    case T::kInterval:
      return {"",          "0.1",        "[0.1]",    "[0, nan]",  "[nan, 0]",
              "[0, .inf]", "[1e400, 0]", "[abc, 1]", "[0, 1, 2]", "[0, 99999999999999999999]",
              "{a: 1}"};
    case T::kBoolean:
      return {"", "nan", "1e400", "abc", "[1, 2]", "yes please"};
    case T::kChoice:
      return {"", "nan", "1e400", "abc", "[1, 2]"};
    case T::kPath:  // a file that must exist and be readable as its kind (e.g. learning.prelearn)
      return {"", "missing.json", ".", "gains.yaml", "[1, 2]", "{a: 1}"};
    case T::kText:  // a name (a link of the humanoid's URDF): any non-empty text, checked where used
      return {"", "[1, 2]", "{a: 1}"};
  }
  return {};
}

// Writes `key: value` nested (`a: {b: value}`) or dotted (`a.b: value`).
std::string yaml_line(const std::string& key, const std::string& value, bool nested) {
  const auto dot = key.find('.');
  if (!nested || dot == std::string::npos) return key + ": " + value + "\n";
  return key.substr(0, dot) + ":\n  " + key.substr(dot + 1) + ": " + value + "\n";
}

// Every key in Release; under the sanitizers (a few hundred processes of the instrumented
// binary each, 11 minutes per test) the first key of each type, which runs every bad value
// through the parser of that type (tests/sanitized_build.h).
std::vector<ParameterSpec> sample_under_sanitizers(const std::vector<ParameterSpec>& all) {
  if (!oilc::testing_support::kSanitizedBuild) return all;
  std::vector<ParameterSpec> sample;
  for (const ParameterSpec& s : all) {
    const bool seen =
        std::any_of(sample.begin(), sample.end(), [&](const ParameterSpec& t) { return t.type == s.type; });
    if (!seen) sample.push_back(s);
  }
  return sample;
}

TEST_F(Contract, BadValuesOfEveryGainsFileKeyAreRefusedByTheKey) {
  const std::string file = *dir_ / "bad_gains.yaml";
  bool nested = false;
  for (const ParameterSpec& s : sample_under_sanitizers(oilc::gain_file_parameters())) {
    for (const std::string& v : bad_values(s)) {
      nested = !nested;
      {
        std::ofstream f(file);
        f << "walking: {t_ss: 0.25, t_ds: 0.05}\n" << yaml_line(s.key, v, nested);
      }
      // `walking.t_ss` and `walking.t_ds` are written again by the case itself: give the key
      // alone then.
      if (s.key.rfind("walking.", 0) == 0) std::ofstream(file) << yaml_line(s.key, v, nested);
      for (const auto& args : std::vector<std::vector<std::string>>{
               {"check", "--gains", file},
               {"tune", "--gains", file, "--max-evaluations", "10"},
               {"robust", "--quiet", "--grid", "2", "--gains", file},
               {"region", "--quiet", "--waypoints", "4", "--kf", "1", "--kl", "0,1", "--robust", file}}) {
        expect_refused(args, s.key);
      }
    }
  }
  fs::remove(file);
}

TEST_F(Contract, BadValuesOfEveryConfigurationKeyAreRefusedByTheKey) {
  const std::string file = *dir_ / "bad_config.yaml";
  bool nested = false;
  for (const ParameterSpec& s : sample_under_sanitizers(oilc::simulation_parameters())) {
    for (const std::string& v : bad_values(s)) {
      nested = !nested;
      std::ofstream(file) << yaml_line(s.key, v, nested);
      expect_refused(
          {"simulate", "--set", "walking.iterations=1", "--trajectory-csv", "traj.csv", "--config", file},
          s.key);
      // --set takes the text after '=' as it is (no YAML): "[1, 2]" is the text "[1, 2]".
      expect_refused({"simulate", "--set", "walking.iterations=1", "--trajectory-csv", "traj.csv", "--set",
                      s.key + "=" + v},
                     s.key);
    }
  }
  fs::remove(file);
}

TEST_F(Contract, MalformedAssignmentsAndFilesAreRefusedByTheOption) {
  for (const std::string& a :
       {std::string(""), std::string("="), std::string("=1"), std::string("walking.t_ss")}) {
    expect_refused({"simulate", "--set", a, "--trajectory-csv", "traj.csv"}, "--set");
  }
  expect_refused({"simulate", "--set", "no.such_key=1", "--trajectory-csv", "traj.csv"}, "no.such_key");
  const std::string file = *dir_ / "bad_file.yaml";
  for (const std::string& text :
       {std::string(""), std::string("# only a comment\n"), std::string("[1, 2]\n"),
        std::string("a: 1\n---\nb: 2\n"), std::string("{[a]: 1}\n"), std::string("key: [\n"),
        std::string("\t- x\n"), std::string("just text\n")}) {
    std::ofstream(file) << text;
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"check", "--gains", file},
             {"tune", "--gains", file},
             {"robust", "--quiet", "--gains", file},
             {"region", "--quiet", "--waypoints", "4", "--kf", "1", "--kl", "0,1", "--robust", file}}) {
      expect_refused(args, args[0] == "region" ? "--robust" : "--gains");
    }
    // An empty configuration (or comments only) is every default, by design.
    if (text.empty() || text[0] == '#') continue;
    expect_refused({"simulate", "--config", file, "--trajectory-csv", "traj.csv"}, "--config");
  }
  fs::remove(file);
  // merge: a shard that does not exist, a folder, the output among the inputs.
  expect_refused({"merge", "--output", "merged.csv", "missing.csv"}, "missing.csv.json");
  expect_refused({"merge", "--output", "merged.csv", "folder"}, "folder.json");
}

// The cases of issue 9, each by the parameter it must name.
TEST_F(Contract, TheCasesOfTheReliabilityIssue) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"eig", "--kf-ds", "nan"}, "--kf-ds"},
      {{"eig", "--kl-sagittal", "nan"}, "--kl-sagittal"},
      {{"region", "--quiet", "--kl-sagittal", "nan"}, "--kl-sagittal"},
      {{"locus", "--kf-ds", "nan"}, "--kf-ds"},
      {{"eig", "--kf", ""}, "--kf"},
      {{"check", "--gains", "gains.yaml", "--margin", ""}, "--margin"},
      {{"fixed-point", "--force-lateral", ""}, "--force-lateral"},
      {{"locus", "--from", ""}, "--from"},
      {{"boundary", "--kf", ""}, "--kf"},
      {{"check", "--gains", "folder"}, "--gains"},
      {{"simulate", "--config", "folder"}, "--config"},
      {{"tune", "--gains", "gains.yaml", "--kl-range", "-1e7:1e7"}, "--kl-range"},
      {{"sweep", "--quiet", "--t", "-1", "--output", "out.csv"}, "--t"},
      {{"fixed-point", "--t-iter", "1e300"}, "--t-iter"},
      {{"fixed-point", "--mass", "1e-300"}, "--mass"},
      {{"eig", "--turn-angle", "181"}, "--turn-angle"},
      {{"sweep", "--quiet", "--waypoints", "100000001", "--output", "out.csv"}, "--waypoints"},
      {{"sweep", "--quiet", "--t", "0.01", "--t-iter", "2.4", "--output", "out.csv"}, "--t-iter"},
      {{"sweep", "--quiet", "--threads", "-1", "--output", "out.csv"}, "--threads"},
      {{"region", "--quiet", "--threads", "-1"}, "--threads"},
      {{"bench", "--quick", "--no-numpy", "--threads", "-1"}, "--threads"},
      {{"sweep", "--quiet", "--waypoints", "2", "--output", "folder"}, "--output"},
      {{"locus", "--steps", "1"}, "--steps"},
      {{"locus", "--from", "2", "--to", "1"}, "--from"},
      {{"locus", "--over", "t_iter", "--from", "-1", "--to", "1"}, "--from"},
      {{"locus", "--over", "kf", "--from", "-1e7", "--to", "1"}, "--from"},
      {{"eig", "--waypoints", "0"}, "--waypoints"},
      {{"eig", "--t-iter", "0"}, "--t-iter"},
      {{"eig", "--ds-share", "2"}, "--ds-share"},
      {{"eig", "--b", "-1"}, "--b"},
      {{"eig", "--kxi", "0"}, "--kxi"},
      {{"eig", "--kf", "1e7"}, "--kf"},
      {{"eig", "--kl", "-1e7"}, "--kl"},
      {{"eig", "--mass-error", "5"}, "--mass-error"},
      {{"eig", "--height-error", "5"}, "--height-error"},
      {{"eig", "--actuation-lag", "-1"}, "--actuation-lag"},
      {{"eig", "--delay-samples", "2"}, "--delay-samples"},
      {{"eig", "--sample-time", "-1"}, "--sample-time"},
      {{"eig", "--sample-time", "0.003"}, "--sample-time"},
      {{"eig", "--lowpass-cutoff", "0"}, "--lowpass-cutoff"},
      {{"eig", "--terminal", "printed", "--waypoints", "1"}, "--terminal"},
      {{"eig", "--method", "poly", "--kf-ds", "0.5"}, "--method"},
      {{"eig", "--list", "-1"}, "--list"},
      {{"boundary", "--kf", "1", "--range", "1:0"}, "--range"},
      {{"boundary", "--kf", "1", "--tolerance", "0"}, "--tolerance"},
      {{"boundary", "--kf", "1", "--kl", "1", "--critical-t-iter", "--t-range", "2:1"}, "--t-range"},
      {{"fixed-point", "--sim-dt", "0"}, "--sim-dt"},
      {{"fit", "--log", "walk.csv", "--from", "5", "--to", "1"}, "--from"},
      {{"fit", "--log", "walk.csv", "--max-delay", "-1"}, "--max-delay"},
      {{"simulate", "--decimation", "0"}, "--decimation"},
  };
  for (const auto& [args, name] : cases) expect_refused(args, name);
}

// Round 3: a YAML key given twice is read as the union of both by yaml-cpp and as the last one
// by PyYAML: refused at any depth, by its name.
TEST_F(Contract, ARepeatedYamlKeyIsRefusedAtAnyDepth) {
  const std::string file = *dir_ / "repeated.yaml";
  const std::string gains = "walking: {t_ss: 0.25, t_ds: 0.05, dt_ilc: 0.05}\n";
  const std::vector<std::pair<std::string, std::string>> gains_files = {
      {gains + "learning: {kf_ss: 1, kf_ds: 1}\nlearning: {kl_sagittal: 0.5, kl_lateral: 0.5}\n", "learning"},
      {gains + "learning: {kf_ss: 1, kf_ss: 0.5}\n", "learning.kf_ss"},
      {gains + "uncertainty: {mass_error: [-0.1, 0.1]}\nuncertainty: {actuation_lag: [0, 0.01]}\n",
       "uncertainty"},
      {gains + "uncertainty:\n  mass_error: [-0.1, 0.1]\n  mass_error: [0, 0.2]\n", "uncertainty.mass_error"},
      {"walking: {t_ss: 0.25, t_ds: 0.05, t_ss: 0.3}\n", "walking.t_ss"},
      // the gains files' old name of the turn, with another value than its key
      {gains + "learning: {turn_angle: 10}\nwalking.turn_angle: 0\n", "learning.turn_angle"},
  };
  for (const auto& [text, name] : gains_files) {
    std::ofstream(file) << text;
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"check", "--gains", file},
             {"tune", "--gains", file, "--max-evaluations", "10"},
             {"robust", "--quiet", "--grid", "2", "--gains", file},
             {"region", "--quiet", "--waypoints", "4", "--kf", "1", "--kl", "0,1", "--robust", file}}) {
      expect_refused(args, name);
    }
  }
  const std::vector<std::pair<std::string, std::string>> configs = {
      {"walking: {iterations: 1}\nwalking: {t_ss: 0.7}\n", "walking"},
      {"walking: {iterations: 1, iterations: 2}\n", "walking.iterations"},
      {"measurement: {type: dcm-model, type: ideal}\n", "measurement.type"},
      {"walking:\n  t_ss: {a: 1, a: 2}\n", "walking.t_ss.a"},  // three deep (and a map where a value goes)
      {"walking.t_ss: 0.7\nwalking.t_ss: 0.8\n", "walking.t_ss"},
      // a key and its old name with different values (docs/configuration.md, "Old key names")
      {"walking.t_ss: 0.7\nwalk: {t_ss: 0.8}\n", "walk.t_ss"},
  };
  for (const auto& [text, name] : configs) {
    std::ofstream(file) << text;
    expect_refused(
        {"simulate", "--set", "walking.iterations=1", "--trajectory-csv", "traj.csv", "--config", file},
        name);
  }
  // A sample set: the top-level list, and two maps in one walk.
  std::ofstream(file) << "samples:\n  - {label: a, walking: {t_ss: 0.7}, walking: {t_ds: 0.2}}\n";
  expect_refused({"prelearn", "build", "--quiet", "--samples", file, "--output", "db.json"}, "walking");
  std::ofstream(file) << "samples:\n  - {label: a, walking: {t_ss: 0.7}, walk.t_ss: 0.8}\n";
  expect_refused({"prelearn", "build", "--quiet", "--samples", file, "--output", "db.json"}, "walk.t_ss");
  std::ofstream(file) << "samples:\n  - label: a\n    walking: {t_ss: 0.7, t_ss: 0.8}\n";
  expect_refused({"prelearn", "build", "--quiet", "--samples", file, "--output", "db.json"}, "walking.t_ss");
  std::ofstream(file) << "samples:\n  - {label: a}\nsamples:\n  - {label: b}\n";
  expect_refused({"prelearn", "build", "--quiet", "--samples", file, "--output", "db.json"}, "samples");
  fs::remove(file);
}

// Round 3: merge's output must not be one of its inputs, by name, through a link, or the sidecar
// of an input (the shard and its sidecar were replaced by the merged pair).
TEST_F(Contract, AMergeOutputThatIsOrResolvesToAnInputIsRefused) {
  for (const char* output : {"s0.csv", "./s0.csv", "link.csv", "s0.csv.json"}) {
    expect_refused({"merge", "--output", output, "s0.csv"}, "--output");
  }
}

// Round 3: inputs that are not regular files are refused at once, as the YAML inputs are (a FIFO
// blocked predict, validate, simulate with learning.prelearn, fit and merge). A shorter timeout than
// run()'s, so that a regression fails in seconds.
TEST_F(Contract, InputsThatAreNotRegularFilesAreRefused) {
  const std::string quick = "timeout 30";
  expect_refused({"prelearn", "predict", "--database", "fifo.json"}, "--database", quick);
  expect_refused({"prelearn", "validate", "--database", "fifo.json"}, "--database", quick);
  expect_refused({"simulate", "--set", "walking.iterations=1", "--set", "learning.prelearn=fifo.json"},
                 "learning.prelearn", quick);
  expect_refused({"fit", "--log", "fifo.json"}, "--log", quick);
  expect_refused({"merge", "--output", "merged.csv", "fifo.csv"}, "fifo.csv.json", quick);
}

}  // namespace

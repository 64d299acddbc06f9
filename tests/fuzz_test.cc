// Seeded random inputs for the parsers a user's text reaches: the range/list parser of the
// sweeps, the YAML loader of gains and configuration files, fit's log reader and merge's shard
// reader. Each input is either accepted with finite, in-range values or refused with an
// InputError; nothing else (no other exception, no crash, no NaN accepted). Properties on top:
// a printed list parses back to the same doubles, a range gives FROM + i STEP, a shard whose
// bytes changed is never merged, and an edit of a shard that leaves a parseable CSV (and a
// sidecar rewritten to match it) is refused or merges to the unsharded result.
//
// CI runs a few seconds' worth. OILC_FUZZ_SCALE=K runs K times as many inputs, OILC_FUZZ_SEED=S
// another seed (docs/testing.md records a long run).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/gain_check.h"
#include "analysis/log_fit.h"
#include "io/checksum.h"
#include "io/input_file.h"
#include "model/errors.h"
#include "model/parameters.h"
#include "model/prelearn_config.h"
#include "sweeps/grid.h"
#include "sweeps/sweep.h"
#include "tests/test_support.h"

namespace {

using oilc::InputError;
using oilc::testing_support::ScratchDir;

long scale() {
  const char* s = std::getenv("OILC_FUZZ_SCALE");
  return s ? std::max(1L, std::atol(s)) : 1L;
}
unsigned seed() {
  const char* s = std::getenv("OILC_FUZZ_SEED");
  return s ? static_cast<unsigned>(std::strtoul(s, nullptr, 10)) : 20261214u;
}

std::string random_text(std::mt19937_64& rng, const std::string& alphabet, size_t max_length) {
  std::uniform_int_distribution<size_t> len(0, max_length), pick(0, alphabet.size() - 1);
  std::string s(len(rng), ' ');
  for (char& c : s) c = alphabet[pick(rng)];
  return s;
}

// Tokens that parsers get wrong: specials, overflow, signs, separators.
const std::vector<std::string> kTokens = {
    "nan", "NaN", "inf", "-inf", "1e400", "-1e400", "1e-400", "0x1p3", "",  "99999999999999999999",
    "1.5", "-0",  "+1",  ".5",   "5.",    "1e",     "e1",     ":",     ",", "::",
    ",,",  " ",   "\t",  "0",    "-1",    "2.4",    "1e300"};

std::string random_tokens(std::mt19937_64& rng) {
  std::uniform_int_distribution<size_t> count(0, 6), pick(0, kTokens.size() - 1), sep(0, 3);
  std::string s;
  const size_t k = count(rng);
  for (size_t i = 0; i < k; ++i) {
    s += kTokens[pick(rng)];
    if (i + 1 < k) s += std::string(":,: ")[sep(rng)];
  }
  return s;
}

std::string print17(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

TEST(Fuzz, TheRangeAndListParserAcceptsOnlyFiniteValuesOrRefusesByName) {
  std::mt19937_64 rng(seed());
  const long n = 20000 * scale();
  long accepted = 0;
  for (long k = 0; k < n; ++k) {
    const std::string text = k % 2 ? random_text(rng, "0123456789.:,-+eEnaif x", 16) : random_tokens(rng);
    try {
      const oilc::ParameterValues p = oilc::parse_values("--kl", text, 100000);
      ++accepted;
      ASSERT_FALSE(p.values.empty()) << "'" << text << "'";
      ASSERT_LE(p.values.size(), 100000u) << "'" << text << "'";
      for (double v : p.values) ASSERT_TRUE(std::isfinite(v)) << "'" << text << "' gave " << v;
    } catch (const InputError& e) {
      ASSERT_EQ(e.parameter(), "--kl") << "'" << text << "': " << e.what();
    }
  }
  EXPECT_GT(accepted, 0);  // the generator reaches the accepting paths too
}

TEST(Fuzz, APrintedListParsesBackToTheSameDoubles) {
  std::mt19937_64 rng(seed() + 1);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-300, 300), count(1, 20);
  for (long k = 0; k < 5000 * scale(); ++k) {
    std::vector<double> values(static_cast<size_t>(count(rng)));
    std::string text;
    for (size_t i = 0; i < values.size(); ++i) {
      values[i] = mantissa(rng) * std::pow(10.0, exponent(rng) / 10);
      text += (i ? "," : "") + print17(values[i]);
    }
    const oilc::ParameterValues p = oilc::parse_values("--kf", text);
    ASSERT_EQ(p.values, values) << text;
  }
}

TEST(Fuzz, ARangeIsFromPlusIStepAndEndsWithinOneStepOfTo) {
  std::mt19937_64 rng(seed() + 2);
  std::uniform_real_distribution<double> from(-5.0, 5.0), span(0.0, 10.0), step(1e-3, 2.0);
  for (long k = 0; k < 5000 * scale(); ++k) {
    const double a = from(rng), s = step(rng) * (k % 2 ? 1.0 : -1.0);
    const double b = a + span(rng) * (s > 0 ? 1.0 : -1.0);
    const std::string text = print17(a) + ":" + print17(b) + ":" + print17(s);
    const oilc::ParameterValues p = oilc::parse_values("--t-iter", text);
    ASSERT_FALSE(p.values.empty()) << text;
    EXPECT_EQ(p.values.front(), a) << text;
    for (size_t i = 0; i + 1 < p.values.size(); ++i) {
      ASSERT_EQ(p.values[i], a + static_cast<double>(i) * s) << text << " at " << i;
    }
    // Every value lies between FROM and TO (up to the parser's 1e-9 step tolerance), and one
    // more step would pass TO.
    const double last = p.values.back(), tol = 1e-9 * std::max(1.0, std::abs(s)) + 1e-12 * std::abs(b);
    EXPECT_LE((last - b) * (s > 0 ? 1.0 : -1.0), tol) << text;
    EXPECT_GT((a + static_cast<double>(p.values.size()) * s - b) * (s > 0 ? 1.0 : -1.0), -tol) << text;
  }
}

// A valid gains file, as lines, to mutate.
const std::vector<std::string> kGainsLines = {"walking:",
                                              "  t_ss: 0.25",
                                              "  t_ds: 0.05",
                                              "  dt_ilc: 0.05",
                                              "learning:",
                                              "  kf_ss: 1.0",
                                              "  kf_ds: 0.5",
                                              "  kl_sagittal: 1.0",
                                              "  kl_lateral: 0.5",
                                              "  mode: commanded",
                                              "model.b: 0.3112",
                                              "measurement: ideal",
                                              "uncertainty:",
                                              "  mass_error: [-0.1, 0.1]",
                                              "  delay_samples: [0, 0]"};
const std::vector<std::string> kYamlTokens = {"nan",
                                              ".nan",
                                              ".inf",
                                              "-.inf",
                                              "1e400",
                                              "~",
                                              "null",
                                              "[",
                                              "]",
                                              "{",
                                              "}",
                                              ":",
                                              "- ",
                                              "---",
                                              "&a",
                                              "*a",
                                              "!!str",
                                              "\"",
                                              "'",
                                              "#",
                                              "\t",
                                              "",
                                              "99999999999999999999",
                                              "[1, 2, 3]",
                                              "{a: 1}",
                                              "? x",
                                              "walking.t_ss: 1"};

std::string mutate_yaml(std::mt19937_64& rng, const std::vector<std::string>& lines) {
  std::vector<std::string> l = lines;
  std::uniform_int_distribution<int> op(0, 4), edits(1, 3);
  std::uniform_int_distribution<size_t> tok(0, kYamlTokens.size() - 1);
  for (int e = edits(rng); e > 0 && !l.empty(); --e) {
    std::uniform_int_distribution<size_t> line(0, l.size() - 1);
    std::string& s = l[line(rng)];
    std::uniform_int_distribution<size_t> at(0, s.size());
    switch (op(rng)) {
      case 0:
        s.insert(at(rng), kYamlTokens[tok(rng)]);
        break;
      case 1: {  // replace the value after ':'
        const auto c = s.find(':');
        if (c != std::string::npos) s = s.substr(0, c + 1) + " " + kYamlTokens[tok(rng)];
        break;
      }
      case 2:
        l.erase(l.begin() + static_cast<long>(line(rng)));
        break;
      case 3:
        l.push_back(l[line(rng)]);
        break;  // a repeated key, maybe
      case 4:
        if (!s.empty()) s.erase(at(rng) % s.size(), 1);
        break;
    }
  }
  std::string out;
  for (const auto& s : l) out += s + "\n";
  return out;
}

// Every key of an accepted file holds a value of its type inside its range.
void expect_in_range(const oilc::ParameterSet& p, const std::string& text) {
  using T = oilc::ParameterSpec::Type;
  for (const auto& s : p.specs()) {
    if (s.type == T::kReal) {
      const double v = p.real(s.key);
      ASSERT_TRUE(std::isfinite(v) && v >= s.min && v <= s.max) << s.key << " = " << v << " from\n" << text;
    } else if (s.type == T::kInteger) {
      const long v = p.integer(s.key);
      ASSERT_TRUE(v >= s.min && v <= s.max) << s.key << " = " << v << " from\n" << text;
    } else if (s.type == T::kInterval) {
      if (const auto r = p.interval(s.key)) {
        ASSERT_TRUE(std::isfinite(r->first) && std::isfinite(r->second) && r->first <= r->second &&
                    r->first >= s.min && r->second <= s.max)
            << s.key << " from\n"
            << text;
      }
    }
  }
}

TEST(Fuzz, TheYamlLoaderAcceptsInRangeValuesOrRefusesWithAnInputError) {
  ScratchDir dir("fuzz_yaml");
  const std::string path = dir / "g.yaml";
  std::mt19937_64 rng(seed() + 3);
  long accepted = 0, refused = 0;
  for (long k = 0; k < 1500 * scale(); ++k) {
    const std::string text = mutate_yaml(rng, kGainsLines);
    std::ofstream(path, std::ios::binary) << text;
    for (bool gains : {true, false}) {
      oilc::ParameterSet p = gains ? oilc::ParameterSet(oilc::gain_file_parameters()) : oilc::ParameterSet();
      try {
        load_yaml_file(p, path, gains ? "--gains" : "--config", !gains);
        expect_in_range(p, text);
        if (gains) {  // the model of an accepted file is valid or refused by a key
          const oilc::IterationModel m = oilc::gain_file_model(p);
          EXPECT_GE(m.n, 1);
          oilc::gain_file_uncertainty(p, m.plant);
        }
        ++accepted;
      } catch (const InputError& e) {
        ++refused;
        EXPECT_FALSE(e.parameter().empty()) << text;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an InputError: " << e.what() << "\nfrom\n" << text;
      }
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);
}

// A valid sample set (oilc prelearn build --samples), as lines, to mutate.
const std::vector<std::string> kSampleLines = {"samples:",
                                               "  - label: a",
                                               "    walking: {t_ss: 0.8, step_length: 0.1}",
                                               "  - label: b",
                                               "    walking.t_ss: 0.9",
                                               "    disturbance:",
                                               "      force_lateral: 10"};

TEST(Fuzz, TheSampleSetLoaderGivesLabelledInRangeWalksOrRefusesByTheOption) {
  ScratchDir dir("fuzz_samples");
  const std::string path = dir / "s.yaml";
  std::mt19937_64 rng(seed() + 7);
  long accepted = 0, refused = 0;
  for (long k = 0; k < 600 * scale(); ++k) {
    const std::string text = mutate_yaml(rng, kSampleLines);
    std::ofstream(path, std::ios::binary) << text;
    try {
      const auto samples = oilc::read_prelearn_samples(path, "--samples");
      ASSERT_FALSE(samples.empty()) << text;
      std::set<std::string> labels;
      for (const auto& sample : samples) {
        EXPECT_FALSE(sample.label.empty()) << text;
        EXPECT_TRUE(labels.insert(sample.label).second) << "label twice in\n" << text;
        oilc::ParameterSet p;  // every accepted setting is a key in its range
        for (const auto& [key, value] : sample.settings) p.set(key, value);
        expect_in_range(p, text);
      }
      ++accepted;
    } catch (const InputError& e) {
      ++refused;
      EXPECT_EQ(e.parameter(), "--samples") << text;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << "\nfrom\n" << text;
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);
}

std::string read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string mutate_bytes(std::mt19937_64& rng, std::string s) {
  const std::vector<std::string> tokens = {"nan", "inf", "1e400", ",",  "\n", "-",
                                           "e",   "",    "0",     "\r", "\"", " "};
  std::uniform_int_distribution<int> op(0, 3), edits(1, 3);
  std::uniform_int_distribution<size_t> tok(0, tokens.size() - 1);
  for (int e = edits(rng); e > 0; --e) {
    std::uniform_int_distribution<size_t> at(0, s.empty() ? 0 : s.size() - 1);
    const size_t i = at(rng);
    switch (op(rng)) {
      case 0:
        s.insert(i, tokens[tok(rng)]);
        break;
      case 1:
        if (!s.empty()) s.erase(i, 1 + i % 7);
        break;
      case 2:
        if (!s.empty()) s[i] = static_cast<char>(rng() % 128);
        break;
      case 3:
        s = s.substr(0, i);
        break;  // truncated
    }
  }
  return s;
}

TEST(Fuzz, TheLogReaderAcceptsFiniteSamplesOrRefusesByTheLogOption) {
  ScratchDir dir("fuzz_log");
  std::string log = "t,v_c_x,v_c_y,xi_x,xi_y,x_x,x_y\n";
  for (int i = 0; i < 40; ++i) {
    log += print17(i * 1e-3) + ",0.01," + print17(0.001 * i) + ",0.02," + print17(0.002 * i) + ",0,0\n";
  }
  const std::string path = dir / "log.csv";
  std::mt19937_64 rng(seed() + 4);
  long accepted = 0;
  for (long k = 0; k < 3000 * scale(); ++k) {
    const std::string text = mutate_bytes(rng, log);
    std::ofstream(path, std::ios::binary) << text;
    try {
      const oilc::DcmLog l = oilc::read_dcm_log(path);
      ++accepted;
      for (const auto& s : l.samples) {
        ASSERT_TRUE(std::isfinite(s.t) && s.v_c.allFinite() && s.xi.allFinite() && s.x.allFinite()) << text;
      }
    } catch (const InputError& e) {
      // "--log 'FILE' row R column C": the option, then where in the file.
      ASSERT_EQ(e.parameter().rfind("--log", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "not an InputError: " << e.what() << "\nfrom\n" << text;
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(Fuzz, MergeNeverAcceptsAShardWhoseBytesChanged) {
  ScratchDir dir("fuzz_merge");
  oilc::SweepSpec spec;
  spec.waypoints = "1,2";
  spec.kl = "0:1.5:0.5";
  spec.progress = false;
  spec.sharded = true;
  spec.shard_count = 2;
  const std::string s0 = dir / "s0.csv", s1 = dir / "s1.csv", out = dir / "m.csv";
  spec.shard_index = 0;
  oilc::run_sweep(spec, s0);
  spec.shard_index = 1;
  oilc::run_sweep(spec, s1);
  const std::string good = read(s1), sidecar = read(s1 + ".json");
  oilc::merge_shards({s0, s1}, out);  // the untouched shards merge
  std::mt19937_64 rng(seed() + 5);
  for (long k = 0; k < 200 * scale(); ++k) {
    const bool csv = k % 4 != 0;  // mostly the CSV, sometimes the sidecar
    const std::string text = mutate_bytes(rng, csv ? good : sidecar);
    std::ofstream(csv ? s1 : s1 + ".json", std::ios::binary) << text;
    std::remove(out.c_str());
    std::remove((out + ".json").c_str());
    try {
      oilc::merge_shards({s0, s1}, out);
      // Accepted: only when the CSV is byte for byte the one the sidecar describes.
      if (csv) {
        EXPECT_EQ(text, good) << "a changed shard was merged";
      }
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(dir.path()), std::string::npos) << "names no file: " << e.what();
      EXPECT_FALSE(std::ifstream(out).good()) << "a refused merge left " << out;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
    std::ofstream(s1, std::ios::binary) << good;
    std::ofstream(s1 + ".json", std::ios::binary) << sidecar;
  }
}

// The lines of a CSV (without their newlines); `text` ends with one.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t comma = line.find(','); comma != std::string::npos; comma = line.find(',', start)) {
    out.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  out.push_back(line.substr(start));
  return out;
}

std::string joined(const std::vector<std::string>& parts, char sep) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? std::string(1, sep) : "") + parts[i];
  return out;
}

// A CSV a reader takes: the header's field count on every line, each field a finite number.
bool parseable(const std::string& text) {
  const std::vector<std::string> lines = lines_of(text);
  if (lines.empty() || text.back() != '\n') return false;
  const size_t width = fields_of(lines.front()).size();
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = fields_of(lines[i]);
    if (f.size() != width) return false;
    for (const std::string& x : f) {
      char* end = nullptr;
      const double v = std::strtod(x.c_str(), &end);
      if (x.empty() || *end != '\0' || !std::isfinite(v)) return false;
    }
  }
  return true;
}

// The sidecar of `csv` rewritten to record its rows, bytes and checksum: an edit that "fixes"
// the sidecar too, as a user editing a shard by hand would.
void reseal(const std::string& csv) {
  const std::string text = read(csv);
  oilc::Fnv1a64 checksum;
  checksum.update(text);
  nlohmann::json j = nlohmann::json::parse(read(csv + ".json"));
  j["csv"] = oilc::csv_content_json(static_cast<long>(lines_of(text).size()) - 1, checksum);
  std::ofstream(csv + ".json", std::ios::binary) << j.dump(2) << "\n";
}

// An edit of one shard's structure: a key field (config, a parameter, the eigenvalue index) set
// to another number, any field respelt (the same value written otherwise), a row deleted,
// repeated, moved or swapped, key fields swapped between rows. Computed values are left alone
// but for their spelling: changing one to another valid number is a different result no check
// short of recomputing it can refuse (docs/stability-region.md).
std::string structural_edit(std::mt19937_64& rng, const std::string& text, size_t key_columns) {
  std::vector<std::string> lines = lines_of(text);
  const size_t rows = lines.size() - 1, width = fields_of(lines[0]).size();
  std::uniform_int_distribution<size_t> row(1, rows), key(0, key_columns - 1), any(0, width - 1);
  std::uniform_int_distribution<int> op(0, 6);
  const std::vector<std::string> numbers = {"0", "1", "2", "3", "0.5", "-1", "1.5", "4", "12", "0.6"};
  const size_t r = row(rng), r2 = row(rng);
  std::vector<std::string> f = fields_of(lines[r]);
  switch (op(rng)) {
    case 0:  // a key field set to another number
      f[key(rng)] = numbers[rng() % numbers.size()];
      lines[r] = joined(f, ',');
      break;
    case 1: {  // a key field taken from another row
      const size_t c = key(rng);
      f[c] = fields_of(lines[r2])[c];
      lines[r] = joined(f, ',');
      break;
    }
    case 2: {  // a field respelt: its value kept
      const size_t c = any(rng);
      const double v = std::strtod(f[c].c_str(), nullptr);
      char b[64];
      switch (rng() % 5) {
        case 0:
          f[c] = "+" + f[c];
          break;
        case 1:
          f[c] = " " + f[c];
          break;
        case 2:
          std::snprintf(b, sizeof b, "%a", v);
          f[c] = b;
          break;
        case 3:
          std::snprintf(b, sizeof b, "%.17e", v);
          f[c] = b;
          break;
        default:
          f[c] = "0" + f[c];  // a leading zero
          break;
      }
      lines[r] = joined(f, ',');
      break;
    }
    case 3:  // a row deleted
      lines.erase(lines.begin() + static_cast<long>(r));
      break;
    case 4:  // a row repeated
      lines.insert(lines.begin() + static_cast<long>(r), lines[r]);
      break;
    case 5:  // two rows swapped
      std::swap(lines[r], lines[r2]);
      break;
    default: {  // a key field swapped between two rows
      std::vector<std::string> g = fields_of(lines[r2]);
      const size_t c = key(rng);
      std::swap(f[c], g[c]);
      lines[r] = joined(f, ',');
      lines[r2] = joined(g, ',');
      break;
    }
  }
  return joined(lines, '\n') + "\n";
}

TEST(Fuzz, AnEditedShardThatStillParsesIsRefusedOrMergesToTheUnshardedRun) {
  ScratchDir dir("fuzz_merge_sealed");
  std::mt19937_64 rng(seed() + 6);
  long edits = 0, refused = 0;
  for (const bool eigenvalues : {false, true}) {
    oilc::SweepSpec spec;
    spec.waypoints = "1,2";
    spec.kl = "0:1.5:0.5";
    spec.eigenvalues = eigenvalues;
    spec.norms = eigenvalues;
    spec.progress = false;
    const std::string whole = dir / "whole.csv", s0 = dir / "s0.csv", s1 = dir / "s1.csv",
                      out = dir / "m.csv";
    oilc::run_sweep(spec, whole);
    spec.sharded = true;
    spec.shard_count = 2;
    spec.shard_index = 0;
    oilc::run_sweep(spec, s0);
    spec.shard_index = 1;
    oilc::run_sweep(spec, s1);
    const std::string unsharded = read(whole), good = read(s1), sidecar = read(s1 + ".json");
    oilc::merge_shards({s0, s1}, out);
    ASSERT_EQ(read(out), unsharded);                 // the untouched shards merge to the unsharded run
    const size_t key_columns = eigenvalues ? 9 : 8;  // config, seven parameters (and eig)
    for (long k = 0; k < 150 * scale(); ++k) {
      const std::string text = structural_edit(rng, good, key_columns);
      if (!parseable(text)) continue;  // the property is about CSVs a reader takes
      ++edits;
      std::ofstream(s1, std::ios::binary) << text;
      reseal(s1);
      std::remove(out.c_str());
      try {
        oilc::merge_shards({s0, s1}, out);
        EXPECT_EQ(read(out), unsharded) << "an edited shard merged to another result; the shard was\n"
                                        << text;
      } catch (const InputError& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find(dir.path()), std::string::npos) << "names no file: " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an InputError: " << e.what() << "\nfrom\n" << text;
      }
      std::ofstream(s1, std::ios::binary) << good;
      std::ofstream(s1 + ".json", std::ios::binary) << sidecar;
    }
  }
  std::printf(
      "%ld structural edits that leave a parseable CSV: %ld refused, %ld merged to the unsharded run\n",
      edits, refused, edits - refused);
  EXPECT_GT(edits, 100);
  EXPECT_GT(refused, edits / 2);  // most edits change something (a few put a byte back as it was)
}

// The edits of the reliability issue (round 3), each with the sidecar rewritten to match: merge
// took them all (exit 0), handing configurations other configurations' parameters.
TEST(MergeChecks, EditsOfAResealedShardThatChangeItsMeaningAreRefused) {
  ScratchDir dir("merge_sealed");
  const auto shards = [&](oilc::SweepSpec spec) {
    spec.progress = false;
    spec.sharded = true;
    spec.shard_count = 2;
    for (int i = 0; i < 2; ++i) {
      spec.shard_index = i;
      oilc::run_sweep(spec, dir / ("s" + std::to_string(i) + ".csv"));
    }
  };
  const std::string s0 = dir / "s0.csv", s1 = dir / "s1.csv", out = dir / "m.csv";
  const auto refused = [&](const std::string& edited, const std::string& what) {
    const std::string good = read(s1), sidecar = read(s1 + ".json");
    ASSERT_TRUE(parseable(edited)) << what;
    std::ofstream(s1, std::ios::binary) << edited;
    reseal(s1);
    std::remove(out.c_str());
    try {
      oilc::merge_shards({s0, s1}, out);
      ADD_FAILURE() << what << " was merged";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(s1), std::string::npos) << what << ": " << e.what();
    }
    EXPECT_FALSE(std::ifstream(out).good()) << what;
    std::ofstream(s1, std::ios::binary) << good;
    std::ofstream(s1 + ".json", std::ios::binary) << sidecar;
  };
  // One row per configuration: kl = 0, 0.75, 1.5 for n = 1, 2; shard 1 holds configurations 3-5.
  oilc::SweepSpec spec;
  spec.waypoints = "1,2";
  spec.kl = "0:1.5:0.75";
  shards(spec);
  oilc::merge_shards({s0, s1}, out);  // as written, they merge
  const std::vector<std::string> rows = lines_of(read(s1));
  ASSERT_EQ(rows.size(), 4u);
  const auto edited = [&](size_t row, size_t column, const std::string& value) {
    std::vector<std::string> lines = rows;
    std::vector<std::string> f = fields_of(lines[row]);
    f[column] = value;
    lines[row] = joined(f, ',');
    return joined(lines, '\n') + "\n";
  };
  {  // the configurations keep their numbers, their parameters and results are swapped
    std::vector<std::string> lines = rows;
    std::vector<std::string> a = fields_of(lines[1]), b = fields_of(lines[2]);
    for (size_t c = 1; c < a.size(); ++c) std::swap(a[c], b[c]);
    lines[1] = joined(a, ',');
    lines[2] = joined(b, ',');
    refused(joined(lines, '\n') + "\n", "configurations with each other's parameters");
  }
  ASSERT_EQ(fields_of(rows[1])[5], "0");  // kl of configuration 3
  refused(edited(1, 5, "1.5"), "a changed k_l");
  refused(edited(1, 1, "1"), "a changed n");
  ASSERT_EQ(fields_of(rows[2])[5], "0.75");
  for (const char* spelling : {"+0.75", " 0.75", "0x1.8p-1", "7.5e-1", "0.750"}) {
    refused(edited(2, 5, spelling), std::string("k_l written as '") + spelling + "'");
  }
  const std::string rho = fields_of(rows[2])[8];
  refused(edited(2, 8, "-" + rho), "a negative rho");
  refused(edited(2, 8, "+" + rho), "rho written with a sign");
  // Eigenvalue rows: n = 1 (2 eigenvalues) in shard 0, n = 2 (3 eigenvalues) in shard 1, so no
  // other configuration has the same n to compare the count with.
  spec.waypoints = "1,2";
  spec.kl = "1";
  spec.eigenvalues = true;
  shards(spec);
  oilc::merge_shards({s0, s1}, out);
  std::vector<std::string> eig = lines_of(read(s1));
  ASSERT_EQ(eig.size(), 4u);  // the header and the three eigenvalues of n = 2
  eig.pop_back();
  refused(joined(eig, '\n') + "\n", "a deleted eigenvalue row");
  eig = lines_of(read(s1));
  std::vector<std::string> f = fields_of(eig[1]);
  f[11] = "-" + f[11];  // abs
  eig[1] = joined(f, ',');
  refused(joined(eig, '\n') + "\n", "a negative |lambda|");
}

}  // namespace

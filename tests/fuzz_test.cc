// Seeded random inputs for the parsers a user's text reaches: the range/list parser of the
// sweeps, the YAML loader of gains and configuration files, fit's log reader and merge's shard
// reader. Each input is either accepted with finite, in-range values or refused with an
// InputError; nothing else (no other exception, no crash, no NaN accepted). Properties on top:
// a printed list parses back to the same doubles, a range gives FROM + i STEP, a shard whose
// bytes changed is never merged.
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
        p.load_yaml(path, gains ? "--gains" : "--config", !gains);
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
                                               "    walk: {t_ss: 0.8, step_length: 0.1}",
                                               "  - label: b",
                                               "    walk.t_ss: 0.9",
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

}  // namespace

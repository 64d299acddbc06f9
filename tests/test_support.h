#pragma once
// Helpers shared by the test suites.
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/lifted_model.h"
#include "model/errors.h"

namespace oilc::testing_support {

/// One axis, constant gains, thesis b and k_xi.
inline LiftedSpec constant_spec(int n, double t_iter, double kf, double kl) {
  LiftedSpec s;
  s.n = n;
  s.T = t_iter / n;
  s.gains = {{kf, kl}};
  return s;
}

/// Greedy nearest matching of two eigenvalue lists of equal size; the largest distance.
inline double matched_distance(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (const auto& z : a) {
    auto it = std::min_element(
        b.begin(), b.end(), [&](const auto& p, const auto& q) { return std::abs(p - z) < std::abs(q - z); });
    if (it == b.end()) break;
    worst = std::max(worst, std::abs(*it - z));
    b.erase(it);
  }
  return worst;
}

/// The bytes of a file ("" when it cannot be read), and a file made of these bytes.
inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
inline void put(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// The message of the InputError `f` throws, "(no InputError)" when it throws none.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// A fresh directory under ::testing::TempDir(), removed with everything in it at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    std::string t = ::testing::TempDir() + "/oilc_" + tag + "_XXXXXX";
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + t);
    path_ = t;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }
  /// The names in the directory, sorted (to see that no temporary is left).
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  std::string path_;
};

/// What a shell command printed and its exit status (-1 when it did not exit normally).
struct Outcome {
  int status;
  std::string out;  // what the command wrote to stdout (callers append 2>&1 for stderr too)
};

/// Runs `command` with /bin/sh and collects its stdout.
inline Outcome run_shell(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("popen failed for " + command);
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

}  // namespace oilc::testing_support

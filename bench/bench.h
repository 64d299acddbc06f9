#pragma once
// `oilc bench`: speed figures measured on this machine, printed, never asserted.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace oilc {

struct BenchOptions {
  bool quick = false; /**< smaller sizes (a 200 x 200 map instead of 1000 x 1000) */
  std::string python = "/usr/bin/python3";
  std::string numpy_script; /**< bench/numpy_eigvals.py; empty: skip numpy */
  int threads = 0;
};

/// What a program run by run_program() did: its exit status (-1 if it did not exit normally
/// or could not be started) and its stdout and stderr together.
struct ProgramOutput {
  int status = -1;
  std::string output;
  std::string error; /**< why it could not be started or waited for; empty otherwise */
};

/// Runs argv[0] (looked up in PATH when it has no '/') with the arguments argv[1..] directly,
/// without a shell: no word splitting, quoting or metacharacters in any argument.
ProgramOutput run_program(const std::vector<std::string>& argv);

/// Runs every benchmark, prints a table to `out` as it goes and returns the figures.
nlohmann::json run_benchmarks(const BenchOptions& options, std::ostream& out);

}  // namespace oilc

#pragma once
// `oilc bench`: speed figures measured on this machine, printed, never asserted.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace oilc {

struct BenchOptions {
  bool quick = false;           /**< smaller sizes (a 200 x 200 map instead of 1000 x 1000) */
  std::string python = "/usr/bin/python3";
  std::string numpy_script;     /**< bench/numpy_eigvals.py; empty: skip numpy */
  int threads = 0;
};

/// Runs every benchmark, prints a table to `out` as it goes and returns the figures.
nlohmann::json run_benchmarks(const BenchOptions& options, std::ostream& out);

}  // namespace oilc

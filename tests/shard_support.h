#pragma once
// Helpers of the tests of sharded runs and their merge.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "io/checksum.h"
#include "tests/test_support.h"

namespace oilc::testing_support {

/// Rewrites a shard's CSV and makes its sidecar's "csv" field agree with the new bytes (as a
/// faulty producer would): only the checks of the content itself can catch it.
inline void replace_and_resign(const std::string& csv_path, const std::string& csv) {
  put(csv_path, csv);
  nlohmann::json j = nlohmann::json::parse(slurp(csv_path + ".json"));
  Fnv1a64 h;
  h.update(csv);
  j["csv"] = {
      {"rows", std::count(csv.begin(), csv.end(), '\n') - 1}, {"bytes", h.bytes()}, {"fnv1a64", h.hex()}};
  put(csv_path + ".json", j.dump(2) + "\n");
}

}  // namespace oilc::testing_support

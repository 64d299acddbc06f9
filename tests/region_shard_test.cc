// `oilc region --shard I/N` and `oilc merge`: the shards of a region map, robust or nominal, in
// any number (more than the cells too: empty shards), merge in any order into the files of the
// unsharded run, CSV and sidecar byte for byte. The merge trusts nothing a shard says: another
// map's shard, a shard twice or missing, an edited field, a row that is not its cell's or whose
// verdict contradicts its rho (also with the sidecar re-signed to the new bytes) are refused,
// naming the file, with no output written.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "model/errors.h"
#include "sweeps/region.h"
#include "sweeps/sweep.h"
#include "sweeps/work_cost.h"
#include "tests/shard_support.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::input_error_of;
using testing_support::put;
using testing_support::ScratchDir;
using testing_support::slurp;

// A robust map: a sampled loop (1 ms) whose plant may be 10 % lighter to 20 % heavier and late by
// 0 to 12 samples; 3 x 4 cells on either side of the rule's band.
RegionSpec robust_map() {
  RegionSpec s;
  s.base = constant_gain_model(24, 1.2, 1.0, 0.5);
  s.base.plant.sample_time = 0.001;
  s.kf = "0.5:1.5:0.5";
  s.kl = "0:1.5:0.5";
  s.threads = 1;
  s.progress = false;
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.delay_samples = {0, 12};
  s.box = box;
  return s;
}

// A nominal map whose grid holds k_f = 1, k_l = 0 (no learning: rho = 1, a marginal cell).
RegionSpec nominal_map() {
  RegionSpec s;
  s.base = constant_gain_model(24, 1.2, 1.0, 0.5);
  s.kf = "0:1.5:0.5";
  s.kl = "-1:1:0.5";
  s.threads = 1;
  s.progress = false;
  return s;
}

struct ShardedMap {
  ShardedMap(const std::string& tag, const RegionSpec& spec, int count) : dir(tag) {
    write_region_csv(spec, compute_region(spec), dir / "whole.csv");
    RegionSpec s = spec;
    s.sharded = true;
    s.shard_count = count;
    for (int i = 0; i < count; ++i) {
      s.shard_index = i;
      parts.push_back(dir / ("s" + std::to_string(i) + ".csv"));
      write_region_csv(s, compute_region(s), parts.back());
    }
  }
  // The merge's InputError, and that it wrote nothing.
  std::string merge_error(const std::vector<std::string>& inputs) {
    const std::string msg = input_error_of([&] { merge_shards(inputs, dir / "merged.csv"); });
    EXPECT_FALSE(std::ifstream(dir / "merged.csv").good()) << msg;
    EXPECT_FALSE(std::ifstream(dir / "merged.csv.json").good()) << msg;
    return msg;
  }
  std::string merge_error() { return merge_error(parts); }
  // Rewrites a shard's CSV with its sidecar agreeing with the new bytes (a faulty producer).
  void replace_and_resign(size_t i, const std::string& csv) {
    testing_support::replace_and_resign(parts[i], csv);
  }
  void edit_sidecar(size_t i, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = nlohmann::json::parse(slurp(parts[i] + ".json"));
    edit(j);
    put(parts[i] + ".json", j.dump(2) + "\n");
  }
  ScratchDir dir;
  std::vector<std::string> parts;
};

long data_rows(const std::string& csv) { return std::count(csv.begin(), csv.end(), '\n') - 1; }

TEST(RegionShards, ARobustMapMergesInAnyOrderIntoTheUnshardedFiles) {
  for (int count : {1, 5, 12, 16}) {  // 16 > 12 cells: some shards hold no cell
    ShardedMap m("region_robust_" + std::to_string(count), robust_map(), count);
    // The shards are parts: their rows add up to the map's, none holds more than its share.
    long rows = 0;
    for (const auto& p : m.parts) {
      rows += data_rows(slurp(p));
      EXPECT_LE(data_rows(slurp(p)), (12 + count - 1) / count) << p;
    }
    EXPECT_EQ(rows, 12);
    std::vector<std::string> shuffled = m.parts;
    std::reverse(shuffled.begin(), shuffled.end());
    std::rotate(shuffled.begin(), shuffled.begin() + count / 2, shuffled.end());
    merge_shards(shuffled, m.dir / "merged.csv");
    EXPECT_EQ(slurp(m.dir / "merged.csv"), slurp(m.dir / "whole.csv")) << count;
    EXPECT_EQ(slurp(m.dir / "merged.csv.json"), slurp(m.dir / "whole.csv.json")) << count;
  }
}

TEST(RegionShards, ANominalMapWithAMarginalCellMergesIntoTheUnshardedFiles) {
  ShardedMap m("region_nominal", nominal_map(), 3);
  const auto whole = nlohmann::json::parse(slurp(m.dir / "whole.csv.json"));
  ASSERT_GE(whole["marginal_cells"].get<long>(), 1);  // the case the shards' lists are for
  ASSERT_TRUE(whole["exact_rows"].get<bool>());       // recomputed by the merge
  long listed = 0;
  for (const auto& p : m.parts)
    listed += nlohmann::json::parse(slurp(p + ".json"))["shard"]["marginal_cells"].size();
  EXPECT_EQ(listed, whole["marginal_cells"].get<long>());
  merge_shards(m.parts, m.dir / "merged.csv");
  EXPECT_EQ(slurp(m.dir / "merged.csv"), slurp(m.dir / "whole.csv"));
  EXPECT_EQ(slurp(m.dir / "merged.csv.json"), slurp(m.dir / "whole.csv.json"));
}

TEST(RegionShards, AnIncompleteOrMixedSetOfShardsIsRefused) {
  ShardedMap m("region_sets", robust_map(), 3);
  RegionSpec other = robust_map();
  other.kl = "0.1:1.6:0.5";  // the same cell count and shard ranges
  ShardedMap o("region_sets_other", other, 3);
  EXPECT_NE(m.merge_error({m.parts[0], m.parts[2]}).find("need all 3 shards"), std::string::npos);
  std::string msg = m.merge_error({m.parts[0], m.parts[1], m.parts[1]});
  EXPECT_NE(msg.find("also in"), std::string::npos) << msg;
  msg = m.merge_error({m.parts[0], o.parts[1], m.parts[2]});
  EXPECT_NE(msg.find(o.parts[1] + ".json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("different region"), std::string::npos) << msg;
  // A sweep's shard among them.
  SweepSpec sweep;
  sweep.kl = "0,1,2";
  sweep.threads = 1;
  sweep.progress = false;
  sweep.sharded = true;
  run_sweep(sweep, m.dir / "sweep.csv");
  msg = m.merge_error({m.parts[0], m.dir / "sweep.csv", m.parts[2]});
  EXPECT_NE(msg.find("sweep.csv.json"), std::string::npos) << msg;
}

TEST(RegionShards, ASidecarFieldThatIsNotTheMapsIsRefused) {
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> edits = {
      {"'delay_values_searched'", [](nlohmann::json& j) { j["delay_values_searched"] = 13; }},
      {"'all_delay_values_searched'", [](nlohmann::json& j) { j["all_delay_values_searched"] = true; }},
      {"'kf.count'", [](nlohmann::json& j) { j["kf"]["count"] = 4; }},
      {"13 cells", [](nlohmann::json& j) { j["cells"] = 13; }},
      {"'model.waypoint_duration'", [](nlohmann::json& j) { j["model"]["waypoint_duration"] = 0.04; }},
      {"'uncertainty.delay_samples[1]'",
       [](nlohmann::json& j) {
         j["uncertainty"]["delay_samples"] = {0, 500};
       }},
      {"'uncertainty.mass_error'",
       [](nlohmann::json& j) {
         j["uncertainty"]["mass_error"] = {0.2, -0.1};
       }},
      {"'model.kf_ss'", [](nlohmann::json& j) { j["model"]["kf_ss"] = "one"; }},
      {"'extra'", [](nlohmann::json& j) { j["extra"] = 1; }},
      {"'shard.marginal_cells'",
       [](nlohmann::json& j) { j["shard"]["marginal_cells"] = nlohmann::json::array(); }},
      {"'shard.foo'", [](nlohmann::json& j) { j["shard"]["foo"] = 1; }},
      {"'csv.bar'", [](nlohmann::json& j) { j["csv"]["bar"] = "x"; }},
  };
  for (const auto& [field, edit] : edits) {
    ShardedMap m("region_fields", robust_map(), 2);
    // Edited alike in every shard, so that only the check against the map can catch it.
    for (size_t i = 0; i < m.parts.size(); ++i) m.edit_sidecar(i, edit);
    const std::string msg = m.merge_error();
    EXPECT_NE(msg.find(field), std::string::npos) << field << ": " << msg;
    EXPECT_NE(msg.find(".csv.json"), std::string::npos) << field << ": " << msg;
  }
}

TEST(RegionShards, ARowThatIsNotItsCellsOrContradictsItsRhoIsRefused) {
  // Each: what to do to the second data row of shard 1, and what the refusal must say.
  const std::vector<std::pair<std::string, std::function<std::string(const std::string&)>>> rows = {
      {"is not cell", [](const std::string& r) { return "0.25" + r.substr(r.find(',')); }},
      {"column stable",
       [](const std::string& r) {
         std::string s = r;
         const size_t end = s.rfind(',');
         const size_t at = s.rfind(',', end - 1) + 1;
         s[at] = s[at] == '1' ? '0' : '1';
         return s;
       }},
      {"column rule_stable",
       [](const std::string& r) {
         std::string s = r;
         s.back() = s.back() == '1' ? '0' : '1';
         return s;
       }},
      {"not a finite number",
       [](const std::string& r) {
         const size_t a = r.find(',', r.find(',') + 1) + 1, b = r.find(',', a);
         return r.substr(0, a) + "nan" + r.substr(b);
       }},
      {"written as",
       [](const std::string& r) {
         const size_t a = r.find(',', r.find(',') + 1) + 1;
         return r.substr(0, a) + "+" + r.substr(a);
       }},
  };
  for (const auto& [what, change] : rows) {
    ShardedMap m("region_rows", robust_map(), 3);
    std::istringstream in(slurp(m.parts[1]));
    std::string text, line;
    for (int k = 0; std::getline(in, line); ++k) text += (k == 2 ? change(line) : line) + "\n";
    m.replace_and_resign(1, text);
    const std::string msg = m.merge_error();
    EXPECT_NE(msg.find(m.parts[1]), std::string::npos) << what << ": " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << what << ": " << msg;
  }
  // A row more than the shard's cells (a copy of its last), re-signed.
  ShardedMap m("region_bytes", robust_map(), 3);
  const std::string good = slurp(m.parts[1]);
  const std::string last = good.substr(good.rfind('\n', good.size() - 2) + 1);
  m.replace_and_resign(1, good + last);
  std::string msg = m.merge_error();
  EXPECT_NE(msg.find("more rows than the shard's cells [4, 8)"), std::string::npos) << msg;
  m.replace_and_resign(1, good);
  // Bytes that are not the ones the sidecar records (not re-signed).
  // Another rho of the same verdict in the first row: a row the checks of rows accept.
  std::string bytes = slurp(m.parts[2]);
  const size_t row = bytes.find('\n') + 1;
  const size_t a = bytes.find(',', bytes.find(',', row) + 1) + 1, b = bytes.find(',', a);
  bytes.replace(a, b - a, bytes[b + 1] == '1' ? "0.5" : "2");
  put(m.parts[2], bytes);
  EXPECT_NE(m.merge_error().find("not the ones its sidecar records"), std::string::npos);
}

TEST(RegionShards, AMarginalListThatContradictsTheRowsIsRefused) {
  ShardedMap m("region_marginal", nominal_map(), 1);
  const auto shard = nlohmann::json::parse(slurp(m.parts[0] + ".json"))["shard"];
  const std::vector<long> listed = shard["marginal_cells"].get<std::vector<long>>();
  ASSERT_FALSE(listed.empty());
  // A stable cell (stable 1 in its row) listed as marginal: its row contradicts the list.
  long stable_cell = -1;
  {
    std::istringstream in(slurp(m.parts[0]));
    std::string line;
    std::getline(in, line);
    for (long c = 0; std::getline(in, line); ++c) {
      if (line[line.size() - 3] == '1') stable_cell = c;
    }
  }
  ASSERT_GE(stable_cell, 0);
  std::vector<long> more = listed;
  more.push_back(stable_cell);
  std::sort(more.begin(), more.end());
  m.edit_sidecar(0, [&](nlohmann::json& j) { j["shard"]["marginal_cells"] = more; });
  std::string msg = m.merge_error();
  EXPECT_NE(msg.find("in a marginal cell"), std::string::npos) << msg;
  // Not increasing, or outside the shard.
  for (const nlohmann::json& bad : {nlohmann::json{listed.front(), listed.front()}, nlohmann::json{-1},
                                    nlohmann::json{10000}, nlohmann::json{"1"}}) {
    m.edit_sidecar(0, [&](nlohmann::json& j) { j["shard"]["marginal_cells"] = bad; });
    msg = m.merge_error();
    EXPECT_NE(msg.find("shard.marginal_cells"), std::string::npos) << bad << ": " << msg;
  }
}

TEST(RegionShards, AShardComputesOnlyItsCellsAndNoSummary) {
  RegionSpec s = robust_map();
  s.sharded = true;
  s.shard_index = 1;
  s.shard_count = 3;
  const RegionMap part = compute_region(s);
  const RegionMap whole = compute_region(robust_map());
  const ShardRange r = region_shard(s, part);
  EXPECT_EQ(r.begin, 4);
  EXPECT_EQ(r.end, 8);
  for (long c = 0; c < part.cells; ++c) {
    if (c >= r.begin && c < r.end)
      EXPECT_EQ(part.rho[static_cast<size_t>(c)], whole.rho[static_cast<size_t>(c)]) << c;
    else
      EXPECT_EQ(part.rho[static_cast<size_t>(c)], 0.0) << c;
  }
  EXPECT_EQ(part.false_stable + part.false_unstable + part.marginal, 0);
  EXPECT_GT(whole.false_stable + whole.false_unstable, 0);  // so that the line above can fail
}

// A shard's estimate is its cells' share: the same cost per cell in every shard, the exact rows
// of a nominal map left to the merge, and shard 0/1 of a robust map the whole map.
TEST(RegionShards, AShardsEstimateCountsItsCellsAlone) {
  for (const RegionSpec& spec : {nominal_map(), robust_map()}) {
    const WorkEstimate whole = region_cost(spec, true);
    RegionSpec s = spec;
    s.sharded = true;
    s.shard_count = 1;
    if (spec.box) {
      EXPECT_DOUBLE_EQ(region_cost(s, true).flops, whole.flops);
    }
    s.shard_count = 4;
    const RegionMap grid = region_grid(spec);
    double sum = 0.0, per_cell = 0.0;
    for (int i = 0; i < 4; ++i) {
      s.shard_index = i;
      const WorkEstimate part = region_cost(s, true);
      const double cells = static_cast<double>(region_shard(s, grid).end - region_shard(s, grid).begin);
      sum += part.flops;
      if (!spec.box) {  // a radius per cell, nothing else
        if (i == 0) per_cell = part.flops / cells;
        EXPECT_NEAR(part.flops / cells, per_cell, 1e-12 * per_cell) << i;
      }
      EXPECT_LT(part.flops, whole.flops) << i;
      EXPECT_NEAR(part.output_bytes, whole.output_bytes * cells / static_cast<double>(grid.cells),
                  1e-9 * whole.output_bytes);
    }
    if (spec.box) {
      EXPECT_GE(sum, whole.flops);  // each shard meets every plant once
    } else {
      EXPECT_LT(sum, whole.flops);  // the exact rows are not in any shard's estimate
    }
  }
}

}  // namespace
}  // namespace oilc

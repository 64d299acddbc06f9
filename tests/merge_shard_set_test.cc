// Which sets of shard files merge: exactly all shards of one sweep, each once, in any order,
// and then to the bytes of the unsharded run. Shards of another sweep with the same number of
// configurations and the same shard count, a shard given twice, a shard of the same sweep cut
// into another count, a missing shard: each refused, naming a file, with no output written.
// A seeded property test draws such sets at random from a pool of shards of three shardings.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "model/errors.h"
#include "sweeps/sweep.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::ScratchDir;

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Two sweeps of the same size (2 x 3 x 2 x 4 = 48 configurations) that differ only in their k_l
// values, so that their shards have the same configuration counts, ranges and shard counts.
SweepSpec sweep_of(const std::string& kl) {
  SweepSpec s;
  s.waypoints = "2,12";
  s.duration = "0.6,1.2,2.4";
  s.kf = "0.5,1";
  s.kl = kl;
  s.threads = 1;
  s.progress = false;
  return s;
}

// A pool of shard files: sweep "a" in 3 shards, sweep "b" (other k_l) in 3 shards, sweep "a" in
// 2 shards; each sweep's unsharded run beside them.
struct Pool {
  explicit Pool(const ScratchDir& dir) {
    const std::pair<std::string, std::string> sweeps[] = {{"a", "0.2:1.7:0.5"}, {"b", "0.3:1.8:0.5"}};
    for (const auto& [name, kl] : sweeps) {
      SweepSpec s = sweep_of(kl);
      run_sweep(s, dir / (name + "_whole.csv"));
      whole[name] = slurp(dir / (name + "_whole.csv"));
      whole_sidecar[name] = slurp(dir / (name + "_whole.csv.json"));
      for (int count : name == "a" ? std::vector<int>{3, 2} : std::vector<int>{3}) {
        s.shard_count = count;
        s.sharded = true;
        for (int i = 0; i < count; ++i) {
          s.shard_index = i;
          const std::string file = dir / (name + std::to_string(count) + "_" + std::to_string(i) + ".csv");
          run_sweep(s, file);
          files.push_back(file);
          sweep.push_back(name + std::to_string(count));
          index.push_back(i);
          count_of.push_back(count);
        }
      }
    }
  }
  // Whether the chosen files are all shards of one sharding, each once.
  bool complete(const std::vector<size_t>& chosen) const {
    if (chosen.empty()) return false;
    const std::string& s = sweep[chosen.front()];
    std::vector<int> seen(static_cast<size_t>(count_of[chosen.front()]), 0);
    if (chosen.size() != seen.size()) return false;
    for (size_t c : chosen) {
      if (sweep[c] != s || seen[static_cast<size_t>(index[c])]++ > 0) return false;
    }
    return true;
  }
  std::vector<std::string> files, sweep;
  std::vector<int> index, count_of;
  std::map<std::string, std::string> whole, whole_sidecar;
};

// Merges `chosen` into a fresh output: true and the output checked against the unsharded run,
// or false after an InputError naming one of the given files and no output left behind.
bool merges(const Pool& pool, const ScratchDir& dir, const std::vector<size_t>& chosen, int trial) {
  std::vector<std::string> files;
  for (size_t c : chosen) files.push_back(pool.files[c]);
  const std::string out = dir / ("merged" + std::to_string(trial) + ".csv");
  try {
    merge_shards(files, out);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    bool named = false;
    for (const std::string& f : files) named = named || msg.find(f) != std::string::npos;
    EXPECT_TRUE(named || msg.find("need all") != std::string::npos) << "trial " << trial << ": " << msg;
    EXPECT_FALSE(std::ifstream(out).good()) << "trial " << trial;
    EXPECT_FALSE(std::ifstream(out + ".json").good()) << "trial " << trial;
    return false;
  }
  const std::string name = pool.sweep[chosen.front()].substr(0, 1);
  EXPECT_EQ(slurp(out), pool.whole.at(name)) << "trial " << trial;
  EXPECT_EQ(slurp(out + ".json"), pool.whole_sidecar.at(name)) << "trial " << trial;
  return true;
}

std::string shown(const Pool& pool, const std::vector<size_t>& chosen) {
  std::string s;
  for (size_t c : chosen) s += pool.sweep[c] + "/" + std::to_string(pool.index[c]) + " ";
  return s;
}

TEST(MergeShardSet, ShardsOfAnotherSweepWithTheSameShapeAreRefused) {
  ScratchDir dir("merge_foreign");
  const Pool pool(dir);
  // files: a3_0 a3_1 a3_2 a2_0 a2_1 b3_0 b3_1 b3_2 (indices 0..7)
  ASSERT_EQ(pool.files.size(), 8u);
  EXPECT_TRUE(merges(pool, dir, {0, 1, 2}, 0));
  EXPECT_TRUE(merges(pool, dir, {7, 5, 6}, 1));
  EXPECT_TRUE(merges(pool, dir, {4, 3}, 2));
  // The same shapes (48 configurations, 3 shards, the same ranges) but another k_l axis.
  EXPECT_FALSE(merges(pool, dir, {0, 6, 2}, 3)) << "shard 1 of the other sweep";
  EXPECT_FALSE(merges(pool, dir, {5, 1, 2}, 4)) << "shard 0 of the other sweep";
}

TEST(MergeShardSet, AShardGivenTwiceIsRefusedEvenWithTheRightCount) {
  ScratchDir dir("merge_twice");
  const Pool pool(dir);
  EXPECT_FALSE(merges(pool, dir, {0, 1, 1}, 0)) << "shard 1 twice, shard 2 missing";
  EXPECT_FALSE(merges(pool, dir, {2, 0, 2}, 1)) << "shard 2 twice, shard 1 missing";
  EXPECT_FALSE(merges(pool, dir, {3, 3}, 2)) << "shard 0 of 2 twice";
  EXPECT_FALSE(merges(pool, dir, {0, 1, 2, 2}, 3)) << "all, then one again";
}

TEST(MergeShardSet, RandomSetsMergeExactlyWhenTheyAreOneWholeSharding) {
  ScratchDir dir("merge_random");
  const Pool pool(dir);
  std::mt19937 rng(2025);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::vector<size_t> chosen;
    if (trial % 3 == 0) {
      // A whole sharding in a random order, then perhaps one file swapped for a random one.
      const std::string s = pool.sweep[std::uniform_int_distribution<size_t>(0, 7)(rng)];
      for (size_t i = 0; i < pool.files.size(); ++i) {
        if (pool.sweep[i] == s) chosen.push_back(i);
      }
      std::shuffle(chosen.begin(), chosen.end(), rng);
      if (rng() % 2 == 0) chosen[rng() % chosen.size()] = std::uniform_int_distribution<size_t>(0, 7)(rng);
    } else {
      const size_t size = std::uniform_int_distribution<size_t>(1, 4)(rng);
      for (size_t k = 0; k < size; ++k) chosen.push_back(std::uniform_int_distribution<size_t>(0, 7)(rng));
    }
    const bool expected = pool.complete(chosen);
    EXPECT_EQ(merges(pool, dir, chosen, trial + 100), expected) << shown(pool, chosen);
    (expected ? accepted : refused)++;
  }
  // Both outcomes are exercised.
  EXPECT_GT(accepted, 20);
  EXPECT_GT(refused, 50);
}

// Every field of a sidecar's record of its CSV is checked against the CSV: a row count off by one
// is refused even where the bytes and their checksum are the recorded ones.
TEST(MergeShardSet, ASidecarWhoseRowCountIsNotItsCsvsIsRefused) {
  ScratchDir dir("merge_rows");
  const Pool pool(dir);
  const std::string sidecar = pool.files[1] + ".json";
  const std::string good = slurp(sidecar);
  for (int delta : {-1, 1}) {
    nlohmann::json j = nlohmann::json::parse(good);
    j["csv"]["rows"] = j["csv"]["rows"].get<long>() + delta;
    std::ofstream(sidecar, std::ios::binary) << j.dump(2) << "\n";
    EXPECT_FALSE(merges(pool, dir, {0, 1, 2}, 10 + delta)) << "rows " << delta;
  }
  std::ofstream(sidecar, std::ios::binary) << good;
  EXPECT_TRUE(merges(pool, dir, {0, 1, 2}, 20));
}

}  // namespace
}  // namespace oilc

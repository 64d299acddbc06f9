#pragma once
// The files of a sharded run as `oilc merge` reads them (internal to sweeps/): the sidecar's
// fields, each checked for presence, type and range; the shard fields against the run's size;
// the set of shards (all of one run, each once); each shard CSV line by line against the bytes,
// rows and checksum its sidecar records. What the rows must hold is the command's own check
// (sweeps/merge.cc for a sweep, sweeps/region_merge.cc for a region map).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"

namespace oilc {

/// InputError naming "shards": "'file': what".
[[noreturn]] void refuse_shard(const std::string& file, const std::string& what);

/// Fields of one sidecar, each checked for presence, type and range (refuse_shard otherwise;
/// `field` is the name the message gives, e.g. "shard.count").
class ShardSidecar {
 public:
  explicit ShardSidecar(std::string file) : file_(std::move(file)) {}
  const nlohmann::json& object(const nlohmann::json& parent, const std::string& key,
                               const std::string& field) const;
  long integer(const nlohmann::json& parent, const std::string& key, const std::string& field, long lo,
               long hi) const;
  std::string checksum(const nlohmann::json& parent, const std::string& key, const std::string& field) const;
  double number(const nlohmann::json& parent, const std::string& key, const std::string& field) const;
  bool boolean(const nlohmann::json& parent, const std::string& key, const std::string& field) const;
  std::string text(const nlohmann::json& parent, const std::string& key, const std::string& field) const;
  bool has(const nlohmann::json& parent, const std::string& key) const { return parent.contains(key); }
  const nlohmann::json& list(const nlohmann::json& parent, const std::string& key,
                             const std::string& field) const;
  std::vector<std::string> strings(const nlohmann::json& parent, const std::string& key,
                                   const std::string& field) const;

 private:
  const nlohmann::json& member(const nlohmann::json& parent, const std::string& key,
                               const std::string& field) const;
  std::string file_;
};

/// One shard: its sidecar, and the fields every command's shard has.
struct Shard {
  std::string csv, sidecar_file;
  nlohmann::json meta;
  std::string command; /**< "sweep" or "region" */
  long total = 0;      /**< the run's configurations (a sweep) or cells (a region map) */
  long index = 0, count = 0, begin = 0, end = 0;
  long rows = 0, bytes = 0;
  std::string fnv1a64;
};

/// The sidecar field that holds a command's size: "configurations" or "cells".
std::string shard_size_field(const std::string& command);

/// Reads `csv + ".json"`: a shard's sidecar (field "shard"), its command, size, shard range (the
/// one shard_range gives its index and count) and CSV content fields.
Shard read_shard_sidecar(const std::string& csv);

/// All shards of one run in index order: as many as their count, each index once, the sidecars
/// equal but for the fields "shard" and "csv" and `own_fields` (what each shard has of its own).
std::vector<const Shard*> shard_set(const std::vector<Shard>& shards,
                                    const std::vector<std::string>& own_fields);

/// A shard's sidecar without the fields of its own: what the merged sidecar starts from.
nlohmann::json without_shard_fields(nlohmann::json meta, const std::vector<std::string>& own_fields);

/// Refuses (naming --output) an empty output or one that is, or resolves to, one of the shards or
/// their sidecars: the merge would replace what it reads.
void check_merge_output(const std::vector<std::string>& shard_csvs, const std::string& output);

/// The model fields both commands record (a sweep's "fixed", a region's "model"; `prefix` names
/// them in messages, e.g. "fixed."): ds_share, turning, mode, terminal, planar, Q filter and plant.
IterationModel recorded_model(const ShardSidecar& r, const std::string& file, const nlohmann::json& f,
                              const std::string& prefix);

/// %.17g: how the sweeps write numbers.
std::string print17(double v);

/// One data line split into `fields` and their numbers `v` (as many as `columns`): each a finite
/// number written as the sweeps write numbers (%.17g), refused (naming the line) otherwise.
void parse_shard_row(const Shard& s, const std::vector<std::string>& columns, const std::string& line,
                     const std::string& where, std::vector<double>& v, std::vector<std::string>& fields);

/// Reads a shard CSV: a regular file whose first line is `header`, every line ending in a
/// newline; `row(line, where)` checks each data line (where: "line K"), `done(lines)` runs after
/// the last one; then its rows, bytes and FNV-1a 64 must be the ones its sidecar records.
void read_shard_csv(const Shard& s, const std::string& header,
                    const std::function<void(const std::string& line, const std::string& where)>& row,
                    const std::function<void(long lines)>& done);

}  // namespace oilc

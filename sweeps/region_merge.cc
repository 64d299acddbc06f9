// oilc merge of a region map's shards (`oilc region --shard I/N`): the map the sidecars record is
// rebuilt and checked against them, every row against the cell it stands for, and the file pair
// of the unsharded run is written from the merged cells by the writer of the unsharded run.
#include <cmath>
#include <nlohmann/json.hpp>

#include "model/errors.h"
#include "model/parameters.h"
#include "sweeps/region.h"
#include "sweeps/shard_files.h"

namespace oilc {
namespace {

// The range [lo, hi] of one error of the box, inside its key's range.
template <class T>
std::pair<T, T> box_range(const ShardSidecar& r, const std::string& file, const nlohmann::json& box,
                          const std::string& error) {
  const std::string field = "uncertainty." + error;
  const nlohmann::json& v = r.list(box, error, field);
  if (v.size() != 2) refuse_shard(file, "field '" + field + "' must be a list [lo, hi]");
  const ParameterSpec& key = simulation_parameter("model." + error);
  const nlohmann::json pair = {{"lo", v[0]}, {"hi", v[1]}};
  T lo, hi;
  if constexpr (std::is_integral_v<T>) {
    lo = static_cast<T>(
        r.integer(pair, "lo", field + "[0]", static_cast<long>(key.min), static_cast<long>(key.max)));
    hi = static_cast<T>(
        r.integer(pair, "hi", field + "[1]", static_cast<long>(key.min), static_cast<long>(key.max)));
  } else {
    lo = r.number(pair, "lo", field + "[0]");
    hi = r.number(pair, "hi", field + "[1]");
  }
  if (!(key.min <= lo && lo <= hi && hi <= key.max)) {
    refuse_shard(file, "field '" + field + "' must be [lo, hi] with " + print17(key.min) +
                           " <= lo <= hi <= " + print17(key.max));
  }
  return {lo, hi};
}

// The map a shard's sidecar records: its model, box and axes.
RegionSpec recorded_region(const Shard& s) {
  const ShardSidecar r(s.sidecar_file);
  const std::string& file = s.sidecar_file;
  RegionSpec spec;
  spec.progress = false;
  const nlohmann::json& f = r.object(s.meta, "model", "model");
  IterationModel& m = spec.base;
  m = recorded_model(r, file, f, "model.");
  m.n = static_cast<int>(r.integer(f, "waypoints", "model.waypoints", 1, 100000000));
  m.t_iter = r.number(f, "t_iter", "model.t_iter");
  m.b = r.number(f, "b", "model.b");
  m.kxi = r.number(f, "kxi", "model.kxi");
  m.kf_ss = r.number(f, "kf_ss", "model.kf_ss");
  m.kf_ds = r.number(f, "kf_ds", "model.kf_ds");
  m.kl_sagittal = r.number(f, "kl_sagittal", "model.kl_sagittal");
  m.kl_lateral = r.number(f, "kl_lateral", "model.kl_lateral");
  if (!r.has(s.meta, "uncertainty")) refuse_shard(file, "field 'uncertainty' is missing");
  const nlohmann::json& u = s.meta["uncertainty"];
  if (!u.is_null()) {
    const nlohmann::json& box = r.object(s.meta, "uncertainty", "uncertainty");
    UncertaintyBox b;
    b.mass_error = box_range<double>(r, file, box, "mass_error");
    b.height_error = box_range<double>(r, file, box, "height_error");
    b.actuation_lag = box_range<double>(r, file, box, "actuation_lag");
    b.delay_samples = box_range<int>(r, file, box, "delay_samples");
    spec.box = b;
  }
  spec.kf = r.text(r.object(s.meta, "kf", "kf"), "text", "kf.text");
  spec.kl = r.text(r.object(s.meta, "kl", "kl"), "text", "kl.text");
  return spec;
}

// The first field of `recorded` that is not `expected`'s (by key, then nested), "" when alike.
std::string first_difference(const nlohmann::json& recorded, const nlohmann::json& expected,
                             const std::string& prefix = "") {
  for (const auto& [key, value] : expected.items()) {
    if (!recorded.contains(key)) return prefix + key;
    if (value.is_object() && recorded[key].is_object()) {
      const std::string d = first_difference(recorded[key], value, prefix + key + ".");
      if (!d.empty()) return d;
    } else if (recorded[key] != value) {
      return prefix + key;
    }
  }
  for (const auto& [key, value] : recorded.items()) {
    if (!expected.contains(key)) return prefix + key;
  }
  return "";
}

// The marginal cells a nominal shard lists: whole numbers, increasing, inside the shard.
std::vector<long> listed_marginal_cells(const Shard& s, bool robust) {
  const ShardSidecar r(s.sidecar_file);
  const nlohmann::json& shard = s.meta["shard"];
  if (robust) {
    if (shard.contains("marginal_cells"))
      refuse_shard(s.sidecar_file, "field 'shard.marginal_cells' belongs to a nominal map, not a robust one");
    return {};
  }
  const nlohmann::json& list = r.list(shard, "marginal_cells", "shard.marginal_cells");
  std::vector<long> cells;
  for (size_t i = 0; i < list.size(); ++i) {
    const long lo = cells.empty() ? s.begin : cells.back() + 1;
    const nlohmann::json item = {{"cell", list[i]}};
    if (lo >= s.end)
      refuse_shard(s.sidecar_file, "field 'shard.marginal_cells' lists more cells than the shard has");
    cells.push_back(
        r.integer(item, "cell", "shard.marginal_cells[" + std::to_string(i) + "]", lo, s.end - 1));
  }
  return cells;
}

// Checks one shard CSV row by row against the map and stores its cells in `map`.
void read_region_shard(const Shard& s, const RegionSpec& spec, RegionMap& map) {
  const bool robust = spec.box.has_value();
  const std::vector<long> marginal = listed_marginal_cells(s, robust);
  for (long c : marginal) map.marginal_cell[static_cast<size_t>(c)] = 1;
  const std::string header = region_header(spec);
  const std::vector<std::string> columns = {"kf", "kl", robust ? "worst_spectral_radius" : "spectral_radius",
                                            "stable", "rule_stable"};
  const size_t nl = map.kl.values.size();
  std::vector<double> v;
  std::vector<std::string> fields;
  long cell = s.begin;
  const auto row = [&](const std::string& line, const std::string& where) {
    parse_shard_row(s, columns, line, where, v, fields);
    if (cell >= s.end) {
      refuse_shard(s.csv, where + ": more rows than the shard's cells [" + std::to_string(s.begin) + ", " +
                              std::to_string(s.end) + ")");
    }
    const size_t c = static_cast<size_t>(cell);
    const double kf = map.kf.values[c / nl], kl = map.kl.values[c % nl];
    if (v[0] != kf || v[1] != kl) {
      refuse_shard(s.csv, where + ": (kf, kl) = (" + fields[0] + ", " + fields[1] + ") is not cell " +
                              std::to_string(cell) + " of the grid its sidecar records (" + print17(kf) +
                              ", " + print17(kl) + ")");
    }
    const double rho = v[2], stable = v[3], rule = v[4];
    if (!(rho >= 0.0))
      refuse_shard(s.csv, where + ", column " + columns[2] + ": " + fields[2] + " is negative");
    if (rule != (std::abs(kf - kl) < 1.0 ? 1.0 : 0.0))
      refuse_shard(s.csv, where + ", column rule_stable: must be 1 where |kf - kl| < 1, else 0");
    // "stable" is rho < 1 but in a marginal cell (its sidecar's list): 0 or 1 as that says.
    const double expected = rho < 1.0 && !map.marginal_cell[c] ? 1.0 : 0.0;
    if (stable != expected) {
      refuse_shard(s.csv, where + ", column stable: " + fields[3] + " with " + columns[2] + " " + fields[2] +
                              (map.marginal_cell[c] ? " in a marginal cell" : "") + " (must be " +
                              print17(expected) + ")");
    }
    map.rho[c] = rho;
    ++cell;
  };
  read_shard_csv(s, header, row, [&](long) {
    if (cell != s.end) {
      refuse_shard(s.csv, "holds cells up to " + std::to_string(cell - 1) + ", the shard covers [" +
                              std::to_string(s.begin) + ", " + std::to_string(s.end) + ")");
    }
  });
}

}  // namespace

void merge_region_shards(const std::vector<Shard>& shards, const std::string& output) {
  const std::vector<const Shard*> ordered = shard_set(shards, {});
  const Shard& first = *ordered.front();
  RegionSpec spec = recorded_region(first);
  RegionMap map;
  try {
    map = region_grid(spec);
    IterationModel probe = spec.base;
    probe.kf_ss = map.kf.values.front();
    probe.kl_lateral = map.kl.values.front();
    validate(probe);
    if (spec.box) {
      IterationModel corner = spec.base;
      corner.plant.delay_samples = spec.box->delay_samples.second;
      validate(corner);
    }
  } catch (const InputError& e) {
    refuse_shard(first.sidecar_file, std::string("is not a map `oilc region` computes: ") + e.what());
  }
  // Every field but the shard's own must be the one the rebuilt map gives (the version as recorded;
  // the turning angle in degrees, whose conversion may round, as read).
  nlohmann::json common = without_shard_fields(first.meta, {});
  nlohmann::json expected = region_sidecar(spec, map);
  expected["oilc_version"] = common.value("oilc_version", nlohmann::json());
  expected["model"]["turn_angle_deg"] = first.meta["model"]["turn_angle_deg"];
  const std::string differs = first_difference(common, expected);
  if (!differs.empty()) {
    refuse_shard(first.sidecar_file, "field '" + differs + "' is not the one of the map it records");
  }
  for (const Shard* s : ordered) read_region_shard(*s, spec, map);
  region_summary(spec, map);
  add_region_summary(common, map);
  write_region_pair(spec, map, output, {0, map.cells}, common, false);
}

}  // namespace oilc

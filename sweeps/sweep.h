#pragma once
// Parameter sweeps of the iteration matrix's spectrum over a product grid of
// (n, T_iter or T, k_f, k_l, b, k_xi): long-format CSV plus a JSON sidecar with the exact
// parameters and the toolkit version, parallel (TBB) and deterministic: the bytes written do
// not depend on the thread count. --shard I/N computes a contiguous part of the grid;
// merge_shards rebuilds the file of the unsharded run byte for byte.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/spectrum_routes.h"
#include "io/checksum.h"
#include "model/defaults.h"
#include "sweeps/grid.h"

namespace oilc {

/// A default of the sweep grid as a user would type it (%.10g, the shortest text of the number).
inline std::string grid_default(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

struct SweepSpec {
  IterationModel base;                /**< everything not swept (k_f in DS, turning, mode, ...) */
  bool kf_ds_follows_kf = true;       /**< constant k_f unless --kf-ds was given */
  bool kl_sagittal_follows_kl = true; /**< one axis unless --kl-sagittal was given */
  std::string waypoints = grid_default(defaults::kWaypointsPerIteration),
              duration = grid_default(defaults::kIterationDuration),
              kf = grid_default(defaults::kForgettingFactor), kl = grid_default(defaults::kLearningGain),
              b = grid_default(defaults::kTimeConstant), kxi = grid_default(defaults::kDcmGain);
  bool sweep_waypoint_duration = false; /**< `duration` is T (waypoint) instead of T_iter */
  SpectrumMethod method = SpectrumMethod::kAuto;
  bool eigenvalues = false; /**< one row per eigenvalue instead of one per configuration */
  bool norms = false;       /**< add ||A||_2 and the transient peak (builds every matrix) */
  int max_power = kDefaultMaxPower;
  /// With a value: add the stationary noise columns (docs/noise.md) for white error-signal noise
  /// of this std [m]: rms_offset, stochastic_rms [m] and noise_stationary (0 where rho >= 1:
  /// no stationary statistics, both RMS columns 0 there).
  std::optional<double> noise_sigma;
  int shard_index = 0;
  int shard_count = 1;
  bool sharded = false; /**< write the shard fields even for 0/1 (set by --shard) */
  int threads = 0;      /**< 0: all cores */
  bool progress = true;
};

struct SweepOutcome {
  long configurations = 0; /**< in this shard */
  long rows = 0;
  double seconds = 0.0;
};

/// The grid a spec describes (axes: waypoints, t_iter or T, kf, kl, b, kxi).
Grid sweep_grid(const SweepSpec& spec);

/// The columns of the sweep's CSV.
std::vector<std::string> sweep_columns(const SweepSpec& spec);
/// The model of the grid point with these axis values (in the order of sweep_grid): the one
/// mapping from grid values to a model, used by the sweep and by merge_shards' check of rows.
IterationModel sweep_configuration(const SweepSpec& spec, const std::vector<double>& values);
/// The fields every row of configuration `index` (model `m`) starts with, as the sweep writes
/// them: config, waypoints, t_iter, T, kf, kl, b, kxi (%.17g, comma-separated).
std::string sweep_row_prefix(long index, const IterationModel& m);

/// Runs the sweep and writes `csv_path` and `csv_path + ".json"` as one atomic pair. The
/// sidecar's "csv" field records what the CSV holds: data rows (after the header), bytes and
/// the FNV-1a 64 checksum of the bytes (16 hex digits).
SweepOutcome run_sweep(const SweepSpec& spec, const std::string& csv_path);

/// The sidecar's "csv" field.
nlohmann::json csv_content_json(long rows, const Fnv1a64& checksum);

/// Rebuilds a sweep from all its shards (any order); the shards of a region map (their sidecars'
/// "command") go to merge_region_shards (sweeps/region.h). Checks every sidecar field it relies on
/// (type and range), that the shards belong together and cover the grid, and every shard CSV
/// against its sidecar: header, row count, bytes and checksum, finite numbers in every column,
/// configurations in order, each once, inside the shard's range. Each row also against the sweep
/// the sidecar records: its parameters are those of its configuration of the grid, every number
/// is written as the sweep writes it (%.17g: no sign, space, hex or other spelling), the values
/// lie in their ranges (rho, |lambda| and the norms >= 0, |lambda| = |re + i im|, the eigenvalues
/// of a configuration sorted as the sweep sorts them and as many as the matrix has, where the
/// route returns them all). InputError naming the file otherwise; also an output that is, or
/// resolves to, one of the shards or sidecars. Writes `output` and its sidecar as the unsharded
/// run would, as one atomic pair.
void merge_shards(const std::vector<std::string>& shard_csvs, const std::string& output);

}  // namespace oilc

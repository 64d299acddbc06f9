#pragma once
// The (k_f, k_l) stability map at given T_iter and n, against the thesis's rule
// |k_f - k_l| < 1 (3.39): cells where the rule says stable and the system is not ("false
// stable"), and the reverse ("false unstable"), as counts and areas on the grid, and the exact
// mismatch of the rule's k_l interval (k_f - 1, k_f + 1) against the true intervals per k_f.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/robustness.h"
#include "sweeps/boundary.h"
#include "sweeps/grid.h"

namespace oilc {

struct RegionSpec {
  IterationModel base;
  std::string kf = "0:1.5:0.01";
  std::string kl = "-1:2.5:0.01";
  int threads = 0;
  bool progress = true;
  /// With a box of positive width every cell holds the worst case over it (the quick grid of
  /// `robust`), and "stable" means stable for every plant in the box.
  std::optional<UncertaintyBox> box;
  RobustOptions robust;
  /// --shard I/N: compute the cells shard_range(cells, I, N) gives (row-major order) and write
  /// them as a shard that `oilc merge` joins to the file of the unsharded run.
  int shard_index = 0;
  int shard_count = 1;
  bool sharded = false;
};

struct RowBoundary {
  double kf;
  StabilityIntervals true_intervals; /**< k_l where rho < 1, inside the grid's k_l range */
  double rule_only = 0.0;            /**< length of k_l the rule accepts and the system rejects */
  double true_only = 0.0;            /**< length the system accepts and the rule rejects */
};

struct RegionMap {
  ParameterValues kf, kl;
  std::vector<double> rho; /**< row-major: rho[i * kl.size() + j] for (kf_i, kl_j) */
  long cells = 0;
  long false_stable = 0;   /**< rule stable, rho >= 1 */
  long false_unstable = 0; /**< rule unstable, rho < 1 */
  /// Cells whose rho lies within its numerical uncertainty of 1 (docs/lifted-model.md): neither
  /// stable nor unstable, counted here and in neither false_* count; "stable" 0 in the CSV.
  long marginal = 0;
  std::vector<char> marginal_cell; /**< row-major like rho */
  double cell_area = 0.0;          /**< mean dk_f times mean dk_l of the grid */
  /// The false cells' area, each cell weighted by its widths (half the distance to each neighbour,
  /// a whole spacing at the ends): count x cell_area for ranges, right for uneven lists too.
  double false_stable_area = 0.0;
  double false_unstable_area = 0.0;
  std::vector<RowBoundary> rows; /**< exact per-k_f comparison (constant gains only) */
  double max_rule_only = 0.0;    /**< largest per-row length the rule wrongly accepts */
  double max_true_only = 0.0;
  double area_rule_only = 0.0; /**< integrated over k_f (trapezoid) */
  double area_true_only = 0.0;
  /// With a box: the delay values each cell's quick search tries (searched_delays), and whether
  /// they are all of the box's (else the worst may lie between them).
  int delays_searched = 0;
  bool all_delays = true;
};

/// The map with its grid and no cells computed: the axes (InputError naming kf or kl for a value
/// given twice), rho and the marginal flags sized (all 0), the delay values a cell's search tries.
RegionMap region_grid(const RegionSpec& spec);

/// The cells of a sharded spec: shard_range over the row-major cells.
ShardRange region_shard(const RegionSpec& spec, const RegionMap& map);

/// InputError naming kf or kl for a value given twice. A sharded spec computes the cells of its
/// shard alone (the others stay 0) and no summary: region_summary needs every cell.
RegionMap compute_region(const RegionSpec& spec, bool exact_rows = true);

/// The summary of a map whose every cell is computed: the false and marginal counts and areas,
/// and the exact rows when `exact_rows` and region_has_exact_rows.
void region_summary(const RegionSpec& spec, RegionMap& map, bool exact_rows = true);

/// Whether compute_region computes the exact rows (RegionMap::rows) over these k_l values: a
/// constant-gain axis without a box, and a k_l range of positive width (one value has no area).
bool region_has_exact_rows(const RegionSpec& spec, const ParameterValues& kl);

/// CSV kf,kl,spectral_radius,stable,rule_stable (worst_spectral_radius over the box when the
/// map is robust) and a JSON sidecar with the summary. A sharded spec writes the rows of its
/// shard and a sidecar without the summary, with the fields "shard" (index, count, begin, end;
/// for a nominal map "marginal_cells", the marginal cells of the shard) and "csv" (rows, bytes,
/// FNV-1a 64 of the CSV), as a sweep's shard.
void write_region_csv(const RegionSpec& spec, const RegionMap& map, const std::string& path);

/// The CSV header of the map.
std::string region_header(const RegionSpec& spec);
/// The sidecar's fields that describe the map rather than sum it up (version, command, model,
/// uncertainty box, delays searched, axes, cells): those every shard of it has alike.
nlohmann::json region_sidecar(const RegionSpec& spec, const RegionMap& map);
/// Adds the summary fields of an unsharded map (region_summary's counts, areas and rows).
void add_region_summary(nlohmann::json& sidecar, const RegionMap& map);
/// Writes the rows of cells [range.begin, range.end) to `path` and `sidecar` to `path`.json, as
/// one atomic pair; with `content` the sidecar gets the CSV's "csv" field first.
void write_region_pair(const RegionSpec& spec, const RegionMap& map, const std::string& path,
                       const ShardRange& range, nlohmann::json sidecar, bool content);

/// `oilc merge` of a region map's shards (sweeps/region_merge.cc): the sidecars checked for the
/// same map (model, box, axes, cells), all shards each once, every row against the cell of the
/// grid it stands for, then the file pair of the unsharded run (the summary recomputed from the
/// merged cells). InputError naming the file otherwise.
struct Shard;
void merge_region_shards(const std::vector<Shard>& shards, const std::string& output);

}  // namespace oilc

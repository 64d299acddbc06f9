#pragma once
// The (k_f, k_l) stability map at given T_iter and n, against the thesis's rule
// |k_f - k_l| < 1 (3.39): cells where the rule says stable and the system is not ("false
// stable"), and the reverse ("false unstable"), as counts and areas on the grid, and the exact
// mismatch of the rule's k_l interval (k_f - 1, k_f + 1) against the true intervals per k_f.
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

/// InputError naming kf or kl for a value given twice.
RegionMap compute_region(const RegionSpec& spec, bool exact_rows = true);

/// Whether compute_region computes the exact rows (RegionMap::rows) over these k_l values: a
/// constant-gain axis without a box, and a k_l range of positive width (one value has no area).
bool region_has_exact_rows(const RegionSpec& spec, const ParameterValues& kl);

/// CSV kf,kl,spectral_radius,stable,rule_stable (worst_spectral_radius over the box when the
/// map is robust) and a JSON sidecar with the summary.
void write_region_csv(const RegionSpec& spec, const RegionMap& map, const std::string& path);

}  // namespace oilc

#pragma once
// Robust convergence: the spectral radius of the learning loop over a box of plant errors
// (mass, CoM height, actuation lag, delay) about the robot's nominal plant (docs/robustness.md).
//
// The worst case need not lie at a vertex of the box, so it is searched on a grid (ends
// included) and then refined by NLopt's BOBYQA from the best grid points, the delay held at its
// grid value (it is a whole number of control samples). The margin scale is the largest s in
// [0, cap] for which the box scaled by s about the nominal plant is stable throughout, found by
// bisection on s (the scaled boxes are nested, so their worst case grows with s).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/learning_axes.h"
#include "analysis/plant_mismatch.h"

namespace oilc {

/// The full search (robust, check, tune's result) tries every delay value of a box that holds at
/// most this many (the key's whole range holds 101).
inline constexpr int kAllDelaysUpTo = 101;

struct RobustOptions {
  int grid = 5;         /**< points per continuous error range, ends included */
  int delay_points = 4; /**< delay values tried by the quick search, and by the full search over a box of more
                           than kAllDelaysUpTo values; ends included (all when fewer) */
  int refine_starts = 3;         /**< best grid points refined by BOBYQA */
  int refine_evaluations = 40;   /**< BOBYQA evaluations per start */
  double scale_cap = 10.0;       /**< largest margin scale searched */
  double scale_tolerance = 1e-3; /**< bisection stops when the bracket is this narrow */
  int quick_grid = 3; /**< grid points per range of the quick search (no refinement): each bisection step of
                         the margin scale and each objective of a robust tune */
  /// Called as the search goes with what is done of how much in a named stage ("grid", "margin
  /// scale"), for progress lines: the CLI wires it to sweeps/progress.h (analysis/ does not
  /// print). Empty: no calls.
  std::function<void(const std::string& stage, long done, long total)> progress;
};

/// InputError naming the option for values out of range.
void validate(const RobustOptions& o);

/// The worst case of one learning axis (analysis/learning_axes.h).
struct AxisWorstCase {
  std::string axis; /**< "sagittal", "lateral" or "both" */
  double kl = 0.0;  /**< its learning gain */
  double spectral_radius = 0.0;
  PlantMismatch point; /**< the plant where that axis's worst case is attained */
};

struct WorstCase {
  double spectral_radius = 0.0;
  PlantMismatch point;     /**< the plant where it is attained */
  long evaluations = 0;    /**< spectral radii computed */
  int grid_points = 0;     /**< of them on the grid */
  int delays_searched = 1; /**< delay values of the grid */
  bool all_delays = true;  /**< every delay value of the box among them (else the worst may lie between) */
  /// Per independent axis, each searched on its own (the larger sets spectral_radius and
  /// point; a tie goes to the sagittal axis); empty when turning couples the axes and the plane
  /// is searched as one.
  std::vector<AxisWorstCase> axes;
  /// The axis whose worst case is spectral_radius ("both" for alike axes; empty when coupled).
  std::string deciding_axis;
};

/// The delay values a search tries: every one of the box's when it holds at most kAllDelaysUpTo
/// (full search) or delay_points (quick), else delay_points of them evenly spread, ends included.
std::vector<int> searched_delays(const UncertaintyBox& box, const RobustOptions& o, bool quick);

/// The worst spectral radius of `m` (its plant is the nominal point) over `box`: the full
/// search (grid + refinement), or with `quick` the quick grid alone. Two axes that do not couple
/// are searched one after the other (grid_points is then the grid of one axis, evaluations
/// the sum).
/// @pre the box's ranges lie in the simulator's key ranges (gain files check that).
WorstCase worst_case(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o,
                     bool quick = false);

/// The box scaled by s about the nominal plant: [nom + s (lo - nom), nom + s (hi - nom)], each
/// clipped to the key's allowed range; the delay is rounded outward to whole samples.
UncertaintyBox scaled_box(const PlantMismatch& nominal, const UncertaintyBox& box, double s);

/// Whether the nominal errors lie in the box (the margin scale is defined only then).
bool contains(const UncertaintyBox& box, const PlantMismatch& nominal);

struct Sensitivity {
  std::string error;              /**< mass_error, height_error, actuation_lag, delay_samples */
  double value = 0.0;             /**< d rho / d error at the nominal plant [1 / unit of the error] */
  std::string unit;               /**< of the error */
  bool available = true;          /**< false: delay on a continuous-time model */
  std::optional<double> up, down; /**< the one-sided slopes (absent at an end of the range) */
  bool smooth = true;             /**< the two agree to 10 %: no eigenvalue crossing at the nominal plant */
};

struct RobustReport {
  UncertaintyBox box;
  RobustOptions options;
  double nominal_spectral_radius = 0.0;
  /// The nominal rho of each independent axis (their worst cases: worst.axes); empty when
  /// turning couples the axes.
  std::vector<AxisRadius> nominal_axes;
  WorstCase worst;
  bool margin_scale_defined = false; /**< the nominal errors lie in the box */
  double margin_scale = 0.0;         /**< largest stable scale s of the box, <= cap */
  bool margin_scale_capped = false;  /**< stable up to the cap */
  /// The box the margin scale stands for: scaled_box at margin_scale, each range clipped to its
  /// key's allowed range, and which ranges were clipped ("mass_error", ...): there "s times the
  /// box" was not searched whole, only this part of it.
  UncertaintyBox margin_box;
  std::vector<std::string> margin_box_clipped;
  std::vector<Sensitivity> sensitivities;
  long evaluations = 0; /**< all spectral radii computed */
};

RobustReport robust_analysis(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o = {});

/// The plant errors by name: "mass_error", "height_error", "actuation_lag", "delay_samples".
const std::vector<std::string>& plant_error_names();
/// The plant with one error set to `value`, and the value of one error (InputError for an
/// unknown name).
PlantMismatch with_error(PlantMismatch p, const std::string& error, double value);
double error_value(const PlantMismatch& p, const std::string& error);

struct Tolerance {
  std::string error;
  double direction = 1.0;    /**< +1: growing error, -1: shrinking (mass and height only) */
  double limit = 0.0;        /**< the error where rho first reaches 1 (bracket mid-point) */
  bool within_range = false; /**< false: stable up to the end of the key's range (limit = that end) */
};

/// How much of one error, alone, the loop tolerates: walking from the nominal value in
/// `direction` over the key's range (a scan of `scan` points, then bisection to `tolerance`
/// of the range; whole samples for the delay, which needs a sampled model).
Tolerance tolerance(const IterationModel& m, const std::string& error, double direction, int scan = 40,
                    double tolerance = 1e-4);

}  // namespace oilc

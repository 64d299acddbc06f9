#pragma once
// Gain selection by derivative-free optimisation (NLopt): the learning gains that make the
// learning converge fastest in the worst case over the walking timings a robot uses.
//
// The objective, the largest spectral radius over the iteration durations, is continuous but
// not smooth (a maximum over eigenvalues and over timings), and with SS/DS-varying k_f every
// evaluation is a dense eigen-decomposition: the setting for a global derivative-free search
// (DIRECT-L) polished by a local one (BOBYQA).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/learning_axes.h"
#include "analysis/robustness.h"
#include "model/parameter_spec.h"

namespace oilc {

/// Whose learning gain the search moves: both axes together, or one (the other keeps the gains
/// file's value).
enum class TunedAxes { kBoth, kSagittal, kLateral };

/// The values of `oilc tune --tune` (which gains move) and `--axis` (whose k_l), the Python
/// keywords `tune` and `axis`: TuningSpec's defaults first (k_l alone, both axes together).
inline const std::vector<std::string> kTunedGainChoices = {"kl", "kf-ds", "both"};
inline const std::vector<std::string> kTunedAxisChoices = {"both", "sagittal", "lateral"};

struct TuningSpec {
  IterationModel base;                 /**< timing, model, fixed gains */
  std::vector<double> t_iters = {2.4}; /**< iteration durations to cover [s] */
  double dt_ilc = 0.01;                /**< waypoint spacing: n = T_iter / dt_ILC [s] */
  bool tune_kl = true;                 /**< k_l (of the axes in `axes`) */
  TunedAxes axes = TunedAxes::kBoth;   /**< whose k_l is tuned */
  bool tune_kf_ds = false;             /**< the DS forgetting factor */
  double kl_lo = 0.05, kl_hi = 2.5;
  double kf_ds_lo = 0.3, kf_ds_hi = 1.0;
  int max_evaluations = 200;
  /// A robot that is not the model: the objective becomes the worst case over the box as well
  /// (the quick grid of `robust` inside the search; the full search for the result).
  std::optional<UncertaintyBox> box;
  RobustOptions robust;
  /// Called after every objective evaluation with what is done of how much in a named stage
  /// ("evaluations"; the Pareto front: "grid", "refinement 1", ...), for progress lines; the
  /// CLI wires it to sweeps/progress.h (analysis/ does not print). Empty: no calls.
  std::function<void(const std::string& stage, long done, long total)> progress;
};

struct TuningResult {
  /// The gains found, each tuned one rounded to kPastedDigits significant digits: the numbers
  /// printed and pasted into a gains file, at which every rho of the result is evaluated.
  double kl = 0.0, kf_ds = 0.0;
  double worst_rho = 0.0;             /**< the objective at the optimum */
  std::vector<double> rho_per_t_iter; /**< the objective at each T_iter */
  /// Each independent axis of the result, worst over the timings (and the box): the tuned axis
  /// and the one that kept the file's gain (empty when turning couples the axes).
  std::vector<AxisRadius> axes;
  /// The largest rho over every axis, timing (and the box): with the file's own timing alone
  /// (no --t-iter), what `oilc check` of the gains file with the result pasted in compares with
  /// 1 - margin.
  double all_axes_rho = 0.0;
  std::string deciding_axis; /**< the axis of all_axes_rho ("both", ...; empty when coupled) */
  int evaluations = 0;
  std::string algorithm;
  /// Whether the learning converges at the optimum: worst_rho < 1 and no timing marginal (rho = 1
  /// within its uncertainty, the rule of oilc eig). An optimum that does not converge is still
  /// returned (the least divergent gains of the range); `oilc tune` exits 1 on it.
  bool converges = false;
  bool marginal = false;
};

/// The options of `oilc tune` that set a TuningSpec, the keywords of `oilc.tune` alike (the
/// CLI's flag is --KEY with '-' for '_'): tune, axis (the choices), kl_range and kf_ds_range
/// (FROM:TO, each inside its gains-file key's range), max_evaluations (with its range). The
/// defaults are TuningSpec's.
const std::vector<ParameterSpec>& tuning_option_table();

/// InputError for empty timings, bad bounds, or T_iter not a multiple of dt_ILC.
TuningResult tune_gains(const TuningSpec& spec);

/// The objective evaluations tune_gains may make for `max_evaluations`: DIRECT-L's share
/// max(10, 3/4 of it), then BOBYQA's max(10, 1/4 of it) (either may stop early).
struct EvaluationBudget {
  int global = 0, local = 0;
  int total() const { return global + local; }
};
EvaluationBudget evaluation_budget(int max_evaluations);

/// Sets which gains the spec tunes from the names of kTunedGainChoices (`tune`) and
/// kTunedAxisChoices (`axis`); InputError naming `tune_name` or `axis_name` otherwise.
void set_tuned(TuningSpec& spec, const std::string& tune, const std::string& axis,
               const std::string& tune_name = "--tune", const std::string& axis_name = "--axis");

/// The checks tune_gains makes before any search, naming the flags (--t-iter, --kl-range,
/// --kf-ds-range, --max-evaluations): InputError or ResourceLimitError. Every timing is
/// evaluated once at the middle of the ranges, so that a failure names the timing (not with
/// `evaluate` false: the ranges and values alone, before a cost estimate).
void validate(const TuningSpec& spec, bool evaluate = true);

/// Significant digits of the tuned gains (the printed gains-file lines).
inline constexpr int kPastedDigits = 6;

/// The model the objective evaluates at T_iter = `t_iter`: n = T_iter / dt_ILC, k_l on the
/// tuned axes (the other keeps the file's), k_f in DS.
IterationModel tuning_model(const TuningSpec& spec, double t_iter, double kl, double kf_ds);

/// The axis the objective covers: "sagittal" or "lateral" when only that axis's k_l is tuned
/// (the other axis does not move), empty when the tuned gains move both (k_f in DS, or k_l of
/// both axes) or turning couples the axes.
std::string objective_axis(const TuningSpec& spec);

/// The objective: max over the spec's T_iter values (and the box, by the quick or with `full`
/// the full robust search) of rho at (k_l, k_f in DS), of the objective axis alone when there is
/// one.
double worst_case_radius(const TuningSpec& spec, double kl, double kf_ds,
                         std::vector<double>* per_t_iter = nullptr, bool full = false);

}  // namespace oilc

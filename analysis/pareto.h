#pragma once
// Gain selection by the trade-off (docs/gain-selection.md, "Choosing k_l by the trade-off"): the
// Pareto front of convergence against noise over k_l and/or k_f in DS.
//
// Every grid point (k_l, k_f in DS) is scored by two numbers to be made small:
//  - convergence: the worst spectral radius over the timings (and the gains file's uncertainty
//    box, by the full search of `oilc check` / `oilc robust`), worst_case_radius of
//    analysis/gain_tuning.h; or the iterations to reduce a repetitive error 10-fold
//    (analysis/transient_metrics.h), the largest over the timings;
//  - noise: the stationary RMS of v_m - v_d under a white noise of std sigma on the learner's
//    error signal (analysis/noise.h, `oilc noise`'s stochastic_rms), the largest over the
//    timings, at the nominal plant of the gains file.
// A point is on the front when no other point is at least as good in both and better in one.
// Gains that do not converge (rho >= 1 at some timing or plant of the box) are never on it.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/gain_tuning.h"
#include "model/parameter_spec.h"

namespace oilc {

enum class ConvergenceObjective { kSpectralRadius, kIterationsTo10x };

/// The values of `oilc tune --objective` (rho: the NLopt search of tune_gains; pareto: the front)
/// and `--convergence` (rho, iterations), the Python keywords alike: the defaults first.
inline const std::vector<std::string> kTuneObjectiveChoices = {"rho", "pareto"};
inline const std::vector<std::string> kConvergenceChoices = {"rho", "iterations"};
/// The objective of a name of kConvergenceChoices; InputError naming `name` otherwise.
ConvergenceObjective parse_convergence(const std::string& name, const std::string& text);

struct ParetoSpec {
  TuningSpec tuning;         /**< timings, model, ranges, tuned gains, box, progress callback */
  double noise_sigma = 1e-3; /**< std of the white noise on the learner's error signal, per update [m] */
  int points = 21;           /**< grid values per tuned gain, ends included */
  /// Refinement rounds: each halves the spacing and evaluates the neighbours of every front
  /// point (in each tuned gain and, for both, diagonally) that are not yet evaluated.
  int refine = 0;
  ConvergenceObjective convergence = ConvergenceObjective::kSpectralRadius;
};

struct ParetoPoint {
  double kl = 0.0, kf_ds = 0.0;
  /// Nominal rho < 1 and (with a box) the worst case < 1 at every timing.
  bool converges = false;
  double worst_spectral_radius = 0.0;             /**< max over the timings (and the box) */
  std::vector<double> spectral_radius_per_t_iter; /**< (over the box) at each timing */
  /// max over the timings; absent when the learning does not converge or 0.1 is not reached
  /// within the transient metrics' horizon at some timing [iterations]
  std::optional<int> iterations_to_10x;
  std::optional<double> stochastic_rms;          /**< max over the timings [m]; absent when not converging */
  std::vector<double> stochastic_rms_per_t_iter; /**< [m], empty when not converging */
  bool on_front = false;
  int round = 0; /**< 0: the grid; r: refinement round r */
};

struct ParetoResult {
  std::vector<ParetoPoint> points; /**< every point evaluated, by k_l then k_f in DS */
  std::vector<size_t> front;       /**< indices into points, by increasing convergence objective */
  double kl_spacing = 0.0, kf_ds_spacing = 0.0; /**< of the finest round (0 for a gain not tuned) */
};

/// The options of `oilc tune` that set a ParetoSpec beside its TuningSpec, the keywords of
/// `oilc.tune` alike: objective, convergence (the choices), noise_sigma (in (0, max] m), points
/// and refine (each with its range). The defaults are ParetoSpec's and the first choices.
const std::vector<ParameterSpec>& pareto_option_table();

/// InputError naming the option (noise_sigma, points, refine and the tune flags of
/// validate(TuningSpec)) with its range.
void validate(const ParetoSpec& spec);
/// The front's own options alone (--noise-sigma, --points, --refine): no model is evaluated.
void validate_front_options(const ParetoSpec& spec);

/// One point, scored (the same functions `oilc check`, `oilc noise` and `oilc eig` call).
ParetoPoint evaluate_pareto_point(const ParetoSpec& spec, double kl, double kf_ds);

/// The grid, its refinements and the front.
ParetoResult pareto_front(const ParetoSpec& spec);

/// The convergence objective of a point (infinite when absent or not converging).
double convergence_value(const ParetoSpec& spec, const ParetoPoint& p);

/// Indices of the non-dominated pairs (a, b), both minimised: no other pair is <= in both and
/// < in one. Equal pairs are both kept. Pairs with a non-finite entry are never kept. Sorted by
/// a, then b.
std::vector<size_t> non_dominated(const std::vector<std::pair<double, double>>& objectives);

const char* convergence_name(ConvergenceObjective c);

}  // namespace oilc

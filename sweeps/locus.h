#pragma once
// Eigenvalue loci over one parameter (Figures 3.6 and 3.8): every branch, tracked by
// continuity between steps with an assignment between consecutive spectra (not by sorting by
// modulus, which swaps branches where they cross in modulus), the maximum-eigenvalue locus,
// and the parameter values where it crosses the unit circle (bisection of rho - 1).
#include <functional>
#include <string>
#include <vector>

#include "analysis/spectrum_routes.h"

namespace oilc {

enum class LocusParameter { kLearningGain, kForgettingFactor, kIterationDuration };
/// The parameters by name (`oilc locus --over`, the Python keyword `over`), LocusSpec's default first.
inline const std::vector<std::string> kLocusParameterChoices = {"kl", "kf", "t_iter"};
/// The parameter of a name of kLocusParameterChoices; InputError naming `name` otherwise.
LocusParameter parse_locus_parameter(const std::string& name, const std::string& text);

/// A locus of fewer steps also computes rho at this many evenly spaced values (ends included)
/// to look for crossings: two steps alone would miss a pair of crossings between them.
inline constexpr int kLocusCrossingScan = 101;

struct LocusSpec {
  IterationModel base;
  LocusParameter over = LocusParameter::kLearningGain;
  double from = -1.2;
  double to = 2.2;
  int steps = 341; /**< parameter values, both ends included */
  SpectrumMethod method = SpectrumMethod::kAuto;
  double crossing_tolerance = 1e-9; /**< bisection bracket of a crossing's parameter */
  /// A crossing is reported only where | |lambda_max| - 1 | <= this; a bracket whose bisection
  /// ends farther from the unit circle is a NumericalError, not a number.
  double crossing_residual = 1e-6;
  int max_refinement = 10; /**< step halvings allowed where an assignment is ambiguous */
  bool progress = false;   /**< progress lines on stderr (steps tracked, then crossings) */
  /// Called after each spectrum of the tracking with the spectra computed so far (steps and the
  /// refinements' step halvings) and the steps tracked before the one in progress (the first value
  /// counts as one), so that a caller can stop a locus whose halvings make it far longer than its
  /// estimate (sweeps/work_cost.h: require_locus_feasible). Empty: no calls.
  std::function<void(long spectra, int steps_done)> on_work;
};

struct LocusCrossing {
  double parameter;
  Complex eigenvalue; /**< the eigenvalue of largest modulus there */
  bool leaving;       /**< rho goes from < 1 to > 1 with the parameter increasing */
};

struct LocusResult {
  std::vector<double> parameters;             /**< the grid */
  std::vector<std::vector<Complex>> branches; /**< branches[b][k]: branch b at step k */
  std::vector<int> max_branch;                /**< branch of largest modulus at each step */
  std::vector<LocusCrossing> crossings;
  std::string method;            /**< route and tracking space */
  int refinements = 0;           /**< intermediate steps inserted */
  int hungarian_assignments = 0; /**< steps that needed the optimal assignment */
  long spectra = 0;              /**< spectra computed for the tracking (steps and refinements) */
  /// The crossings are the sign changes of rho - 1 between consecutive values of the parameter
  /// with a spectrum (steps, refinements, the scan of a coarse locus): how many there were and
  /// the largest gap between neighbours (a pair of crossings closer than a gap is not seen).
  long crossing_probes = 0;
  double crossing_gap = 0.0;
};

/// Crossings: see LocusResult::crossing_probes.
/// NumericalError where a sign change of rho - 1 does not bisect to a point on the unit circle
/// (within crossing_residual), e.g. a non-finite spectrum at one end of a wide step.
LocusResult compute_locus(const LocusSpec& spec);

/// The model with the locus parameter set to `value`.
IterationModel locus_model(const LocusSpec& spec, double value);

/// Minimum-cost assignment of a square cost matrix (Hungarian algorithm, O(m^3)):
/// result[i] = column assigned to row i.
std::vector<int> optimal_assignment(const std::vector<std::vector<double>>& cost);

/// CSV parameter,branch,re,im,abs,is_max (one row per branch and step) and a JSON sidecar
/// with the parameters and the crossings.
void write_locus_csv(const LocusSpec& spec, const LocusResult& result, const std::string& path);
const char* locus_parameter_name(LocusParameter p);
}  // namespace oilc

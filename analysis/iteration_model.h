#pragma once
// One description of "the learning loop a user has" (walking timing, model, gains), the
// iteration matrix that belongs to it and its spectrum by the right route. `oilc eig`,
// `oilc check` and the sweeps all go through here.
#include <optional>
#include <string>
#include <vector>

#include "analysis/characteristic_polynomial.h"
#include "analysis/lifted_model.h"
#include "analysis/plant_mismatch.h"
#include "analysis/spectrum.h"
#include "model/defaults.h"

namespace oilc {

struct IterationModel {
  int n = defaults::kWaypointsPerIteration;     /**< waypoints per iteration, T_iter / dt_ILC */
  double t_iter = defaults::kIterationDuration; /**< iteration duration 2 (T_SS + T_DS) [s] */
  double ds_share = defaults::kDsShare;         /**< T_DS / (T_SS + T_DS) (thesis: 0.3 / 1.2) */
  double b = defaults::kTimeConstant;           /**< [s] */
  double kxi = defaults::kDcmGain;              /**< [1/s] */
  double kf_ss = 1.0;                           /**< forgetting factor in SS */
  double kf_ds = 1.0;                           /**< forgetting factor in DS */
  double kl_sagittal = 1.0;                     /**< learning gain, sagittal */
  double kl_lateral = 1.0;                      /**< learning gain, lateral */
  double turn_angle = 0.0;                      /**< Delta alpha per iteration [rad] */
  ErrorSignal mode = ErrorSignal::kMeasured;
  TerminalAnchor terminal = TerminalAnchor::kAnalysis;
  bool planar = false; /**< both axes (also implied by per-axis gains or turning) */
  /// Q-filter half-width w [waypoints] (ilc.q_filter, --q-filter; docs/lifted-model.md): 0 off.
  /// The state gains w history offsets per axis; no polynomial route applies.
  int q_filter = 0;
  PlantMismatch plant; /**< the robot where it is not the learner's model */

  double waypoint_duration() const { return t_iter / n; }
  bool constant_gains() const { return kf_ss == kf_ds; }
  bool needs_plane() const { return planar || kl_sagittal != kl_lateral || turn_angle != 0.0; }
};

/// One axis, constant gains: the model of Sections 3.2.1-3.2.3 (b, k_xi at the thesis values).
IterationModel constant_gain_model(int n, double t_iter, double kf, double kl);

/// InputError naming the parameter for a non-positive duration, n < 1, non-finite gains.
void validate(const IterationModel& m);

/// Whether waypoint j of the iteration lies in single support (the SS/DS pattern of the step
/// plan, Section 3.1.1: SS, DS, SS, DS).
std::vector<bool> single_support_pattern(int n, double t_iter, double ds_share);

/// One-axis spec of the lateral (or, with `sagittal`, the sagittal) learning loop.
LiftedSpec lifted_spec(const IterationModel& m, bool sagittal = false);
PlanarLiftedSpec planar_spec(const IterationModel& m);

/// The iteration matrix: (n+1+w) x (n+1+w), or 2(n+1+w) square for the plane (w: the
/// Q-filter's half-width, 0 by default); with a plant that is not nominal, the mismatched
/// matrix of dimension axes (P + n + w), P the plant's states.
Eigen::MatrixXd build_iteration_matrix(const IterationModel& m);
/// Its dimension, without building it.
long iteration_matrix_dimension(const IterationModel& m);

/// kArnoldi: the matrix-free route of analysis/arnoldi.h (the few eigenvalues of largest
/// modulus); auto takes it where no polynomial applies and the dimension is at least
/// kArnoldiMinDimension.
enum class SpectrumMethod { kAuto, kDense, kPolynomial, kArnoldi };

/// The route a spectrum of `m` takes for `method`: the four-term polynomial (nominal plant),
/// the mismatch polynomial, the matrix-free Arnoldi route, or the dense eigensolver. `reason`
/// gets why (e.g. "auto: constant gains, ..."). InputError when `method` is kPolynomial and no
/// polynomial applies. The routes fall back to dense at run time only when their own
/// validation fails (and the matrix fits).
enum class SpectrumRoute { kDense, kFourTerm, kMismatch, kArnoldi };
SpectrumRoute spectrum_route(const IterationModel& m, SpectrumMethod method, std::string* reason = nullptr);

/// The polynomial route applies for a nominal plant, constant gains, the analysis terminal, and
/// one axis, two uncoupled axes (no turning) or an isotropic plane. `why_not` gets the reason
/// otherwise.
bool polynomial_route_applies(const IterationModel& m, std::string* why_not = nullptr);

struct SpectrumReport {
  std::vector<Complex> eigenvalues; /**< sorted by decreasing modulus (arnoldi: the few largest only) */
  double spectral_radius = 0.0;
  std::string method;                     /**< "dense" or "poly (<root finder>)" */
  std::string reason;                     /**< why that route */
  std::optional<double> norm2;            /**< ||A||_2, when the matrix was built */
  std::optional<TransientPeak> transient; /**< absent when rho >= 1 (unbounded) */
  /// Numerical uncertainty of spectral_radius from the route's error: the polynomial route's
  /// backward errors (spectral_radius_uncertainty), dim eps ||A||_F for the dense route, a
  /// heuristic dim eps max(1, rho) for the mismatch polynomial, the dominant Ritz pair's
  /// residual plus dim eps ||A v|| for the Arnoldi route (docs/lifted-model.md).
  double rho_uncertainty = 0.0;
  /// |rho - 1| <= rho_uncertainty: whether rho < 1 is not decided by the arithmetic.
  bool marginal = false;
};

struct SpectrumOptions {
  SpectrumMethod method = SpectrumMethod::kAuto;
  bool norms = true;                /**< also ||A||_2 and the transient peak (build the matrix) */
  int max_power = kDefaultMaxPower; /**< powers searched for the transient peak */
};

SpectrumReport analyse_spectrum(const IterationModel& m, const SpectrumOptions& options = {});

/// Spectral radius only, by the fastest route that applies (no sorting, no norms). The polynomial
/// routes (auto or poly) take their radius-only form, radius_only() of
/// analysis/characteristic_polynomial.h and analysis/mismatch_polynomial.h: a few roots and a
/// count of the roots outside a circle just beyond them, or all roots where the count is not the
/// expected one (docs/lifted-model.md, "The spectral radius alone").
double spectral_radius_of(const IterationModel& m, SpectrumMethod method = SpectrumMethod::kAuto);

/// The roots of the last mismatch polynomial(s) solved, one list per axis: searches over plants
/// (robust worst cases) pass one cache along a line of neighbouring plants so that each root
/// finder starts from its neighbour's roots.
struct RootCache {
  std::vector<std::vector<Complex>> roots;
};

/// spectral_radius_of(m) by the automatic route; where that is the mismatch polynomial and its
/// radius-only route falls back to all roots, those are warm-started from `cache` (cold when the
/// cache does not fit or the warm start fails its validation) and left in it. The same spectral
/// radius to rounding.
double spectral_radius_of(const IterationModel& m, RootCache& cache);

/// For `oilc bench` and tests, to compare the routes in one run: off, spectral_radius_of takes every
/// root of the polynomial routes (and builds every plant's polynomial anew), as before the
/// radius-only routes. On by default; process-wide.
void use_radius_only_routes(bool on);

/// A result within its numerical uncertainty of 1 is "marginal": neither stable nor unstable.
bool is_marginal(double rho, double uncertainty);

struct RadiusEstimate {
  double rho = 0.0;
  /// Computed (as in SpectrumReport) only when rho is within kMarginalScreen of 1; NaN otherwise
  /// (the verdict does not need it there).
  double uncertainty = 0.0;
  bool marginal = false;
};
/// Uncertainties above this are not looked for by spectral_radius_estimate (they would mean a
/// root finder that failed its validation).
constexpr double kMarginalScreen = 1e-6;

/// The spectral radius with the marginal flag, by the route of spectral_radius_of: the sweeps'
/// verdicts (region's marginal cells, boundary's stable stretches) go through here.
RadiusEstimate spectral_radius_estimate(const IterationModel& m,
                                        SpectrumMethod method = SpectrumMethod::kAuto);

}  // namespace oilc

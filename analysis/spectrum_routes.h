#pragma once
// The spectrum of an iteration model (analysis/iteration_model.h) by the right route, and the
// policy that picks it: the four-term polynomial, the mismatch polynomial, the matrix-free
// Arnoldi iteration or the dense eigensolver, with the dimensions where auto changes route.
// `oilc eig`, `oilc check` and the sweeps all go through here.
#include <optional>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/spectrum.h"

namespace oilc {

/// The dimension from which `--method auto` takes the matrix-free route where no polynomial
/// route applies (docs/lifted-model.md gives the measurements behind it).
constexpr long kArnoldiMinDimension = 1000;
/// The largest dimension at which `--method auto` falls back to the dense route when a faster
/// route failed (about a minute and a half of dense eigenvalues; beyond it the failure stands
/// and the message points to an explicit --method dense, which the CLI estimates and limits).
constexpr long kAutoDenseFallbackMaxDimension = 2000;

/// kArnoldi: the matrix-free route of analysis/arnoldi.h (the few eigenvalues of largest
/// modulus); auto takes it where no polynomial applies and the dimension is at least
/// kArnoldiMinDimension.
enum class SpectrumMethod { kAuto, kDense, kPolynomial, kArnoldi };
/// auto | dense | poly | arnoldi, as --method and the Python keyword `method` take them, kAuto
/// first, and back (InputError naming `parameter` for other text).
const std::vector<std::string>& spectrum_method_names();
const char* spectrum_method_name(SpectrumMethod method);
SpectrumMethod parse_spectrum_method(const std::string& parameter, const std::string& text);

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

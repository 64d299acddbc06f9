#pragma once
// The true stability region: the gain intervals where rho(A) < 1, and the critical iteration
// duration below which given gains go unstable.
//
// For constant gains every boundary point has an eigenvalue mu = lambda^n on the unit circle,
// so a root lambda = e^{i theta} of the four-term polynomial. Solving p(e^{i theta}) = 0 for the
// gain gives it in closed form,
//   k_l(theta) = (z - E)(k_f - z^n) / ((z - E) - kappa z^n),   kappa = zeta E w_n,  z = e^{i theta},
//   k_f(theta) = z^n + k_l - k_l kappa z^n / (z - E),
// and the crossings are the real values: the zeros of Im k(theta) on [0, pi] ("theta route").
// Otherwise (varying k_f, planar, printed terminal) rho is sampled and bracketed ("scan route").
// Every end is then confirmed by bisection of rho - 1 to the requested tolerance.
#include <functional>
#include <string>
#include <vector>

#include "analysis/frequency.h"
#include "analysis/spectrum_routes.h"

namespace oilc {

/// Bisection of a continuous f with f(a) and f(b) of different signs (f < 0 against f >= 0)
/// down to |b - a| <= tol (or to adjacent doubles where tol is below their spacing); returns
/// the midpoint. It does not check that f is small there: a discontinuity or a non-finite f
/// also changes sign, so callers that report the point as a root check f at it.
double bisect_sign_change(const std::function<double(double)>& f, double a, double b, double tol);

struct GainInterval {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false; /**< extends below the search range */
  bool hi_open = false; /**< extends above the search range */
};

struct StabilityIntervals {
  std::vector<GainInterval> intervals; /**< where rho < 1, ends to `tolerance` */
  std::vector<double> crossings;       /**< gains where an eigenvalue is on the unit circle */
  std::string route;                   /**< "theta" or "scan" */
  double search_lo = 0.0, search_hi = 0.0;
  double tolerance = 1e-9;
};

enum class FreeGain { kLearningGain, kForgettingFactor };

/// `base` with the free gain set to g: k_l on the lateral axis (and the sagittal one when both
/// are equal), or k_f in SS with k_f in DS moved by the same amount (equal gains stay equal).
/// The one place that sets the free gain, for the boundaries and the loci.
IterationModel with_free_gain(const IterationModel& base, FreeGain free, double g);

/// The defaults of `oilc boundary` and of the Python keywords: the free gain's search range,
/// the T_iter range of the critical duration [s], and the accuracy of the ends.
inline constexpr double kDefaultGainSearchRange[2] = {-5.0, 5.0};
inline constexpr double kDefaultCriticalTIterRange[2] = {0.01, 10.0};
inline constexpr double kDefaultBoundaryTolerance = 1e-9;

/// Intervals of the free gain (the other one fixed in `m`) inside [lo, hi].
/// For k_f free the model's k_f in SS and DS move together.
/// `scan_points` 0 picks 4000 samples where rho is cheap (polynomial) and 200 where every
/// sample is a dense eigen-decomposition. `force_scan` takes the scan route even where the theta route
/// applies; `method` is the route of every rho evaluation (auto, or dense for a check that shares nothing
/// with the polynomial).
StabilityIntervals stability_intervals(const IterationModel& m, FreeGain free, double lo, double hi,
                                       double tolerance = kDefaultBoundaryTolerance, int scan_points = 0,
                                       bool force_scan = false,
                                       SpectrumMethod method = SpectrumMethod::kAuto);

/// Whether every certified interval (analysis/frequency.h) lies inside one exact stable interval
/// of `s`, both ends allowed to differ by s.tolerance plus 1e-12 relative (the rounding of
/// either end). The theorem behind the certificate says they must; false means a bug or a
/// numerical failure, never a property of the model.
bool certified_inside_exact(const std::vector<CertifiedInterval>& certified, const StabilityIntervals& s);
/// NumericalError naming the first certified interval outside every exact one.
void require_certified_inside_exact(const std::vector<CertifiedInterval>& certified,
                                    const StabilityIntervals& s);

struct CriticalDuration {
  std::vector<double> crossings; /**< T_iter values where rho = 1, ascending [s] */
  double critical = 0.0;         /**< the largest crossing: stable above it (if stable at hi) [s] */
  bool stable_at_upper_end = false;
  double search_lo = 0.0, search_hi = 0.0;
};

/// T_iter crossings of rho = 1 in [t_lo, t_hi] (log-spaced scan of `samples`, then bisection).
CriticalDuration critical_iteration_duration(const IterationModel& m, double t_lo, double t_hi,
                                             int samples = 600, double tolerance = 1e-9);

}  // namespace oilc

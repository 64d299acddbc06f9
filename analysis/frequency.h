#pragma once
// The repetitive-control view of the learning loop (docs/frequency.md). For constant gains the
// characteristic polynomial of the step map M splits as
//
//   f(lambda) = lambda^n P(lambda) - Q(lambda),   so   f(lambda) = 0  <=>  lambda^n = H(lambda) = Q / P,
//
// with P and Q of low degree: the nominal four-term polynomial (analysis/characteristic_polynomial.h)
// has P = lambda - E - K, Q = (k_f - k_l)(lambda - E); the mismatch polynomial
// (analysis/mismatch_polynomial.h, lambda^n P_m + Q_m) has P = P_m, Q = -Q_m. lambda is the
// eigenvalue of the step map (one waypoint, dt_ILC), so lambda = e^{i theta} is the physical
// frequency f = theta / (2 pi dt_ILC) [Hz] along the walk.
//
// Certificate (Rouche, docs/frequency.md derives it): if |H(e^{i theta})| < 1 for every theta,
// f has n + Z(P) roots in the open unit disk, Z(P) the roots of P there. All eigenvalue roots of
// f are then inside (rho(A) < 1) exactly when P has no more roots outside the closed unit disk
// than f has spurious roots (0 nominal; 1 for the mismatch polynomial, whose factor
// (1 - gamma lambda) adds lambda = 1/gamma > 1): "H stable" below. Sufficient, not necessary.
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/spectrum.h"

namespace oilc {

struct LoopTransfer {
  int n = 1;
  double dt = 0.0;            /**< dt_ILC = T_iter / n [s] */
  std::vector<long double> P; /**< ascending powers */
  std::vector<long double> Q; /**< ascending powers */
  int spurious = 0;           /**< roots of f that are not eigenvalues (all outside the unit circle) */
  std::string source;         /**< "four-term" or "mismatch" */

  /// H(lambda) = Q(lambda) / P(lambda).
  Complex operator()(Complex lambda) const;
  /// f(lambda) = lambda^n P(lambda) - Q(lambda) (for tests: zero at every eigenvalue root).
  Complex characteristic(Complex lambda) const;
};

/// H of the learning loop `m` (lateral axis; a plane without turning and with equal per-axis
/// gains has the same H on both axes). InputError naming the parameter where no polynomial
/// applies (varying k_f, the printed terminal, turning, unequal per-axis gains).
LoopTransfer loop_transfer(const IterationModel& m);

/// The poles of H: the roots of P (companion-matrix eigenvalues).
std::vector<Complex> transfer_poles(const LoopTransfer& h);

struct LoopGainMaximum {
  double gain = 0.0;      /**< max over theta of |H(e^{i theta})| [-] */
  double theta = 0.0;     /**< where, in [0, pi] [rad per waypoint] */
  double frequency = 0.0; /**< the same as theta / (2 pi dt_ILC) [Hz] */
};

/// max_theta |H(e^{i theta})|: a uniform grid of max(4096, 8 deg P) points on [0, pi] (the
/// coefficients are real, so |H| is even in theta) plus the angles of H's poles and zeros and
/// log-spaced angles down to 1e-7 rad (where poles near lambda = 1 make narrow peaks); every
/// local maximum of the samples refined by golden-section search to 1e-13 rad.
LoopGainMaximum max_loop_gain(const LoopTransfer& h);

/// Whether |H(e^{i theta})| < c on the whole unit circle, decided without sampling error by
/// branch and bound over theta intervals [m - d, m + d] of [0, pi]. An interval is proved by
/// either of two bounds, each widened by a bound of the long-double rounding:
///  - T(theta) = |Q|^2 - c^2 |P|^2 = sum_k a_k cos(k theta) (a_k autocorrelations of the
///    coefficients) is below T(m) + d |T'(m)| + d^2 / 2 sum_k k^2 |a_k|, which must be < 0
///    (tight to second order at a maximum of |H|, where T' = 0);
///  - |Q| <= |Q(m)| + d |Q_theta(m)| + d^2 / 2 sum_j j^2 |q_j| and |P| >= |P(m)| - (the same for
///    P), Q and P by Horner, whose ratio must be < c: this one holds where Q and P both nearly
///    vanish and T's coefficients cancel (the mismatch polynomial's common factor 1 - gamma lambda
///    near lambda = 1 at small dt_ILC / b).
/// Unproved intervals are halved until none is left (kBelow), a midpoint has |Q| > c |P| beyond
/// rounding (kAbove), or `max_evaluations` is spent (kUnresolved).
enum class GainTest { kBelow, kAbove, kUnresolved };
GainTest loop_gain_below(const LoopTransfer& h, double c, long max_evaluations = 200000);

/// A bracket of max_theta |H(e^{i theta})|: `lower` the largest sampled value (max_loop_gain);
/// `upper` = lower (1 + tolerance), proved by loop_gain_below (a sample above it found on the way
/// raises lower and the test is repeated). Unresolved (a |H| flat to within the tolerance over
/// long stretches can leave it so): upper is infinite.
struct LoopGainBound {
  double lower = 0.0; /**< max |H| >= lower [-] */
  double upper = 0.0; /**< max |H| < upper [-] */
  bool resolved = false;
};
LoopGainBound loop_gain_bound(const LoopTransfer& h, double tolerance = 1e-6);

struct FrequencyPoint {
  double theta = 0.0;     /**< [rad per waypoint] */
  double frequency = 0.0; /**< theta / (2 pi dt_ILC) [Hz] */
  Complex H;              /**< H(e^{i theta}) (Nyquist) */
  double magnitude = 0.0; /**< |H| [-] */
  double phase = 0.0;     /**< arg H in (-pi, pi] [rad] */
};

struct FrequencyResponse {
  LoopTransfer h;
  std::vector<FrequencyPoint> points; /**< theta = pi j / (points - 1), j = 0..points-1 */
  LoopGainMaximum maximum;
  std::vector<Complex> poles; /**< roots of P */
  int poles_outside = 0;      /**< poles with |p| >= 1 */
  bool h_stable = false;      /**< poles_outside == h.spurious (see the header comment) */
  LoopGainBound bound;        /**< the bracket of maximum.gain, without sampling error */
  bool certified = false;     /**< h_stable and loop_gain_below(h, 1): rho(A) < 1 guaranteed */
};

/// The angles of `oilc frequency --points` (and the Python keyword `points`): the default and
/// the range the command takes.
inline constexpr int kDefaultFrequencyPoints = 512;
inline constexpr int kMaxFrequencyPoints = 1000000;
/// Bode / Nyquist data on `points` (>= 2) angles and the certificate of `m`.
FrequencyResponse frequency_response(const IterationModel& m, int points);

/// Whether the certificate holds for `m` (the same test as frequency_response, no samples kept):
/// H stable and loop_gain_below(h, 1) == kBelow.
bool certificate_holds(const IterationModel& m);

struct CertifiedInterval {
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false; /**< reaches the end of the search range */
};

/// The k_l intervals inside [lo, hi] where the certificate holds (k_f and the rest from `m`):
/// `scan_points` samples, each change of the verdict bisected to `tolerance`, the ends then
/// moved inward by tolerance so that each reported interval is certified throughout to the
/// scan's resolution.
std::vector<CertifiedInterval> certified_learning_gain_intervals(const IterationModel& m, double lo,
                                                                 double hi, double tolerance = 1e-9,
                                                                 int scan_points = 2000);

/// r = zeta E w_n / (1 - E): the weight with which an offset learned now enters the same
/// waypoint's learned DCM one iteration ahead (zeta E w_n, (3.27)), relative to the DCM error
/// decay 1 - E over one interval. It decays like e^{-T_iter / b} and tends to a limit as dt_ILC -> 0.
double same_waypoint_weight_ratio(const IterationModel& m);

/// The upper k_l end of the certified interval in closed form (nominal plant, k_l > k_f):
/// |H(e^{i theta})| is monotone in cos theta, its maximum for k_l > k_f sits at theta = 0, and
/// |H(1)| = 1 gives k_l = (1 + k_f) / (1 + r).
double certified_upper_learning_gain_edge(const IterationModel& m);

/// The closed-form approximation of the exact upper k_l edge (nominal plant,
/// docs/thesis-claims.md). In the continuum limit lambda = e^{s dt_ILC}, H(lambda) ->
/// (k_f - k_l)(s + k_xi) / (s + k_xi (1 - k_l r)) and the eigenvalue mu = lambda^n = e^{s T_iter}.
/// The edge above k_f is a mode with mu = -1 (the offsets alternate from iteration to iteration):
/// s = i omega with omega T_iter = pi + atan(omega / k_xi) - atan(omega / (k_xi (1 - k_l r))) and
/// |H| = 1, i.e. (k_l - k_f)^2 (omega^2 + k_xi^2) = omega^2 + k_xi^2 (1 - k_l r)^2 (a quadratic in
/// k_l). Solved with omega = pi / T_iter, then once more with omega after one correction of the
/// phase equation.
double approximate_upper_learning_gain_edge(const IterationModel& m);

/// The exact lower k_l edge where lambda = 1 is the crossing (k_f > 1): H(1) = 1 gives
/// k_l = (k_f - 1) / (1 - r).
double unit_root_learning_gain_edge(const IterationModel& m);

}  // namespace oilc

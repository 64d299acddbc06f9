#pragma once
// The per-iteration rate of the learning, measured on a walk (docs/validation.md): what the
// spectral radius of the iteration map predicts, read off a robot instead.
//
// With u_i the learned offsets v_l - v_d of the n waypoints of iteration i (one axis), the
// learning is the affine iteration u_{i+1} = A u_i + c, so the differences
//   delta_i = u_{i+1} - u_i = A^i delta_0
// shrink like rho(A)^i once the dominant mode leads, whatever the disturbance c. Their norms
// d_i = |delta_i| give ratios d_{i+1} / d_i that settle at rho. Two things end that in a real run:
// non-repetitive behaviour (contact events, noise) sets a floor below which the ratios scatter,
// and a cluster of eigenvalues near the dominant one makes the ratios settle only slowly.
//
// The estimator: delta_0 is left out (iteration 0 starts from rest, another initial condition).
// Whether the last half of the run (at least five differences) is still a decay or already the
// floor is told by the shapes, not the sizes: a decaying mode repeats its shape, delta_{i+1} =
// lambda delta_i, so consecutive differences are parallel (|cos| near 1, for a real lambda, which
// the learning's dominant cluster is, near k_f - k_l), while the differences of a non-repetitive
// floor are unrelated from iteration to iteration. A decay also shrinks (or grows) by about the
// same factor at every step, where a floor of one shape (a non-repetitive event at the same
// waypoints, such as a humanoid's contact timing) changes size irregularly. If the median |cos| of
// the tail is at least kParallel and its ratios d_{i+1} / d_i agree within kDecaySpread, the tail is
// a decay and there is no floor; otherwise the floor is the largest d_i of the tail. The measured
// rate is the geometric mean of the last kRateRatios ratios before the d_i first fall to
// kAboveFloor times the floor (fewer ratios, down to one, if fewer are there; none: not resolved,
// and only the upper bound d_1 / d_0 is known). `settled` says whether those ratios (at least two)
// agree within 10 %: if not, the run is too short for the long-run rate, and the rate is a lower bound for a
// slowing decay.
// A rate r needs about ln(20) / ln(1 / r) + 3 iterations before the floor of a walk whose
// non-repetitive part is 1 % of the first difference (r = 0.3: 6; r = 0.6: 9; r = 0.9: 32).
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "model/simulator.h"

namespace oilc {

/// The median |cos| between consecutive differences of the tail above which it is a decay (no
/// floor) [-].
inline constexpr double kParallel = 0.9;
/// The largest max / min of the tail's ratios d_{i+1} / d_i for which it is a decay [-].
inline constexpr double kDecaySpread = 1.25;
/// The ratios used end before the d_i fall to this many floors: a floor orthogonal to the decay
/// moves a difference by at most (1 / kAboveFloor)^2 / 2 = 2 %.
inline constexpr double kAboveFloor = 5.0;
/// Ratios averaged for the rate.
inline constexpr int kRateRatios = 3;

/// The rate of one axis.
struct AxisRate {
  std::vector<double> norms;  /**< d_i = |delta_i|, i = 0 .. K - 2, over the n waypoints [m] */
  double floor = 0.0;         /**< the non-repetitive floor, its largest d_i (0: a clean tail) [m] */
  int first = 0, last = -1;   /**< the rate uses the ratios d_{i+1} / d_i for first <= i < last */
  std::optional<double> rate; /**< per iteration [-]; empty when not resolved */
  bool settled = false;       /**< the ratios used agree within 10 % */
  double upper_bound = 0.0;   /**< d_1 / d_0 (when not resolved) [-] */
};

struct MeasuredRate {
  AxisRate sagittal, lateral; /**< in the frame of each iteration */
  /// The larger resolved axis rate (what the spectral radius of the planar map predicts); empty
  /// when neither axis is resolved.
  std::optional<double> rate;
  int iterations = 0; /**< K, iterations with learned offsets in the run */
};

/// Measures the rate on a run recorded with SimulationOptions::record_waypoints. InputError
/// naming `--iterations` when the run has fewer than 4 iterations of waypoints.
MeasuredRate measure_learning_rate(const SimulationResult& run);

/// The same on given delta_i of one axis (the estimator itself).
AxisRate axis_rate(const std::vector<Eigen::VectorXd>& differences);

}  // namespace oilc

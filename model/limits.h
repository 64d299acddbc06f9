#pragma once
// The toolkit's size and range limits, each named once. They are not the thesis's numbers
// (those are in model/defaults.h) but the toolkit's choices of what each layer accepts; the
// range checks (model/errors.h) name the parameter and quote the limit in their messages.

namespace oilc::limits {

// Largest waypoint count n = T_iter / dt_ILC, by what has to hold the n waypoints.
/// The analysis (lifted model, polynomial routes, sweeps): O(n) memory without a dense matrix;
/// the dense route has its own, memory-based limit (require_dense_route_fits).
inline constexpr long kMaxAnalysisWaypoints = 100000000;
/// The online learner: it stores the n + 1 waypoints of its list and their history.
inline constexpr long kMaxLearnerWaypoints = 10000000;
/// Identification by simulation: every waypoint is a simulated row of the identified matrix.
inline constexpr long kMaxIdentifiedWaypoints = 100000;
/// Control ticks per waypoint (dt_ILC / dt_s) in the learner.
inline constexpr long kMaxTicksPerWaypoint = 100000000;
/// Half-width w of the learner's Q-filter (learning.q_filter, --q-filter): 2w + 1 taps; it must
/// also stay below n (the filter reads the list ahead up to u[k+w]).
inline constexpr long kMaxQFilter = 1000;
/// Walking iterations of one step plan (walking.iterations).
inline constexpr long kMaxWalkIterations = 100000;

/// Largest |Delta V| component of a pre-learned list read from a database [m]: a walk learns VRP
/// offsets of centimetres; beyond this a file is not a walk's (and its RMS may overflow).
inline constexpr double kMaxPrelearnOffset = 10.0;

// Largest |gain| accepted, by layer: what a user may configure is narrow; what the simulator
// and the analysis accept from code is wider, so that maps and searches may go past the
// configured ranges.
/// Configuration and gains files: learning.kf_ss, learning.kf_ds, learning.kf_ss, learning.kf_ds.
inline constexpr double kConfiguredForgettingFactor = 2.0;
/// Configuration and gains files: learning.kl_sagittal, learning.kl_lateral, learning.kl_*.
inline constexpr double kConfiguredLearningGain = 5.0;
/// The simulator's own check of every gain.
inline constexpr double kSimulatorGain = 10.0;
/// The analysis routes' check of every gain (beyond it the matrices lose all precision).
inline constexpr double kAnalysisGain = 1e6;

}  // namespace oilc::limits

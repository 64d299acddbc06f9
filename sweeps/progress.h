#pragma once
// Progress lines for long runs, and what long work will cost before it starts.
#include <chrono>
#include <ostream>
#include <string>

#include "analysis/iteration_model.h"
#include "model/errors.h"

namespace oilc {

/// Progress lines on a stream (stderr) for long runs: silent for the first `quiet_seconds`,
/// then one line every `interval_seconds` with the fraction done, elapsed time and ETA. The
/// environment variable OILC_PROGRESS_AFTER (seconds, >= 0) replaces `quiet_seconds`: 0 shows
/// progress from the start (batch logs, tests).
class Progress {
 public:
  Progress(std::ostream& out, std::string label, long total, bool enabled, double quiet_seconds = 3.0,
           double interval_seconds = 2.0);
  void set_done(long done);
  /// Prints a closing line if any progress line was printed.
  void finish();

 private:
  std::ostream& out_;
  std::string label_;
  long total_;
  bool enabled_;
  double quiet_, interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

// ---- What long work will cost, before it starts.
//
// From a model of the arithmetic, not from timing: the floating-point operations of the route
// a command takes (dense: Hessenberg reduction and Francis QR, about 10 d^3 for the
// eigenvalues of a d x d matrix, Golub & Van Loan; a singular value decomposition about 4 d^3;
// a product 2 d^3; the polynomial routes about kPolynomialFlopsPerWaypoint per waypoint), at an
// assumed rate of kAssumedFlopRate, the memory held and the bytes written. docs/configuration.md
// ("Long work") states the limits and how `--force` overrides them.

inline constexpr double kArnoldiProducts = 600.0; /**< operator products of the two Arnoldi runs */
inline constexpr double kArnoldiSubspace = 40.0;  /**< Krylov vectors held */
inline constexpr double kAssumedFlopRate = 1e9;   /**< flop/s, one core, conservative */
/// Root finding and validation per waypoint; `oilc eig --waypoints 1000000 --no-norms` took 0.93 s
/// on the 2-core machine this was written on (about 1e3 at the assumed rate).
inline constexpr double kPolynomialFlopsPerWaypoint = 1e3;

/// Work refused for its estimated cost: not a malformed value but a resource limit, of the same
/// family as a matrix too large for the dense route (exit status 2, `--force` overrides it).
class WorkLimitError : public ResourceLimitError {
 public:
  using ResourceLimitError::ResourceLimitError;
};

/// Estimates above this many seconds are printed before the work starts.
inline constexpr double kEstimateShownAbove = 10.0;

struct WorkEstimate {
  double flops = 0.0;
  double memory_bytes = 0.0; /**< held at once */
  double output_bytes = 0.0; /**< written */
  std::string route;         /**< what was counted, e.g. "dense 241 x 241" */
  double seconds() const { return flops / kAssumedFlopRate; }
};

/// The cost of one spectrum of `m` by `method` (with ||A||_2 and up to `max_power` powers for
/// the transient peak when `norms`).
WorkEstimate spectrum_cost(const IterationModel& m, SpectrumMethod method = SpectrumMethod::kAuto,
                           bool norms = false, int max_power = 400);

/// `count` times `each` (memory: one at a time unless `memory_adds`).
WorkEstimate repeated(const WorkEstimate& each, double count, bool memory_adds = false);

struct WorkLimits {
  double seconds = 120.0;
  double memory_bytes = 4.0 * 1024 * 1024 * 1024; /**< or half the machine's memory if less */
  double output_bytes = 2.0 * 1024 * 1024 * 1024;
};
/// The default limits; the environment variables OILC_LIMIT_SECONDS, OILC_LIMIT_MEMORY_BYTES and
/// OILC_LIMIT_OUTPUT_BYTES replace them (positive numbers; for tests and batch machines).
WorkLimits work_limits();

/// Before long work: refuses it (WorkLimitError naming `parameter`, the estimate and the limit it
/// exceeds, and that --force overrides) unless `force`; prints the estimate on `log` when it
/// is above kEstimateShownAbove, so that the user knows what to expect.
void require_feasible(const WorkEstimate& e, const std::string& parameter, bool force, std::ostream& log,
                      const std::string& label, const WorkLimits& limits = work_limits());

}  // namespace oilc

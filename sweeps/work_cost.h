#pragma once
// What long work will cost, before it starts, and the limits that refuse it.
#include <algorithm>
#include <ostream>
#include <string>

#include "analysis/gain_tuning.h"
#include "analysis/noise.h"
#include "analysis/pareto.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/simulator.h"
#include "sweeps/locus.h"
#include "sweeps/region.h"
#include "sweeps/sweep.h"

namespace oilc {

// From a model of the arithmetic, not from timing: the floating-point operations of the route
// a command takes (dense: Hessenberg reduction and Francis QR, about 10 d^3 for the
// eigenvalues of a d x d matrix, Golub & Van Loan; a singular value decomposition about 4 d^3;
// a product 2 d^3; the polynomial routes about kPolynomialFlopsPerWaypoint per waypoint), at an
// assumed rate of kAssumedFlopRate, the memory held and the bytes written. docs/configuration.md
// ("Long work") states the limits and how `--force` overrides them.

inline constexpr double kArnoldiProducts = 600.0; /**< operator products of the two Arnoldi runs */
inline constexpr double kArnoldiSubspace = 40.0;  /**< Krylov vectors held */
inline constexpr double kAssumedFlopRate = 1e9;   /**< flop/s, one core, conservative */
/// The rate of Eigen's dense routines (real Schur form, singular values, products) on one core:
/// `oilc eig --method dense --no-norms --t-iter 2.4 --kf 1 --kf-ds 0.5 --kl 0.5` took 1.85 s at
/// n = 1000 (10 d^3 = 1.0e10 flops: 5.4e9 flop/s) and 0.24 s at n = 480 on the quiet 2-core
/// machine this was written on; at load 2 (a CI run beside it) n = 480 took 0.29 s of CPU and 0.45 s.
/// `oilc bench` prints estimate / measured. Counted at 2.5e9, a margin for a loaded machine: the
/// dense estimates of spectrum_cost are its flops at this rate.
inline constexpr double kDenseFlopRate = 2.5e9;
/// ||A||_2 (one SVD) and each power of the transient-peak search (a product and an SVD) of a
/// built d x d matrix, in d^3 flops at kDenseFlopRate: `oilc check --force` of
/// examples/toro_gains.yaml with dt_ilc 0.005, measured mode and --actuation-lag 0.015 (two axes,
/// d = 966) took 2.06 s at --max-power 1 and 21.3 s at 41 on the quiet 2-core machine this was
/// written on, 0.85 s of it the eigenvalues: 0.48 s per power (1.33 d^3) and about 0.7 s for
/// ||A||_2 (2 d^3). Counted at 2 and 1.5.
inline constexpr double kNormFlopsPerCubedDimension = 2.0;
inline constexpr double kPowerFlopsPerCubedDimension = 1.5;
/// Root finding and validation per waypoint; `oilc eig --waypoints 1000000 --no-norms` took 0.93 s
/// on the 2-core machine this was written on (about 1e3 at the assumed rate).
inline constexpr double kPolynomialFlopsPerWaypoint = 1e3;

/// A spectral radius alone by the radius-only route of the four-term polynomial (a few roots and
/// their count), about constant in n: `oilc bench --quick` measured 2.2 us at n = 240 and 2.7 us
/// at n = 10^6 on the shared 2-core machine this was written on (load 3.6), and the cells of a
/// 201 x 201 map without its exact rows 1.6 us each on the quiet machine (its "cost estimates"
/// section); counted at 4 us (the exact rows are counted apart, kExactRowFlopsPerSquaredWaypoint).
inline constexpr double kRadiusOnlyFourTermFlops = 4e3;
/// A region's exact rows (sweeps/region.h: the stable k_l intervals at each k_f by the theta
/// route), per row and per waypoint squared: `oilc region --quiet --waypoints N --kf 0:1.5:0.0075
/// --kl -1:2.5:0.0175` took 0.38, 1.41, 5.76 and 25.5 s of CPU for its 201 rows at N = 120, 240,
/// 480 and 960 on the quiet 2-core machine this was written on (1.2e-7 N^2 s per row; counted at
/// twice that, a margin for a loaded machine).
inline constexpr double kExactRowFlopsPerSquaredWaypoint = 250.0;
/// The same of the mismatch polynomial, its plant polynomials apart: 53 us at n = 240, sampled at
/// 1 ms (`oilc bench --quick`, "root finding alone"); the default grid of `oilc region --robust
/// examples/toro_gains_uncertain.yaml` (53001 cells of 27 plants) took 103 s of CPU at load 3.8,
/// 72 us per radius with its fallbacks to all roots (k_l = 0, where H = -Q / P is constant, and
/// k_f = k_l: about 5 % of the radii of a coarse grid, fewer of a fine one, 2 ms each).
inline constexpr double kRadiusOnlyMismatchFlops = 8e4;
/// The plant polynomials of a mismatch polynomial, per (plant states + 1)^3 (the eigenvalues of
/// four blocks in extended precision): the bench's end-to-end time less its root finding, 77 us
/// at 5-8 states.
inline constexpr double kPlantPolynomialFlops = 250.0;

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
  double workers = 1.0; /**< threads the work is shared over (its parallel loops), see parallel_workers */
  /// The time it takes on `workers` threads (the limits are on this, the time a user waits).
  double seconds() const { return cpu_seconds() / std::max(workers, 1.0); }
  double cpu_seconds() const { return flops / kAssumedFlopRate; }
};

/// The threads a parallel loop gets now (all cores, or what --threads allowed, never more than
/// the task arena has), at most `threads` when that is positive (a command's own --threads, set
/// only after its estimate): the work of a robust search, a region, a sweep or a Pareto front is
/// shared over them.
double parallel_workers(int threads = 0);

/// The cost of one spectrum of `m` by `method` (with ||A||_2 and up to `max_power` powers for
/// the transient peak when `norms`).
WorkEstimate spectrum_cost(const IterationModel& m, SpectrumMethod method = SpectrumMethod::kAuto,
                           bool norms = false, int max_power = kDefaultMaxPower);

/// The cost of one spectral radius of `m` alone (spectral_radius_of): the radius-only route where
/// a polynomial applies (with the plant's polynomials unless `plant_known`: a map over gains meets
/// the same plants again), else the spectrum's.
WorkEstimate radius_cost(const IterationModel& m, SpectrumMethod method = SpectrumMethod::kAuto,
                         bool plant_known = false);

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

/// Before one spectrum of `m`: refuses it by `parameter` when its estimate is over the limits,
/// unless `force`; by --max-power, with a hint to --no-norms, when the eigenvalues alone would
/// fit (the caller's command has both options). With `norms` the transient-peak search counts the powers it
/// will take from rho (the search stops once the powers fell by 1e-6: ln 1e-6 / ln rho + 10, at most
/// `max_power`): the worst case of max_power powers would refuse most large matrices whose powers decay in a
/// few steps.
/// rho is computed for this only when the worst case is over the limits and the eigenvalues take
/// under a tenth of the time limit. `hint` (e.g. a faster route) is appended to a refusal.
void require_spectrum_feasible(const IterationModel& m, SpectrumMethod method, bool norms, int max_power,
                               const std::string& parameter, bool force, const std::string& label,
                               const std::string& hint = "");

// ---- The cost models of the commands' long work.

/// A sweep shard: at most a spectrum at the grid's largest n (with the norms when asked) per
/// configuration, and a row of about 200 bytes, or about 250 bytes per eigenvalue with
/// eigenvalues. The configurations are shared over parallel_workers() threads.
WorkEstimate sweep_cost(const SweepSpec& s);

/// A spectral radius per (k_f, k_l) cell (radius_cost; with a box over its quick grid, each plant's
/// polynomials once), held as 8 bytes and written as a CSV row of about 80 bytes when `output`.
/// A sharded spec: the cells of its shard, and no exact rows (the merge computes those).
WorkEstimate region_cost(const RegionSpec& s, bool output);

/// Each step: a spectrum at the step's value and the assignment of its eigenvalues to the
/// branches (about 10 b^2 for b branches); the branches are held in memory (16 bytes per
/// eigenvalue and step) and, when `output`, written as CSV rows of about 90 bytes each.
WorkEstimate locus_cost(const LocusSpec& s, bool output);

/// While a locus runs (LocusSpec::on_work): its estimate counts one spectrum per step, but an
/// ambiguous assignment halves a step up to max_refinement times. Refuses the locus
/// (WorkLimitError naming `--steps`, unless `force`) once the spectra so far, projected over the
/// remaining steps at the rate of the steps done, exceed the time limit (and the work done is
/// over a tenth of it).
void require_locus_feasible(const LocusSpec& s, long spectra, int steps_done, bool force,
                            const WorkLimits& limits = work_limits());

/// Every objective evaluation computes rho at each T_iter (over the quick grid of the box when
/// there is one, its lines along the mass error in parallel); the search makes up to
/// evaluation_budget(max_evaluations) of them, plus one check of the start point and the final
/// full evaluation. The Pareto front (`pareto` given) evaluates every grid
/// point fully: rho (the full search of the box), the noise and the transient metrics at each
/// T_iter; each refinement round is counted as the grid once more (it evaluates the neighbours
/// of the front, at most the grid's size in one gain).
WorkEstimate tuning_cost(const TuningSpec& s, const ParetoSpec* pareto = nullptr);

/// A robust analysis (analysis/robustness.h): a spectral radius at every grid point of the box
/// (o.grid values per continuous range of positive width times the delay values), the
/// refinement's evaluations, the sensitivities and the margin scale's quick searches (one quick
/// grid per bisection step, log2(cap / tolerance) steps); each point costs spectrum_cost of the
/// model with that point's delay (the delay sets the size of the matrix), summed over the delays.
WorkEstimate robust_cost(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o);

/// oilc noise (analysis/noise.h) on its d-dimensional lifted loop: one pass through the n step
/// maps builds A and the noise inputs (about 2 (P + 2) d (2 d) per step, P the plant states);
/// the dense route (auto up to d = 1200) then takes the eigenvalues (10 d^3) and Smith's doubling
/// (6 d^3 per doubling, as many as 2^j reaches the iterations below), the iterative route per
/// learning iteration n congruences of about (4 (P + 1) + 30) d^2 (the 30 for the copies and
/// transposes of the d x d covariance: n = 1200 took 199 s on the loaded 2-core machine, this gives
/// 4.1 min); the learning iterations are
/// ln(tolerance) / (2 ln rho) + 2 (at most max_iterations), rho by the polynomial route where it
/// is cheap, else the worst case; and the mean's LU (2/3 d^3) under a push.
WorkEstimate noise_cost(const IterationModel& m, const NoiseOptions& o);

/// oilc fixed-point: the lifted route builds the d-dimensional affine map (n step propagations
/// of about 2 d^2) and solves (I - A) s = c by full-pivot LU (about 2 d^3 with its pivot
/// searches); the closed form and the sparse route are O(n); with `simulate` the standing walk
/// of up to 4000 iterations (as many as rho^k needs to fall to 1e-12, as compare_fixed_points
/// runs it) at `max_sim_dt`, each control step kFlopsPerSimulationStep.
WorkEstimate fixed_point_cost(const IterationModel& m, bool simulate, double max_sim_dt);

/// Each control step of sim.dt costs about kFlopsPerSimulationStep; a recorded sample is held
/// as about 250 bytes and written as a CSV row of about 310.
WorkEstimate simulation_cost(const SimulationConfig& c, const SimulationOptions& opt,
                             PlantKind plant = PlantKind::kPointMass);
/// 0.15 s for the 240 000 steps of `oilc simulate --set walking.iterations=100` on the machine
/// this was written on.
inline constexpr double kFlopsPerSimulationStep = 1e3;
/// The humanoid (Atlas): its whole-body controller and DART's step per control sample. Measured
/// 0.5 ms per sample on an unloaded core of the 2-core machine this was written on and up to 0.9 ms
/// on a loaded one (`oilc bench`, docs/benchmarks.md); the estimate takes 0.6 ms.
inline constexpr double kFlopsPerHumanoidStep = 6e5;

}  // namespace oilc

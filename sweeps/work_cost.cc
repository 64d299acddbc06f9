#include "sweeps/work_cost.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include "analysis/learning_axes.h"
#include "analysis/spectrum_routes.h"
#include "model/parameters.h"
#include "sweeps/grid.h"

namespace oilc {
namespace {

std::string human_seconds(double s) {
  std::ostringstream os;
  os.precision(2);
  if (s < 120)
    os << s << " s";
  else if (s < 7200)
    os << s / 60 << " min";
  else if (s < 48 * 3600)
    os << s / 3600 << " h";
  else
    os << s / 86400 << " days";
  return os.str();
}

std::string human_bytes(double b) {
  std::ostringstream os;
  os.precision(3);
  if (b < 1024.0 * 1024)
    os << b / 1024 << " KiB";
  else if (b < 1024.0 * 1024 * 1024)
    os << b / (1024.0 * 1024) << " MiB";
  else
    os << b / (1024.0 * 1024 * 1024) << " GiB";
  return os.str();
}

// " on 2 threads (3.3 min on one)" for work shared over threads, else nothing.
std::string on_threads(const WorkEstimate& e) {
  if (e.workers <= 1.0) return "";
  return " on " + std::to_string(static_cast<long>(e.workers)) + " threads (" +
         human_seconds(e.cpu_seconds()) + " on one)";
}

double env_limit(const char* name, double fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  const double v = parse_real(name, text);  // finite, or refused by name
  if (!(v > 0.0)) throw InputError(name, std::string("must be a positive number, got '") + text + "'");
  return v;
}

}  // namespace

// The route is spectrum_route(), the choice of analyse_spectrum (analysis/spectrum_routes.cc): the dense
// route for SS/DS-varying k_f, the printed terminal, and a turning plane with per-axis gains or a plant that
// is not the model; a polynomial route otherwise. A wrong guess only makes the estimate wrong, never a
// result.
WorkEstimate spectrum_cost(const IterationModel& m, SpectrumMethod method, bool norms, int max_power) {
  WorkEstimate e;
  const double n = static_cast<double>(std::max(m.n, 1));
  const double d = static_cast<double>(iteration_matrix_dimension(m));
  const SpectrumRoute path = spectrum_route(m, method);
  // Two decoupled axes (a plane without turning) are two matrices of half the dimension.
  const bool two_axes = m.needs_plane() && m.turn_angle == 0.0;
  const double block = two_axes ? d / 2.0 : d;
  const double blocks = two_axes ? 2.0 : 1.0;
  std::ostringstream route;
  if (path == SpectrumRoute::kDense) {
    e.flops = blocks * 10.0 * block * block * block * (kAssumedFlopRate / kDenseFlopRate);
    e.memory_bytes = dense_route_memory_bytes(static_cast<long>(block));
    route << "dense " << static_cast<long>(block) << " x " << static_cast<long>(block)
          << (two_axes ? ", two axes" : "");
  } else if (path == SpectrumRoute::kArnoldi) {
    // Two runs (analysis/arnoldi.h) of a few hundred operator products each; a product
    // propagates every coordinate through n step maps of (states per waypoint)^2 work.
    const double per_waypoint = d / n;
    e.flops = kArnoldiProducts * 2.0 * d * per_waypoint * per_waypoint;
    e.memory_bytes = 8.0 * d * kArnoldiSubspace;
    route << "matrix-free Arnoldi, dimension " << static_cast<long>(d);
  } else {
    e.flops = blocks * kPolynomialFlopsPerWaypoint * n;
    e.memory_bytes = 64.0 * n * blocks;
    route << "polynomial, n = " << m.n;
  }
  if (norms && path != SpectrumRoute::kArnoldi) {  // the matrix is built (not by Arnoldi): ||A||_2 and up to
                                                   // max_power products and SVDs
    e.flops += d * d * d *
               (kNormFlopsPerCubedDimension + kPowerFlopsPerCubedDimension * std::max(max_power, 0)) *
               (kAssumedFlopRate / kDenseFlopRate);
    e.memory_bytes = std::max(e.memory_bytes, 4.0 * 8.0 * d * d);
    route << " + ||A||_2 and up to " << max_power << " powers of the " << static_cast<long>(d) << " x "
          << static_cast<long>(d) << " matrix";
  }
  e.route = route.str();
  return e;
}

WorkEstimate radius_cost(const IterationModel& m, SpectrumMethod method, bool plant_known) {
  const SpectrumRoute path = spectrum_route(m, method);
  if (path != SpectrumRoute::kFourTerm && path != SpectrumRoute::kMismatch)
    return spectrum_cost(m, method, false);
  const double axes = m.needs_plane() ? 2.0 : 1.0;
  WorkEstimate e;
  std::ostringstream route;
  if (path == SpectrumRoute::kFourTerm) {
    e.flops = axes * kRadiusOnlyFourTermFlops;
    route << "radius only, four-term polynomial";
  } else {
    const double states = static_cast<double>(iteration_matrix_dimension(m)) / axes - m.n;
    e.flops = axes * kRadiusOnlyMismatchFlops +
              (plant_known ? 0.0 : kPlantPolynomialFlops * std::pow(states + 1.0, 3.0));
    route << "radius only, mismatch polynomial of " << states << " plant states";
  }
  e.memory_bytes = 4096.0 * axes;
  e.route = route.str();
  return e;
}

double parallel_workers(int threads) {
  // The limit in force (oneTBB returns a --threads above the machine's as it was asked) and what
  // the arena has; a command's own --threads when it installs it only after the estimate.
  size_t workers =
      std::min<size_t>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism),
                       static_cast<size_t>(std::max(1, tbb::this_task_arena::max_concurrency())));
  if (threads > 0) workers = std::min(workers, static_cast<size_t>(threads));
  return static_cast<double>(std::max<size_t>(1, workers));
}

WorkEstimate repeated(const WorkEstimate& each, double count, bool memory_adds) {
  WorkEstimate e = each;
  e.flops *= count;
  e.output_bytes *= count;
  if (memory_adds) e.memory_bytes *= count;
  std::ostringstream os;
  os.precision(6);
  os << count << " x (" << each.route << ")";
  e.route = os.str();
  return e;
}

WorkLimits work_limits() {
  WorkLimits l;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0)
    l.memory_bytes = std::min(l.memory_bytes, 0.5 * static_cast<double>(pages) * page);
  l.seconds = env_limit("OILC_LIMIT_SECONDS", l.seconds);
  l.memory_bytes = env_limit("OILC_LIMIT_MEMORY_BYTES", l.memory_bytes);
  l.output_bytes = env_limit("OILC_LIMIT_OUTPUT_BYTES", l.output_bytes);
  return l;
}

void require_feasible(const WorkEstimate& e, const std::string& parameter, bool force, std::ostream& log,
                      const std::string& label, const WorkLimits& limits) {
  std::string over;
  if (e.seconds() > limits.seconds) {
    over = "about " + human_seconds(e.seconds()) + " of arithmetic" + on_threads(e) +
           ", more than the limit of " + human_seconds(limits.seconds);
  } else if (e.memory_bytes > limits.memory_bytes) {
    over = "about " + human_bytes(e.memory_bytes) + " of memory, more than the limit of " +
           human_bytes(limits.memory_bytes);
  } else if (e.output_bytes > limits.output_bytes) {
    over = "about " + human_bytes(e.output_bytes) + " of output, more than the limit of " +
           human_bytes(limits.output_bytes);
  }
  if (!over.empty() && !force) {
    throw WorkLimitError(parameter,
                         "this needs " + over + " (estimated from " + e.route + "); --force runs it anyway");
  }
  if (!over.empty() || e.seconds() > kEstimateShownAbove) {
    log << label << ": estimated " << human_seconds(e.seconds()) << on_threads(e) << ", "
        << human_bytes(e.memory_bytes) << " of memory"
        << (e.output_bytes > 0 ? ", " + human_bytes(e.output_bytes) + " of output" : std::string()) << " ("
        << e.route << ")" << (over.empty() ? "" : "; over the limit, run because of --force") << "\n"
        << std::flush;
  }
}

void require_spectrum_feasible(const IterationModel& m, SpectrumMethod method, bool norms, int max_power,
                               const std::string& parameter, bool force, const std::string& label,
                               const std::string& hint) {
  validate(m);
  const WorkLimits limits = work_limits();
  const WorkEstimate values = spectrum_cost(m, method, false);
  std::ostream quiet(nullptr);  // the intermediate check below prints nothing
  // Where the eigenvalues alone fit, a refusal with the norms is the norms' and the powers': the
  // option named is --max-power when one power would fit too (fewer powers then help), else the
  // caller's parameter, and the hint says which of them --no-norms skips.
  const auto fits = [&](const WorkEstimate& e) {
    return e.seconds() <= limits.seconds && e.memory_bytes <= limits.memory_bytes;
  };
  const bool eigenvalues_fit = fits(values);
  const bool one_power_fits = norms && fits(spectrum_cost(m, method, true, std::min(max_power, 1)));
  const std::string named = norms && eigenvalues_fit && one_power_fits ? "--max-power" : parameter;
  const auto refuse_with_hint = [&](const WorkEstimate& e, int powers, std::ostream& log = std::cerr) {
    try {
      require_feasible(e, named, force, log, label, limits);
    } catch (const WorkLimitError& err) {
      std::string hints;
      if (norms && eigenvalues_fit) {
        hints = one_power_fits
                    ? "the eigenvalues alone fit; the cost is the transient search of " +
                          std::to_string(powers) + " powers: --max-power lowers it, --no-norms skips it"
                    : "the eigenvalues alone fit; ||A||_2 and the powers do not: --no-norms skips them";
      }
      if (!hint.empty()) hints += (hints.empty() ? "" : "; ") + hint;
      if (hints.empty()) throw;
      throw WorkLimitError(named, std::string(err.what()).substr(named.size() + 2) + " (" + hints + ")");
    }
  };
  if (!norms) return refuse_with_hint(values, 0);
  const WorkEstimate worst = spectrum_cost(m, method, true, max_power);
  if (fits(worst))
    return refuse_with_hint(values, 0);  // within the limits even at max_power: say what is certain
  if (force) return refuse_with_hint(worst, max_power);
  // rho for the estimate costs the eigenvalues once more: only when that is cheap.
  if (values.seconds() > 0.1 * limits.seconds) return refuse_with_hint(worst, max_power);
  refuse_with_hint(values, 0, quiet);
  const double rho = spectral_radius_of(m, method);
  int powers = max_power;
  if (rho < 1.0 && rho > 0.0) {
    powers = static_cast<int>(std::min<double>(max_power, std::ceil(std::log(1e-6) / std::log(rho)) + 10.0));
  } else if (rho == 0.0) {
    powers = std::min(max_power, 10);
  }
  refuse_with_hint(spectrum_cost(m, method, true, powers), powers);
}

WorkEstimate sweep_cost(const SweepSpec& s) {
  const Grid grid = sweep_grid(s);
  IterationModel m = s.base;
  const auto& n = grid.axes().front().values;
  m.n = static_cast<int>(*std::max_element(n.begin(), n.end()));
  const ShardRange range = shard_range(grid.size(), s.shard_index, s.shard_count);
  const double configurations = static_cast<double>(range.end - range.begin);
  // Rows without eigenvalues or norms need the spectral radius alone.
  const WorkEstimate each =
      s.eigenvalues || s.norms ? spectrum_cost(m, s.method, s.norms, s.max_power) : radius_cost(m, s.method);
  WorkEstimate e = repeated(each, configurations);
  e.output_bytes = configurations * (s.eigenvalues ? 250.0 * iteration_matrix_dimension(m) : 200.0);
  e.workers = parallel_workers(s.threads);  // the configurations (sweeps/sweep.cc)
  return e;
}

namespace {

// The plants of a search over a box: per range of positive width quick_grid (quick) or grid points,
// times the delay values searched_delays tries.
double box_grid_points(const UncertaintyBox& b, const RobustOptions& r, bool quick) {
  double count = static_cast<double>(searched_delays(b, r, quick).size());
  for (const auto& range : {b.mass_error, b.height_error, b.actuation_lag})
    count *= range.second > range.first ? (quick ? r.quick_grid : r.grid) : 1;
  return count;
}

// The plant of the box's upper corner in `m` (its route and size stand for the box's).
IterationModel box_corner(IterationModel m, const UncertaintyBox& b) {
  m.plant.mass_error = b.mass_error.second;
  m.plant.height_error = b.height_error.second;
  m.plant.actuation_lag = b.actuation_lag.second;
  if (m.plant.sample_time == 0.0 && m.plant.actuation_lag < kShortestContinuousLag)
    m.plant.actuation_lag = 0.0;
  if (m.plant.sample_time > 0.0) m.plant.delay_samples = b.delay_samples.second;
  return m;
}

}  // namespace

WorkEstimate region_cost(const RegionSpec& s, bool output) {
  const ParameterValues kf = parse_values("--kf", s.kf), kl = parse_values("--kl", s.kl);
  const double rows = static_cast<double>(kf.values.size());
  const long all_cells = static_cast<long>(kf.values.size() * kl.values.size());
  const ShardRange shard = shard_range(all_cells, s.shard_index, s.shard_count);
  const double cells = static_cast<double>(shard.end - shard.begin);  // of this shard
  WorkEstimate e;
  if (s.box) {
    // Each plant's polynomials once (the cells meet the same plants), a radius per cell and plant.
    const IterationModel corner = box_corner(s.base, *s.box);
    const double plants = box_grid_points(*s.box, s.robust, true);
    e = repeated(radius_cost(corner, SpectrumMethod::kAuto, true), cells * plants);
    const WorkEstimate first = radius_cost(corner);
    e.flops += plants * (first.flops - radius_cost(corner, SpectrumMethod::kAuto, true).flops);
  } else {
    e = repeated(radius_cost(s.base), cells);
    // The exact rows, where compute_region computes them (the merge, for a sharded map).
    if (!s.sharded && region_has_exact_rows(s, kl)) {
      const double n = static_cast<double>(std::max(s.base.n, 1));
      e.flops += rows * kExactRowFlopsPerSquaredWaypoint * n * n;
      e.route += " and " + std::to_string(static_cast<long>(rows)) +
                 " exact rows (theta route, n = " + std::to_string(s.base.n) + ")";
    }
  }
  e.memory_bytes += 8.0 * cells;
  e.output_bytes = output ? 80.0 * cells : 0.0;
  e.workers = parallel_workers(s.threads);  // the cells (sweeps/region.cc)
  return e;
}

WorkEstimate locus_cost(const LocusSpec& s, bool output) {
  const WorkEstimate each = spectrum_cost(s.base, s.method);
  const double branches = static_cast<double>(iteration_matrix_dimension(s.base));
  const double steps = std::max(s.steps, 0);
  WorkEstimate e;
  // A coarse locus also computes rho at the values of its crossing scan (sweeps/locus.h).
  const double scan = std::max(0.0, static_cast<double>(kLocusCrossingScan) - steps);
  e.flops = steps * (each.flops + 10.0 * branches * branches) + scan * each.flops;
  e.memory_bytes = each.memory_bytes + steps * branches * 16.0;
  e.output_bytes = output ? steps * branches * 90.0 : 0.0;
  e.route = std::to_string(s.steps) + " steps of " + each.route + ", " +
            std::to_string(static_cast<long>(branches)) + " branches";
  return e;
}

namespace {

// rho (with the marginal verdict) for an estimate where it is cheap (at most a tenth of the time
// limit), else nothing.
std::optional<RadiusEstimate> cheap_spectral_radius(const IterationModel& m) {
  if (spectrum_cost(m).seconds() > 0.1 * work_limits().seconds) return std::nullopt;
  try {
    return spectral_radius_estimate(m);
  } catch (const std::exception&) {
    return std::nullopt;  // the work itself reports it
  }
}

}  // namespace

WorkEstimate robust_cost(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o) {
  double ranges = 0.0;
  for (const auto& r : {box.mass_error, box.height_error, box.actuation_lag}) ranges += r.second > r.first;
  // The delays the worst case and the refinement try, and those of the margin scale's quick searches
  // (analysis/robustness.h).
  const std::vector<int> delays = searched_delays(box, o, false);
  const double quick_delays = static_cast<double>(searched_delays(box, o, true).size());
  // One spectral radius at each delay (the other errors do not change the route or the size), by
  // the radius-only route where it applies, as the search computes it.
  double per_point = 0.0, memory = 0.0;
  for (int k : delays) {
    IterationModel x = m;
    x.plant.delay_samples = k;
    x.plant.actuation_lag = std::max(box.actuation_lag.second, m.plant.actuation_lag);
    const WorkEstimate e = radius_cost(x);
    per_point += e.flops / static_cast<double>(delays.size());
    memory = std::max(memory, e.memory_bytes);
  }
  const double continuous = std::pow(static_cast<double>(o.grid), ranges);
  const double quick = std::pow(static_cast<double>(o.quick_grid), ranges);
  const double grid = continuous * static_cast<double>(delays.size());
  const double refine = static_cast<double>(o.refine_starts) * (o.refine_evaluations + 1.0);
  const double bisections = std::ceil(std::log2(std::max(2.0, o.scale_cap / o.scale_tolerance))) + 2.0;
  const double margin = box.is_point() ? 0.0 : bisections * quick * quick_delays;
  WorkEstimate e;
  e.flops = (grid + refine + 10.0 + margin) * per_point;
  e.memory_bytes = memory + 8.0 * grid;
  std::ostringstream os;
  os.precision(6);
  os << grid << " grid points (" << o.grid << " per range, " << delays.size() << " delays), " << refine
     << " refinement and " << margin << " margin-scale evaluations";
  e.route = os.str();
  // The grid's lines and the refinement's starts (analysis/robustness.cc), no more workers than starts
  // or lines.
  e.workers = std::min(parallel_workers(), std::max(1.0, std::min<double>(o.refine_starts, grid / o.grid)));
  return e;
}

WorkEstimate noise_cost(const IterationModel& m, const NoiseOptions& o) {
  const double n = static_cast<double>(std::max(m.n, 1));
  const double d = static_cast<double>(iteration_matrix_dimension(m));
  const double plant = std::max(1.0, d - n - m.q_filter);
  const std::optional<RadiusEstimate> estimate = cheap_spectral_radius(m);
  const std::optional<double> rho = estimate ? std::optional<double>(estimate->rho) : std::nullopt;
  // Learning iterations for the covariance (it converges as rho^(2k)) to the tolerance.
  double iterations = o.max_iterations;
  if (rho && *rho < 1.0) {
    iterations = *rho > 0.0 ? std::log(o.tolerance) / (2.0 * std::log(*rho)) + 2.0 : 2.0;
    iterations = std::min<double>(std::max(iterations, 2.0), o.max_iterations);
  }
  const bool dense =
      o.method == NoiseMethod::kDense || (o.method == NoiseMethod::kAuto && d <= kNoiseDenseMaxDimension);
  WorkEstimate e;
  e.flops = n * 2.0 * (plant + 2.0) * d * (2.0 * d);  // the pass that builds A and the inputs
  std::ostringstream os;
  os.precision(4);
  if (dense) {
    const double doublings = std::min(80.0, std::ceil(std::log2(std::max(2.0, iterations))) + 1.0);
    e.flops += 10.0 * d * d * d + 6.0 * doublings * d * d * d;
    e.memory_bytes = 8.0 * 8.0 * d * d;
    os << "dense " << static_cast<long>(d) << " x " << static_cast<long>(d) << ", " << doublings
       << " doublings";
  } else {
    e.flops += iterations * n * (4.0 * (plant + 1.0) + 30.0) * d * d;
    e.memory_bytes = 6.0 * 8.0 * d * d;
    os << "step recursion at dimension " << static_cast<long>(d) << ", " << iterations
       << " learning iterations";
  }
  if (o.disturbance != 0.0) e.flops += 2.0 / 3.0 * d * d * d;
  e.route = os.str();
  return e;
}

WorkEstimate fixed_point_cost(const IterationModel& m, bool simulate, double max_sim_dt) {
  const double n = static_cast<double>(std::max(m.n, 1));
  const double d = static_cast<double>(iteration_matrix_dimension(m));
  WorkEstimate e;
  e.flops = n * 2.0 * d * d + 2.0 * d * d * d;
  e.memory_bytes = 3.0 * 8.0 * d * d;
  std::ostringstream os;
  os << "full-pivot LU of " << static_cast<long>(d) << " x " << static_cast<long>(d);
  const std::optional<RadiusEstimate> rho = simulate ? cheap_spectral_radius(m) : std::nullopt;
  // Not simulated where the learning does not converge (rho >= 1 or marginal), nor with a --sim-dt
  // out of its range (refused by compare_fixed_points).
  const bool converges = !rho || (rho->rho < 1.0 && !rho->marginal);
  if (simulate && converges && max_sim_dt >= 1e-6 && max_sim_dt <= 0.01) {
    const double needed =
        rho ? std::ceil(std::log(1e-12) / std::log(std::clamp(rho->rho, 1e-3, 1.0 - 1e-16))) + 8.0 : 4000.0;
    const double iterations = std::min(std::max(needed, 16.0), 4000.0);
    const double T = m.waypoint_duration();
    const double dt = m.plant.sample_time > 0.0 ? m.plant.sample_time : T / std::ceil(T / max_sim_dt - 1e-9);
    const double steps = iterations * m.t_iter / dt;
    e.flops += steps * kFlopsPerSimulationStep;
    os << " and a simulation of up to " << static_cast<long>(iterations) << " iterations";
  }
  e.route = os.str();
  return e;
}

void require_locus_feasible(const LocusSpec& s, long spectra, int steps_done, bool force,
                            const WorkLimits& limits) {
  if (force || s.steps < 2) return;
  const WorkEstimate one = spectrum_cost(s.base, s.method);
  const double per_spectrum = one.flops;
  // The step in progress is counted as done: it took at least the spectra so far.
  const double projected =
      static_cast<double>(spectra) * (s.steps - 1.0) / static_cast<double>(std::max(1, steps_done));
  const double seconds = projected * per_spectrum / kAssumedFlopRate;
  // Refused once the projection is over the limit and the work done is no longer small (a few
  // halvings early on do not condemn a locus that is quick otherwise).
  const double done = static_cast<double>(spectra) * per_spectrum / kAssumedFlopRate;
  if (seconds <= limits.seconds || done <= 0.1 * limits.seconds) return;
  std::ostringstream os;
  os.precision(3);
  os << "the locus halves its steps where branches come close: " << spectra << " spectra for "
     << std::max(1, steps_done) << " of its " << s.steps - 1 << " steps, about " << human_seconds(seconds)
     << " of arithmetic at that rate, more than the limit of " << human_seconds(limits.seconds)
     << " (a spectrum: " << spectrum_cost(s.base, s.method).route
     << "); use fewer --steps or a narrower range; --force runs it anyway";
  throw WorkLimitError("--steps", os.str());
}

WorkEstimate simulation_cost(const SimulationConfig& c, const SimulationOptions& opt, PlantKind plant) {
  const WalkParameters& w = c.walk;
  const double seconds =
      w.start_transfer + w.iterations * 2.0 * (w.single_support + w.double_support) + w.stand_hold;
  const double steps = seconds / c.dt_s;
  const double samples = opt.record_trajectory ? steps / opt.trajectory_decimation : 0.0;
  WorkEstimate e;
  e.flops = steps * (plant == PlantKind::kHumanoid ? kFlopsPerHumanoidStep : kFlopsPerSimulationStep);
  e.memory_bytes = 250.0 * samples;
  e.output_bytes = 310.0 * samples;
  std::ostringstream os;
  os.precision(3);
  os << steps << " control steps of " << c.dt_s << " s"
     << (plant == PlantKind::kHumanoid ? " on the humanoid" : "");
  e.route = os.str();
  return e;
}

namespace {

// The gain the pure learning recursion multiplies an offset by per iteration, max |k_f - k_l|
// over the phases: a proxy of rho for the estimate (a wrong guess makes only the estimate wrong).
double recursion_factor(const IterationModel& m) {
  const double q = std::max(std::abs(m.kf_ss - m.kl_lateral), std::abs(m.kf_ds - m.kl_lateral));
  return std::clamp(q, 1e-3, 0.999);
}

// The noise of one Pareto point at one timing (analysis/noise.cc): Smith's doubling on the dense
// d x d iteration map, d = n + 3 (two products and a congruence, 6 d^3, per doubling; doublings
// until rho^(2^j) < 1e-12), or beyond d = 1200 the step recursion (about 2 P n^3 per learning
// iteration, P = 3 plant states, until rho^k < 1e-12).
double noise_flops(const IterationModel& m) {
  const double d = m.n + 3.0, iterations = std::log(1e-12) / std::log(recursion_factor(m));
  if (d <= kNoiseDenseMaxDimension) return 6.0 * d * d * d * (std::log2(std::max(iterations, 1.0)) + 2.0);
  return 2.0 * 3.0 * std::pow(static_cast<double>(m.n), 3.0) * iterations;
}

// The transient metrics of one Pareto point at one timing (analysis/transient_metrics.cc): a
// d x d times d x n product per learning iteration examined, until |u^i| < 1e-3 (at most 200).
double transient_flops(const IterationModel& m) {
  const double d = m.n + 3.0,
               iterations = std::min(200.0, std::log(1e-3) / std::log(recursion_factor(m)) + 2.0);
  return 2.0 * d * d * m.n * iterations;
}

}  // namespace

WorkEstimate tuning_cost(const TuningSpec& s, const ParetoSpec* pareto) {
  // The objective's model (tuning_model: one k_l on the tuned axes, the other axis alone when
  // only one is tuned) and the result's, which is evaluated on every axis.
  double per_objective = 0.0, per_result = 0.0, memory = 0.0;
  const std::string axis = objective_axis(s);
  for (double t : s.t_iters) {
    const double kl = s.tune_kl ? 0.5 * (s.kl_lo + s.kl_hi) : s.base.kl_lateral;
    const double kf = s.tune_kf_ds ? 0.5 * (s.kf_ds_lo + s.kf_ds_hi) : s.base.kf_ds;  // varying k_f: dense
    IterationModel m = tuning_model(s, t, kl, kf);
    m.n = std::clamp(m.n, 1, 100000000);
    const WorkEstimate result = radius_cost(s.box ? box_corner(m, *s.box) : m);
    if (!axis.empty()) m = axis_model(m, axis);
    const WorkEstimate e = radius_cost(s.box ? box_corner(m, *s.box) : m);
    per_objective += e.flops;
    per_result += result.flops;
    memory = std::max(memory, result.memory_bytes);
  }
  // With a box: each objective is the quick grid (quick_grid values per range of the box and
  // the delays of searched_delays), the result the full search (grid values per range, the delays
  // and the refinements); a range of zero width is one value.
  const RobustOptions& r = s.robust;
  const bool continuous = s.box && (s.box->mass_error.second > s.box->mass_error.first ||
                                    s.box->height_error.second > s.box->height_error.first ||
                                    s.box->actuation_lag.second > s.box->actuation_lag.first);
  const double quick = s.box ? box_grid_points(*s.box, r, true) : 1.0;
  const double full =
      s.box ? box_grid_points(*s.box, r, false) +
                  (continuous ? static_cast<double>(r.refine_starts) * r.refine_evaluations : 0.0)
            : 1.0;
  WorkEstimate total;
  total.memory_bytes = memory;
  std::ostringstream route;
  const double longest = *std::max_element(s.t_iters.begin(), s.t_iters.end());
  if (pareto == nullptr) {
    total.flops =
        per_objective * quick * (evaluation_budget(s.max_evaluations).total() + 1.0) + per_result * full;
    // worst_case runs the quick grid's lines (along the mass error) in parallel.
    if (s.box) {
      const double line = s.box->mass_error.second > s.box->mass_error.first ? r.quick_grid : 1.0;
      total.workers = std::min(parallel_workers(), std::max(1.0, quick / line));
    }
    route << evaluation_budget(s.max_evaluations).total() << " evaluations of rho at " << s.t_iters.size()
          << " T_iter values, the longest " << longest << " s with n = " << std::lround(longest / s.dt_ilc)
          << " waypoints" << (s.box ? ", over the box's quick grid" : "");
  } else {
    const int points = std::clamp(pareto->points, 2, 1001), rounds = std::clamp(pareto->refine, 0, 10);
    auto spaced = [points](double lo, double hi) {
      std::vector<double> v;
      for (int i = 0; i < points; ++i) v.push_back(lo + (hi - lo) * i / (points - 1.0));
      return v;
    };
    const std::vector<double> kls =
        s.tune_kl ? spaced(s.kl_lo, s.kl_hi) : std::vector<double>{s.base.kl_lateral};
    const std::vector<double> kfs =
        s.tune_kf_ds ? spaced(s.kf_ds_lo, s.kf_ds_hi) : std::vector<double>{s.base.kf_ds};
    double grid = 0.0;
    for (double kl : kls) {
      for (double kf : kfs) {
        double f = per_objective * full;
        for (double t : s.t_iters) {
          const IterationModel m = tuning_model(s, t, kl, kf);
          f += noise_flops(m) + transient_flops(m);
        }
        grid += f;
      }
    }
    total.flops = grid * (1.0 + rounds);
    route << kls.size() * kfs.size() << " grid points"
          << (rounds ? " and " + std::to_string(rounds) + " refinement rounds" : "")
          << ", each rho, the noise and the transient metrics at " << s.t_iters.size()
          << " T_iter values, the longest " << longest << " s with n = " << std::lround(longest / s.dt_ilc)
          << " waypoints" << (s.box ? ", rho by the full search of the box" : "");
    total.workers = parallel_workers();  // the front's points (analysis/pareto.cc)
  }
  total.route = route.str();
  return total;
}

}  // namespace oilc

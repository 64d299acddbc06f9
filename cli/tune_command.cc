#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <tuple>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/pareto.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "reports/gain_check_output.h"
#include "reports/pareto_output.h"
#include "sweeps/grid.h"
#include "sweeps/progress.h"

namespace oilc::cli {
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
  if (d <= 1200) return 6.0 * d * d * d * (std::log2(std::max(iterations, 1.0)) + 2.0);
  return 2.0 * 3.0 * std::pow(static_cast<double>(m.n), 3.0) * iterations;
}

// The transient metrics of one Pareto point at one timing (analysis/transient_metrics.cc): a
// d x d times d x n product per learning iteration examined, until |u^i| < 1e-3 (at most 200).
double transient_flops(const IterationModel& m) {
  const double d = m.n + 3.0,
               iterations = std::min(200.0, std::log(1e-3) / std::log(recursion_factor(m)) + 2.0);
  return 2.0 * d * d * m.n * iterations;
}

// Every objective evaluation computes rho at each T_iter (over the quick grid of the box when
// there is one); the search makes up to max_evaluations of them, plus one check of the start
// point and the final full evaluation. The Pareto front (`pareto` given) evaluates every grid
// point fully: rho (the full search of the box), the noise and the transient metrics at each
// T_iter; each refinement round is counted as the grid once more (it evaluates the neighbours
// of the front, at most the grid's size in one gain).
WorkEstimate tuning_cost(const TuningSpec& s, const ParetoSpec* pareto = nullptr) {
  double per_objective = 0.0, memory = 0.0;
  for (double t : s.t_iters) {
    IterationModel m = s.base;
    m.t_iter = t;
    m.n = static_cast<int>(std::clamp<double>(std::round(t / s.dt_ilc), 1.0, 1e8));
    if (s.tune_kf_ds) m.kf_ds = 0.5 * (s.kf_ds_lo + s.kf_ds_hi);  // varying k_f: the dense route
    const WorkEstimate e = spectrum_cost(m);
    per_objective += e.flops;
    memory = std::max(memory, e.memory_bytes);
  }
  // With a box: each objective is the quick grid (quick_grid values per range of the box and
  // up to delay_points delays), the result the full search (grid values per range, the delays
  // and the refinements); a range of zero width is one value.
  const RobustOptions& r = s.robust;
  auto box_points = [&s](int per_range, int delay_points) {
    const UncertaintyBox& b = *s.box;
    double count = std::min<double>(delay_points, b.delay_samples.second - b.delay_samples.first + 1.0);
    for (const auto& range : {b.mass_error, b.height_error, b.actuation_lag})
      count *= range.second > range.first ? per_range : 1;
    return count;
  };
  const bool continuous = s.box && (s.box->mass_error.second > s.box->mass_error.first ||
                                    s.box->height_error.second > s.box->height_error.first ||
                                    s.box->actuation_lag.second > s.box->actuation_lag.first);
  const double quick = s.box ? box_points(r.quick_grid, r.delay_points) : 1.0;
  const double full =
      s.box ? box_points(r.grid, r.delay_points) +
                  (continuous ? static_cast<double>(r.refine_starts) * r.refine_evaluations : 0.0)
            : 1.0;
  WorkEstimate total;
  total.memory_bytes = memory;
  std::ostringstream route;
  const double longest = *std::max_element(s.t_iters.begin(), s.t_iters.end());
  if (pareto == nullptr) {
    total.flops = per_objective * (quick * (s.max_evaluations + 1.0) + full);
    route << s.max_evaluations << " evaluations of rho at " << s.t_iters.size()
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
  }
  total.route = route.str();
  return total;
}

// Progress lines on stderr (sweeps/progress.h) for the stages the tuning reports.
struct ProgressLines {
  bool enabled = true;
  std::string stage;
  std::unique_ptr<Progress> lines;
  void update(const std::string& now, long done, long total) {
    if (!lines || now != stage) {
      if (lines) lines->finish();
      lines = std::make_unique<Progress>(std::cerr, "oilc tune (" + now + ")", total, enabled);
      stage = now;
    }
    lines->set_done(done);
  }
  void finish() {
    if (lines) lines->finish();
  }
};

}  // namespace

Action add_tune(CLI::App& app) {
  struct Opts {
    std::string gains, t_iters, tune = "kl", kl_range = "0.05:2.5", kf_ds_range = "0.3:1";
    int max_evaluations = 200;
    bool json = false, force = false, quiet = false;
    std::string objective = "rho", convergence = "rho", output;
    double noise_sigma = 1e-3;
    int points = 21, refine = 0;
    ModelOptions plant;  // only the plant flags: they override the gains file's keys
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "gains YAML (as for check): timing, model, fixed gains")->required();
  app.add_option("--t-iter", o->t_iters, "iteration durations to cover, a list [s] (default: the file's)");
  app.add_option("--tune", o->tune, "kl, kf-ds or both")
      ->check(CLI::IsMember({"kl", "kf-ds", "both"}))
      ->capture_default_str();
  app.add_option("--kl-range", o->kl_range, "search range FROM:TO of k_l, inside learning.kl_lateral's range")
      ->capture_default_str();
  app.add_option("--kf-ds-range", o->kf_ds_range,
                 "search range FROM:TO of k_f in DS, inside learning.kf_ds's range")
      ->capture_default_str();
  app.add_option("--max-evaluations", o->max_evaluations, "objective evaluations (--objective rho)")
      ->capture_default_str();
  app.add_option("--objective", o->objective,
                 "rho: the gains of the smallest worst-case rho (NLopt); pareto: the front of convergence "
                 "against noise over a grid")
      ->check(CLI::IsMember({"rho", "pareto"}))
      ->capture_default_str();
  app.add_option("--convergence", o->convergence,
                 "pareto: the convergence objective, rho (worst-case spectral radius) or iterations "
                 "(to reduce a repetitive error 10-fold)")
      ->check(CLI::IsMember({"rho", "iterations"}))
      ->capture_default_str();
  app.add_option("--noise-sigma", o->noise_sigma,
                 "pareto: std of the white noise on the learner's error signal, per update, (0, 1] [m] "
                 "(as oilc noise --sigma)")
      ->capture_default_str();
  app.add_option("--points", o->points, "pareto: grid values per tuned gain, ends included [2, 1001]")
      ->capture_default_str();
  app.add_option("--refine", o->refine,
                 "pareto: refinement rounds at half the spacing around the front [0, 10]")
      ->capture_default_str();
  app.add_option("--output", o->output, "pareto: CSV of every gain evaluated (and a JSON sidecar)");
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_plant_options(app, o->plant);
  add_force_option(app, o->force);
  return [o, &app]() {
    const bool pareto = o->objective == "pareto";
    // Each option of one objective is refused with the other, by name.
    for (const char* flag : {"--convergence", "--noise-sigma", "--points", "--refine", "--output"}) {
      if (!pareto && app.count(flag) > 0) throw InputError(flag, "applies to --objective pareto only");
    }
    if (pareto && app.count("--max-evaluations") > 0)
      throw InputError("--max-evaluations", "applies to --objective rho only");
    ParameterSet p(gain_file_parameters());
    p.load_yaml(o->gains, "--gains", false);  // an empty gains file names no gains
    const auto renamed = apply_plant_flags(app, p);
    TuningSpec s;
    s.base = with_flag_names(renamed, [&] { return gain_file_model(p); });
    s.dt_ilc = p.real("walking.dt_ilc");
    s.t_iters =
        o->t_iters.empty() ? std::vector<double>{s.base.t_iter} : parse_values("--t-iter", o->t_iters).values;
    s.tune_kl = o->tune != "kf-ds";
    s.tune_kf_ds = o->tune != "kl";
    std::tie(s.kl_lo, s.kl_hi) = parse_range("--kl-range", o->kl_range);
    std::tie(s.kf_ds_lo, s.kf_ds_hi) = parse_range("--kf-ds-range", o->kf_ds_range);
    s.max_evaluations = o->max_evaluations;
    s.box = with_flag_names(renamed, [&] { return gain_file_uncertainty(p, s.base.plant); });
    auto progress = std::make_shared<ProgressLines>();
    progress->enabled = !o->quiet;
    s.progress = [progress](const std::string& stage, long done, long total) {
      progress->update(stage, done, total);
    };
    if (pareto) {
      ParetoSpec f;
      f.tuning = s;
      f.noise_sigma = o->noise_sigma;
      f.points = o->points;
      f.refine = o->refine;
      f.convergence = o->convergence == "rho" ? ConvergenceObjective::kSpectralRadius
                                              : ConvergenceObjective::kIterationsTo10x;
      validate_front_options(f);
      validate(s, false);  // the ranges before the estimate (which assumes them)
      if (!o->output.empty()) check_output_pair(o->output);
      require_feasible(tuning_cost(s, &f), "--points", o->force, std::cerr, "oilc tune");
      const ParetoResult r = pareto_front(f);
      progress->finish();
      if (!o->output.empty()) write_pareto_csv(f, r, o->output);
      if (o->json) {
        std::cout << pareto_json(f, r).dump(2) << "\n";
      } else {
        print_pareto(std::cout, f, r);
      }
      return 0;
    }
    require_feasible(tuning_cost(s), "--t-iter", o->force, std::cerr, "oilc tune");
    const TuningResult r = tune_gains(s);
    progress->finish();
    if (o->json) {
      std::cout << tune_json(s, r).dump(2) << "\n";
    } else {
      print_tune(std::cout, s, r);
    }
    return 0;
  };
}

}  // namespace oilc::cli

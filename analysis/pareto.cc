#include "analysis/pareto.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "analysis/noise.h"
#include "analysis/spectrum_routes.h"
#include "analysis/transient_metrics.h"
#include "model/errors.h"
#include "model/option_table.h"

namespace oilc {

ConvergenceObjective parse_convergence(const std::string& name, const std::string& text) {
  if (text == "rho") return ConvergenceObjective::kSpectralRadius;
  if (text == "iterations") return ConvergenceObjective::kIterationsTo10x;
  throw InputError(name, "must be one of rho | iterations, got '" + text + "'");
}

const char* convergence_name(ConvergenceObjective c) {
  return c == ConvergenceObjective::kSpectralRadius ? "worst_spectral_radius" : "iterations_to_10x";
}

namespace {

// The std of the front's noise: as `oilc noise --sigma`, but 0 excluded (no noise, no trade-off).
ParameterSpec noise_sigma_row(double sigma) {
  ParameterSpec row = parameter_specs::real(
      "noise_sigma", sigma, 0.0, 1.0, "m",
      "pareto: std of the white noise on the learner's error signal, per update (as oilc noise --sigma)");
  row.above_min = true;
  return row;
}

}  // namespace

const std::vector<ParameterSpec>& pareto_option_table() {
  using namespace parameter_specs;
  static const ParetoSpec d;
  static const std::vector<ParameterSpec> table = {
      choice(
          "objective", kTuneObjectiveChoices,
          "rho: the gains of the smallest worst-case rho (NLopt); pareto: the front of convergence against "
          "noise over a grid"),
      choice("convergence", kConvergenceChoices,
             "pareto: the convergence objective, rho (worst-case spectral radius) or iterations (to reduce a "
             "repetitive error 10-fold)"),
      noise_sigma_row(d.noise_sigma),
      integer("points", d.points, 2, 1001, "pareto: grid values per tuned gain, ends included"),
      integer("refine", d.refine, 0, 10, "pareto: refinement rounds at half the spacing around the front"),
  };
  return table;
}

void validate_front_options(const ParetoSpec& s) {
  const std::vector<ParameterSpec>& t = pareto_option_table();
  for (const auto& [key, value] : {std::pair<const char*, double>{"noise_sigma", s.noise_sigma},
                                   {"points", s.points},
                                   {"refine", s.refine}})
    require_option_value(option_row(t, key), value, option_name(FrontEnd::kCommandLine, key));
}

void validate(const ParetoSpec& s) {
  validate_front_options(s);
  validate(s.tuning);
}

ParetoPoint evaluate_pareto_point(const ParetoSpec& s, double kl, double kf_ds) {
  const TuningSpec& t = s.tuning;
  ParetoPoint p;
  p.kl = kl;
  p.kf_ds = kf_ds;
  // The number `oilc tune` reports for its result and `oilc check` / `oilc robust` for the same
  // gains: the full search over the box when there is one.
  p.worst_spectral_radius = worst_case_radius(t, kl, kf_ds, &p.spectral_radius_per_t_iter, true);
  if (!(p.worst_spectral_radius < 1.0)) return p;
  std::vector<IterationModel> models;
  for (double ti : t.t_iters) models.push_back(tuning_model(t, ti, kl, kf_ds));
  if (t.box) {  // the box need not contain the nominal plant, where the noise is computed
    for (const IterationModel& m : models) {
      if (!(spectral_radius_of(m) < 1.0)) return p;
    }
  }
  NoiseOptions no;
  no.sigma = s.noise_sigma;
  int iterations = 0;
  bool reached = true;
  for (const IterationModel& m : models) {
    try {
      p.stochastic_rms_per_t_iter.push_back(noise_statistics(m, no).rms_measured_error);
    } catch (const NumericalError&) {
      // rho within rounding of 1 by the noise route's own matrix: no stationary statistics.
      p.stochastic_rms_per_t_iter.clear();
      return p;
    }
    const TransientMetrics tm = transient_metrics(m);
    if (tm.iterations_to_10x) {
      iterations = std::max(iterations, *tm.iterations_to_10x);
    } else {
      reached = false;
    }
  }
  p.converges = true;
  p.stochastic_rms =
      *std::max_element(p.stochastic_rms_per_t_iter.begin(), p.stochastic_rms_per_t_iter.end());
  if (reached) p.iterations_to_10x = iterations;
  return p;
}

double convergence_value(const ParetoSpec& s, const ParetoPoint& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!p.converges) return inf;
  if (s.convergence == ConvergenceObjective::kSpectralRadius) return p.worst_spectral_radius;
  return p.iterations_to_10x ? static_cast<double>(*p.iterations_to_10x) : inf;
}

std::vector<size_t> non_dominated(const std::vector<std::pair<double, double>>& v) {
  std::vector<size_t> order;
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i].first) && std::isfinite(v[i].second)) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  // Sorted by a, then b: a point is dominated by one of smaller a with b no larger (best_before
  // <= b), or by one of equal a and smaller b (the first of its group).
  std::vector<size_t> keep;
  double best_before = std::numeric_limits<double>::infinity();
  for (size_t g = 0; g < order.size();) {
    size_t e = g;
    while (e < order.size() && v[order[e]].first == v[order[g]].first) ++e;
    const double group_min = v[order[g]].second;
    for (size_t k = g; k < e; ++k) {
      const double b = v[order[k]].second;
      if (b < best_before && b == group_min) keep.push_back(order[k]);
    }
    best_before = std::min(best_before, group_min);
    g = e;
  }
  return keep;
}

namespace {

using Key = std::pair<long, long>;  // lattice coordinates of (k_l, k_f in DS) at the finest spacing

// A weighted mean of the ends, rounded to 15 significant digits (a relative change below 1e-15)
// so that the decimal values a user expects come out exactly: 0.1 + 9 (1.6 / 16) is 1, not
// 0.99999999999999989, and the thesis's k_l = 1 is a grid point of 0.1:1.7.
double lattice_value(double lo, double hi, long i, long last) {
  if (i == 0) return lo;
  if (i == last) return hi;
  const double v =
      (lo * static_cast<double>(last - i) + hi * static_cast<double>(i)) / static_cast<double>(last);
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", v);
  return std::strtod(text, nullptr);
}

}  // namespace

ParetoResult pareto_front(const ParetoSpec& s) {
  validate(s);
  const TuningSpec& t = s.tuning;
  const long scale = 1L << s.refine;
  const long last = static_cast<long>(s.points - 1) * scale;
  auto gains_of = [&](const Key& k) {
    return std::make_pair(
        t.tune_kl ? lattice_value(t.kl_lo, t.kl_hi, k.first, last) : t.base.kl_lateral,
        t.tune_kf_ds ? lattice_value(t.kf_ds_lo, t.kf_ds_hi, k.second, last) : t.base.kf_ds);
  };
  std::map<Key, ParetoPoint> evaluated;
  auto evaluate = [&](const std::vector<Key>& keys, int round, const std::string& stage) {
    std::vector<ParetoPoint> out(keys.size());
    std::atomic<long> done{0};
    std::mutex report;
    const long total = static_cast<long>(keys.size());
    tbb::parallel_for(size_t{0}, keys.size(), [&](size_t i) {
      const auto [kl, kf_ds] = gains_of(keys[i]);
      out[i] = evaluate_pareto_point(s, kl, kf_ds);
      out[i].round = round;
      const long d = ++done;
      if (t.progress) {
        std::lock_guard<std::mutex> lock(report);
        t.progress(stage, d, total);
      }
    });
    for (size_t i = 0; i < keys.size(); ++i) evaluated.emplace(keys[i], out[i]);
  };
  auto front_keys = [&]() {
    std::vector<Key> keys;
    std::vector<std::pair<double, double>> objectives;
    for (const auto& [k, p] : evaluated) {
      keys.push_back(k);
      objectives.emplace_back(convergence_value(s, p),
                              p.stochastic_rms ? *p.stochastic_rms : std::numeric_limits<double>::infinity());
    }
    std::vector<Key> front;
    for (size_t i : non_dominated(objectives)) front.push_back(keys[i]);
    return front;
  };

  std::vector<Key> grid;
  const long kl_points = t.tune_kl ? s.points : 1, kf_points = t.tune_kf_ds ? s.points : 1;
  for (long i = 0; i < kl_points; ++i) {
    for (long j = 0; j < kf_points; ++j) grid.emplace_back(i * scale, j * scale);
  }
  evaluate(grid, 0, "grid");
  long step = scale, finest_step = scale;
  for (int round = 1; round <= s.refine; ++round) {
    step /= 2;
    std::vector<Key> next;
    for (const Key& k : front_keys()) {
      for (long di : t.tune_kl ? std::vector<long>{-step, 0, step} : std::vector<long>{0}) {
        for (long dj : t.tune_kf_ds ? std::vector<long>{-step, 0, step} : std::vector<long>{0}) {
          const Key n{k.first + di, k.second + dj};
          if ((di == 0 && dj == 0) || n.first < 0 || n.first > last || n.second < 0 || n.second > last)
            continue;
          if (evaluated.count(n) || std::find(next.begin(), next.end(), n) != next.end()) continue;
          next.push_back(n);
        }
      }
    }
    if (next.empty()) break;
    evaluate(next, round, "refinement " + std::to_string(round));
    finest_step = step;
  }

  ParetoResult r;
  for (const auto& [k, p] : evaluated) r.points.push_back(p);  // map order: by k_l, then k_f in DS
  std::vector<std::pair<double, double>> objectives;
  for (const ParetoPoint& p : r.points) {
    objectives.emplace_back(convergence_value(s, p),
                            p.stochastic_rms ? *p.stochastic_rms : std::numeric_limits<double>::infinity());
  }
  r.front = non_dominated(objectives);
  for (size_t i : r.front) r.points[i].on_front = true;
  const double finest = static_cast<double>(finest_step) / static_cast<double>(last);
  r.kl_spacing = t.tune_kl ? (t.kl_hi - t.kl_lo) * finest : 0.0;
  r.kf_ds_spacing = t.tune_kf_ds ? (t.kf_ds_hi - t.kf_ds_lo) * finest : 0.0;
  return r;
}

}  // namespace oilc

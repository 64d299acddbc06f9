#include "analysis/robustness.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {
namespace {

// The three continuous errors, addressed uniformly.
struct ContinuousError {
  const char* name;
  const char* key;  // the simulator key that holds its range
  double PlantMismatch::*field;
  std::pair<double, double> UncertaintyBox::*range;
};
constexpr ContinuousError kContinuous[] = {
    {"mass_error", "model.mass_error", &PlantMismatch::mass_error, &UncertaintyBox::mass_error},
    {"height_error", "model.height_error", &PlantMismatch::height_error, &UncertaintyBox::height_error},
    {"actuation_lag", "model.actuation_lag", &PlantMismatch::actuation_lag, &UncertaintyBox::actuation_lag},
};

std::vector<double> grid_values(double lo, double hi, int points) {
  if (lo == hi) return {lo};
  std::vector<double> v(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i) v[static_cast<size_t>(i)] = lo + (hi - lo) * i / (points - 1);
  v.back() = hi;
  return v;
}

std::vector<int> delay_values(int lo, int hi, int points) {
  std::vector<int> v;
  if (hi - lo + 1 <= points) {
    for (int k = lo; k <= hi; ++k) v.push_back(k);
    return v;
  }
  for (int i = 0; i < points; ++i) {
    v.push_back(static_cast<int>(std::lround(lo + static_cast<double>(hi - lo) * i / (points - 1))));
  }
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// A lag the continuous model cannot resolve is no lag (plant_mismatch.h): the search may step
// there from a box that starts at 0.
PlantMismatch resolvable(PlantMismatch p) {
  if (p.sample_time == 0.0 && p.actuation_lag < kShortestContinuousLag) p.actuation_lag = 0.0;
  return p;
}

double rho_at(const IterationModel& base, const PlantMismatch& p) {
  IterationModel m = base;
  m.plant = p;
  return spectral_radius_of(m);
}

// The same, the root finder warm-started from the previous plant of a sequential search.
double rho_at(const IterationModel& base, const PlantMismatch& p, RootCache& cache) {
  IterationModel m = base;
  m.plant = p;
  return spectral_radius_of(m, cache);
}

// One BOBYQA run: the free continuous errors as v in [0, 1]^d, the rest of the plant fixed.
struct Refinement {
  const IterationModel* m;
  const UncertaintyBox* box;
  const std::vector<size_t>* free;
  PlantMismatch p;
  long evaluations = 0;
  RootCache cache;  // BOBYQA's evaluations are sequential and near each other

  void set(const std::vector<double>& v) {
    for (size_t i = 0; i < v.size(); ++i) {
      const ContinuousError& e = kContinuous[(*free)[i]];
      const auto [l, h] = (*box).*e.range;
      p.*e.field = std::clamp(l + v[i] * (h - l), l, h);
    }
    p = resolvable(p);
  }
};

}  // namespace

std::vector<int> searched_delays(const UncertaintyBox& box, const RobustOptions& o, bool quick) {
  const int lo = box.delay_samples.first, hi = box.delay_samples.second;
  return delay_values(lo, hi, !quick && hi - lo + 1 <= kAllDelaysUpTo ? kAllDelaysUpTo : o.delay_points);
}

void validate(const RobustOptions& o) {
  require_int_in_range("--grid", o.grid, 2, 50);
  require_int_in_range("--delay-points", o.delay_points, 2, 101);
  require_int_in_range("--refine-starts", o.refine_starts, 0, 20);
  require_int_in_range("--refine-evaluations", o.refine_evaluations, 5, 10000);
  require_in_range("--scale-cap", o.scale_cap, 1e-3, 100.0);
  require_in_range("--scale-tolerance", o.scale_tolerance, 1e-6, 0.1);
  require_int_in_range("--quick-grid", o.quick_grid, 2, 20);
}

namespace {

// The grid of a search: the values of each continuous error (the full search's --grid or the
// quick --quick-grid points per range) and the delay values searched_delays gives; point i is
// the plant of index i, the first error fastest, the delay slowest.
struct SearchGrid {
  const IterationModel* m;
  std::vector<std::vector<double>> values;
  std::vector<int> delays;
  long total = 0;

  SearchGrid(const IterationModel& model, const UncertaintyBox& box, const RobustOptions& o, bool quick)
      : m(&model), delays(searched_delays(box, o, quick)) {
    for (const ContinuousError& e : kContinuous) {
      const auto [lo, hi] = box.*e.range;
      values.push_back(grid_values(lo, hi, quick ? o.quick_grid : o.grid));
    }
    total = static_cast<long>(delays.size());
    for (const auto& v : values) total *= static_cast<long>(v.size());
  }
  PlantMismatch point(long index) const {
    PlantMismatch p = m->plant;
    for (size_t d = 0; d < values.size(); ++d) {
      const long size = static_cast<long>(values[d].size());
      p.*kContinuous[d].field = values[d][static_cast<size_t>(index % size)];
      index /= size;
    }
    p.delay_samples = delays[static_cast<size_t>(index)];
    return resolvable(p);
  }
};

// rho at every point of the grid. Lines along the first error (the fastest index) in parallel,
// each line in order, its root finder warm-started from the previous point of the line: each
// result depends only on its line, never on the thread count. `stage` names the progress lines
// (empty: none).
std::vector<double> grid_radii(const SearchGrid& g, const RobustOptions& o, const std::string& stage) {
  std::vector<double> rho(static_cast<size_t>(g.total));
  const long line = static_cast<long>(g.values[0].size()), lines = g.total / line;
  const long block = std::max(1L, 64 / line);
  for (long b0 = 0; b0 < lines; b0 += block) {
    const long b1 = std::min(lines, b0 + block);
    tbb::parallel_for(b0, b1, [&](long l) {
      RootCache cache;
      for (long i = l * line; i < (l + 1) * line; ++i)
        rho[static_cast<size_t>(i)] = rho_at(*g.m, g.point(i), cache);
    });
    if (!stage.empty()) o.progress(stage, b1 * line, g.total);
  }
  return rho;
}

// The grid's indices, largest rho first; ties by index, so that the result does not depend on
// the thread count.
std::vector<long> by_radius(const std::vector<double>& rho) {
  std::vector<long> order(rho.size());
  for (size_t i = 0; i < rho.size(); ++i) order[i] = static_cast<long>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](long a, long b) { return rho[static_cast<size_t>(a)] > rho[static_cast<size_t>(b)]; });
  return order;
}

// One BOBYQA run from `start`: a local maximum in the `free` continuous errors, the delay fixed.
WorstCase refine_from(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o,
                      const std::vector<size_t>& free, const PlantMismatch& start) {
  Refinement ctx{&m, &box, &free, start, 0, {}};
  std::vector<double> x;
  for (size_t d : free) {  // scaled to [0, 1] so that one trust-region radius fits every error
    const auto [l, h] = box.*kContinuous[d].range;
    x.push_back((ctx.p.*kContinuous[d].field - l) / (h - l));
  }
  auto objective = [](const std::vector<double>& v, std::vector<double>&, void* data) {
    auto* c = static_cast<Refinement*>(data);
    c->set(v);
    ++c->evaluations;
    return rho_at(*c->m, c->p, c->cache);
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(std::vector<double>(x.size(), 0.0));
  opt.set_upper_bounds(std::vector<double>(x.size(), 1.0));
  opt.set_max_objective(objective, &ctx);
  opt.set_maxeval(o.refine_evaluations);
  opt.set_xtol_abs(1e-6);
  opt.set_initial_step(0.5 / (o.grid - 1));
  double best = 0.0;
  try {
    opt.optimize(x, best);
  } catch (const nlopt::roundoff_limited&) {
    // x is still the best point found.
  } catch (const InputError&) {
    throw;
  } catch (const ResourceLimitError&) {
    throw;
  } catch (const NumericalError&) {
    throw;
  } catch (const std::exception& e) {
    throw NumericalError(std::string("NLopt BOBYQA failed in the refinement: ") + e.what());
  }
  ctx.set(x);
  WorstCase r;
  r.point = ctx.p;
  r.spectral_radius = rho_at(m, ctx.p, ctx.cache);
  r.evaluations = ctx.evaluations + 1;
  return r;
}

// The grid's best point, then BOBYQA from the --refine-starts best points in the continuous
// errors of positive width: `out` raised to the largest rho found.
void refine(const SearchGrid& g, const UncertaintyBox& box, const RobustOptions& o,
            const std::vector<long>& order, WorstCase& out) {
  std::vector<size_t> free;
  for (size_t d = 0; d < g.values.size(); ++d) {
    if (g.values[d].size() > 1) free.push_back(d);
  }
  if (free.empty() || o.refine_starts == 0) return;
  const int starts = std::min<long>(o.refine_starts, g.total);
  std::vector<WorstCase> refined(static_cast<size_t>(starts));
  tbb::parallel_for(0, starts, [&](int s) {
    refined[static_cast<size_t>(s)] = refine_from(*g.m, box, o, free, g.point(order[static_cast<size_t>(s)]));
  });
  for (const WorstCase& r : refined) {
    out.evaluations += r.evaluations;
    if (r.spectral_radius > out.spectral_radius) {
      out.spectral_radius = r.spectral_radius;
      out.point = r.point;
    }
  }
}

// The search of one loop (one axis, or the coupled plane); `axis` names its progress stage.
WorstCase search_worst_case(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o,
                            bool quick, const std::string& axis) {
  const SearchGrid g(m, box, o, quick);
  // Validate every grid point before any work (the delay needs a sampled loop, ...).
  validate(g.point(0), m.waypoint_duration());
  validate(g.point(g.total - 1), m.waypoint_duration());
  // The quick searches of the margin scale report as a stage of their own.
  const bool show = o.progress && !quick;
  const std::vector<double> rho = grid_radii(g, o,
                                             !show          ? ""
                                             : axis.empty() ? "grid"
                                                            : "grid (" + axis + ")");
  const std::vector<long> order = by_radius(rho);
  WorstCase out;
  out.grid_points = static_cast<int>(g.total);
  out.evaluations = g.total;
  out.delays_searched = static_cast<int>(g.delays.size());
  out.all_delays = out.delays_searched == box.delay_samples.second - box.delay_samples.first + 1;
  out.point = g.point(order.front());
  out.spectral_radius = rho[static_cast<size_t>(order.front())];
  if (!quick) refine(g, box, o, order, out);
  return out;
}

}  // namespace

WorstCase worst_case(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o, bool quick) {
  validate(o);
  const std::vector<LearningAxis> axes = learning_axes(m);
  if (axes.empty()) return search_worst_case(m, box, o, quick, "");
  WorstCase out;
  long evaluations = 0;
  for (const LearningAxis& a : axes) {
    const WorstCase w = search_worst_case(a.model, box, o, quick, axes.size() > 1 ? a.name : "");
    evaluations += w.evaluations;
    if (out.axes.empty() || w.spectral_radius > out.spectral_radius) {
      std::vector<AxisWorstCase> kept = std::move(out.axes);
      out = w;
      out.axes = std::move(kept);
      out.deciding_axis = a.name;
    }
    out.axes.push_back({a.name, a.kl, w.spectral_radius, w.point});
  }
  out.evaluations = evaluations;
  return out;
}

UncertaintyBox scaled_box(const PlantMismatch& nominal, const UncertaintyBox& box, double s) {
  require_in_range("scale", s, 0.0, 1e3);
  UncertaintyBox out;
  for (const ContinuousError& e : kContinuous) {
    const ParameterSpec& spec = simulation_parameter(e.key);
    const double nom = nominal.*e.field;
    const auto [lo, hi] = box.*e.range;
    out.*e.range = {std::clamp(nom + s * (lo - nom), spec.min, spec.max),
                    std::clamp(nom + s * (hi - nom), spec.min, spec.max)};
  }
  const ParameterSpec& delay = simulation_parameter("model.delay_samples");
  const double nom = nominal.delay_samples;
  out.delay_samples = {static_cast<int>(std::clamp(std::floor(nom + s * (box.delay_samples.first - nom)),
                                                   delay.min, delay.max)),
                       static_cast<int>(std::clamp(std::ceil(nom + s * (box.delay_samples.second - nom)),
                                                   delay.min, delay.max))};
  return out;
}

bool contains(const UncertaintyBox& box, const PlantMismatch& nominal) {
  for (const ContinuousError& e : kContinuous) {
    const double v = nominal.*e.field;
    if (v < (box.*e.range).first || v > (box.*e.range).second) return false;
  }
  return nominal.delay_samples >= box.delay_samples.first &&
         nominal.delay_samples <= box.delay_samples.second;
}

RobustReport robust_analysis(const IterationModel& m, const UncertaintyBox& box, const RobustOptions& o) {
  validate(m);
  validate(o);
  RobustReport r;
  r.box = box;
  r.options = o;
  r.nominal_spectral_radius = spectral_radius_of(m);
  r.nominal_axes = axis_radii(m);
  r.evaluations = 1 + static_cast<long>(r.nominal_axes.size());
  r.worst = worst_case(m, box, o);
  r.evaluations += r.worst.evaluations;

  // d rho / d error at the nominal plant: one-sided differences each way inside the allowed
  // range (rho is a maximum over eigenvalues: where two cross it has a kink, and then the
  // slopes differ); the value is their mean where both exist.
  for (const ContinuousError& e : kContinuous) {
    const ParameterSpec& spec = simulation_parameter(e.key);
    const double nom = m.plant.*e.field;
    const double h = 1e-4 * (spec.max - spec.min);
    Sensitivity s;
    s.error = e.name;
    s.unit = spec.unit;
    auto slope = [&](double to) {
      PlantMismatch q = m.plant;
      q.*e.field = to;
      ++r.evaluations;
      return (rho_at(m, resolvable(q)) - r.nominal_spectral_radius) / (to - nom);
    };
    if (nom + h <= spec.max) s.up = slope(nom + h);
    if (nom - h >= spec.min) s.down = slope(nom - h);
    s.value = s.up && s.down ? 0.5 * (*s.up + *s.down) : s.up ? *s.up : *s.down;
    s.smooth = !(s.up && s.down) ||
               std::abs(*s.up - *s.down) <= 0.1 * std::max(std::abs(*s.up), std::abs(*s.down)) + 1e-9;
    r.sensitivities.push_back(s);
  }
  Sensitivity delay;
  delay.error = "delay_samples";
  delay.unit = "samples";
  delay.available = m.plant.sample_time > 0.0;
  if (delay.available) {
    // Per sample: one more, or one fewer at the top of the key's range.
    const int top = static_cast<int>(simulation_parameter("model.delay_samples").max);
    PlantMismatch q = m.plant;
    const int step = m.plant.delay_samples < top ? 1 : -1;
    q.delay_samples += step;
    delay.value = (rho_at(m, q) - r.nominal_spectral_radius) / step;
    (step > 0 ? delay.up : delay.down) = delay.value;
    r.evaluations += 1;
  }
  r.sensitivities.push_back(delay);

  r.margin_scale_defined = contains(box, m.plant) && !box.is_point();
  if (r.margin_scale_defined) {
    auto stable = [&](double s) {
      const WorstCase w = worst_case(m, scaled_box(m.plant, box, s), o, true);
      r.evaluations += w.evaluations;
      return w.spectral_radius < 1.0;
    };
    double lo = 0.0, hi = o.scale_cap;
    if (!(r.nominal_spectral_radius < 1.0)) {
      hi = 0.0;  // not even the nominal plant converges
    } else if (stable(hi)) {
      lo = hi;
      r.margin_scale_capped = true;
    } else {
      if (hi > 1.0) (stable(1.0) ? lo : hi) = 1.0;  // the box itself decides the first bracket
      // Bisection steps to the tolerance, for the progress lines.
      const long steps = static_cast<long>(
          std::ceil(std::log2(std::max(2.0, (hi - lo) / (o.scale_tolerance * std::max(1.0, lo))))));
      long step = 0;
      while (hi - lo > o.scale_tolerance * std::max(1.0, lo)) {
        const double mid = 0.5 * (lo + hi);
        if (o.progress) {
          const long done = step++;
          o.progress("margin scale", done, std::max(steps, done + 1));
        }
        if (stable(mid))
          lo = mid;
        else
          hi = mid;
      }
    }
    r.margin_scale = lo;
    r.margin_box = scaled_box(m.plant, box, r.margin_scale);
    // Which ranges the key ranges clipped: the scaled range without the clip, against the box.
    for (const ContinuousError& e : kContinuous) {
      const double nom = m.plant.*e.field;
      const auto [lo_in, hi_in] = box.*e.range;
      const auto [lo_out, hi_out] = r.margin_box.*e.range;
      if (lo_out != nom + r.margin_scale * (lo_in - nom) || hi_out != nom + r.margin_scale * (hi_in - nom)) {
        r.margin_box_clipped.push_back(e.name);
      }
    }
    const double delay = m.plant.delay_samples, scale = r.margin_scale;
    if (r.margin_box.delay_samples.first != std::floor(delay + scale * (box.delay_samples.first - delay)) ||
        r.margin_box.delay_samples.second != std::ceil(delay + scale * (box.delay_samples.second - delay))) {
      r.margin_box_clipped.push_back("delay_samples");
    }
  }
  return r;
}

const std::vector<std::string>& plant_error_names() {
  static const std::vector<std::string> names{"mass_error", "height_error", "actuation_lag", "delay_samples"};
  return names;
}

PlantMismatch with_error(PlantMismatch p, const std::string& error, double value) {
  for (const ContinuousError& e : kContinuous) {
    if (error == e.name) {
      p.*e.field = value;
      return p;
    }
  }
  if (error != "delay_samples") throw InputError("error", "unknown plant error '" + error + "'");
  p.delay_samples = static_cast<int>(std::lround(value));
  return p;
}

double error_value(const PlantMismatch& p, const std::string& error) {
  for (const ContinuousError& e : kContinuous) {
    if (error == e.name) return p.*e.field;
  }
  if (error != "delay_samples") throw InputError("error", "unknown plant error '" + error + "'");
  return p.delay_samples;
}

Tolerance tolerance(const IterationModel& m, const std::string& error, double direction, int scan,
                    double tol) {
  validate(m);
  require_int_in_range("scan", scan, 2, 100000);
  Tolerance out{error, direction >= 0.0 ? 1.0 : -1.0};
  const ParameterSpec& spec = simulation_parameter("model." + error);
  const bool whole = error == "delay_samples";
  const double nominal = error_value(m.plant, error);
  const double end = out.direction > 0 ? spec.max : spec.min;
  auto unstable = [&](double v) { return !(rho_at(m, with_error(m.plant, error, v)) < 1.0); };
  if (unstable(nominal)) {
    out.limit = nominal;
    out.within_range = true;
    return out;
  }
  if (whole) {
    for (int k = static_cast<int>(nominal) + 1; k <= static_cast<int>(end); ++k) {
      if (unstable(k)) {
        out.limit = k;
        out.within_range = true;
        return out;
      }
    }
    out.limit = end;
    return out;
  }
  double prev = nominal;
  for (int i = 1; i <= scan; ++i) {
    const double v = nominal + (end - nominal) * i / scan;
    if (unstable(v)) {
      double a = prev, b = v;  // stable at a, not at b
      while (std::abs(b - a) > tol * (spec.max - spec.min)) {
        const double mid = 0.5 * (a + b);
        (unstable(mid) ? b : a) = mid;
      }
      out.limit = 0.5 * (a + b);
      out.within_range = true;
      return out;
    }
    prev = v;
  }
  out.limit = end;
  return out;
}

}  // namespace oilc

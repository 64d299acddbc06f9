#include "analysis/gain_tuning.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <sstream>
#include <stdexcept>

#include "analysis/gain_check.h"
#include "analysis/spectrum_routes.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "model/option_table.h"

namespace oilc {

const std::vector<ParameterSpec>& tuning_option_table() {
  using namespace parameter_specs;
  static const TuningSpec d;
  const auto range = [](double lo, double hi) { return default_text(lo) + ":" + default_text(hi); };
  static const std::vector<ParameterSpec> table = {
      choice("tune", kTunedGainChoices, "kl, kf-ds or both"),
      choice("axis", kTunedAxisChoices,
             "whose k_l to tune: both (together), sagittal or lateral (the other axis keeps the gains file's "
             "k_l; the objective is that axis alone unless k_f in DS is tuned too)"),
      text("kl_range", range(d.kl_lo, d.kl_hi),
           "search range FROM:TO of k_l, inside the range of learning.kl_lateral (learning.kl_sagittal with "
           "--axis sagittal)"),
      text("kf_ds_range", range(d.kf_ds_lo, d.kf_ds_hi),
           "search range FROM:TO of k_f in DS, inside learning.kf_ds's range"),
      integer("max_evaluations", d.max_evaluations, 10, 100000, "objective evaluations (--objective rho)"),
  };
  return table;
}

void set_tuned(TuningSpec& s, const std::string& tune, const std::string& axis, const std::string& tune_name,
               const std::string& axis_name) {
  choice_index(tune_name, tune, kTunedGainChoices);
  choice_index(axis_name, axis, kTunedAxisChoices);
  s.tune_kl = tune != "kf-ds";
  s.tune_kf_ds = tune != "kl";
  s.axes = axis == "sagittal"  ? TunedAxes::kSagittal
           : axis == "lateral" ? TunedAxes::kLateral
                               : TunedAxes::kBoth;
}

EvaluationBudget evaluation_budget(int max_evaluations) {
  EvaluationBudget b;
  b.global = std::max(10, max_evaluations * 3 / 4);
  b.local = std::max(10, max_evaluations / 4);
  return b;
}

IterationModel tuning_model(const TuningSpec& s, double t_iter, double kl, double kf_ds) {
  IterationModel m = s.base;
  m.t_iter = t_iter;
  m.n = static_cast<int>(std::lround(t_iter / s.dt_ilc));
  if (s.tune_kl && s.axes != TunedAxes::kLateral) m.kl_sagittal = kl;
  if (s.tune_kl && s.axes != TunedAxes::kSagittal) m.kl_lateral = kl;
  m.kf_ds = kf_ds;
  return m;
}

std::string objective_axis(const TuningSpec& s) {
  // Turning couples the axes: the objective is the plane's.
  if (s.tune_kf_ds || s.axes == TunedAxes::kBoth || s.base.turn_angle != 0.0) return "";
  return s.axes == TunedAxes::kSagittal ? "sagittal" : "lateral";
}

double worst_case_radius(const TuningSpec& s, double kl, double kf_ds, std::vector<double>* per, bool full) {
  double worst = 0.0;
  if (per) per->clear();
  const std::string axis = objective_axis(s);
  for (double t : s.t_iters) {
    IterationModel m = tuning_model(s, t, kl, kf_ds);
    if (!axis.empty()) m = axis_model(m, axis);
    const double r = s.box ? worst_case(m, *s.box, s.robust, !full).spectral_radius : spectral_radius_of(m);
    worst = std::max(worst, r);
    if (per) per->push_back(r);
  }
  return worst;
}

namespace {

// `v` rounded to kPastedDigits significant digits, as printed.
double pasted(double v) {
  std::ostringstream os;
  os.precision(kPastedDigits);
  os << v;
  return std::stod(os.str());
}

// Every axis of the result at one timing, worst over the box (the full search): each axis's
// rho, and the plane's (their maximum, or the coupled plane's own).
struct AxesAt {
  std::vector<AxisRadius> axes;
  double plane = 0.0;
};
AxesAt axes_at(const TuningSpec& s, const IterationModel& m) {
  AxesAt out;
  if (s.box) {
    const WorstCase w = worst_case(m, *s.box, s.robust);
    for (const AxisWorstCase& a : w.axes) out.axes.push_back({a.axis, a.kl, a.spectral_radius});
    out.plane = w.spectral_radius;
  } else {
    out.axes = axis_radii(m);
    out.plane = out.axes.empty() ? spectral_radius_of(m) : 0.0;
    for (const AxisRadius& a : out.axes) out.plane = std::max(out.plane, a.spectral_radius);
  }
  return out;
}

// A search range FROM:TO of `option` must lie inside the range of the gains-file key it tunes
// (the spec in gain_file_parameters() is the one home of that range).
void require_range_within_key(const std::string& option, double lo, double hi, const std::string& key) {
  const ParameterSpec* spec = nullptr;
  for (const ParameterSpec& k : gain_file_parameters()) {
    if (k.key == key) spec = &k;
  }
  if (spec == nullptr) throw std::logic_error("tune: no gains-file key " + key);
  require_finite(option, lo);
  require_finite(option, hi);
  std::ostringstream got;
  got.precision(12);
  got << lo << ":" << hi;
  if (!(lo < hi)) throw InputError(option, "needs FROM < TO, got " + got.str());
  if (lo < spec->min || hi > spec->max) {
    throw InputError(option,
                     "must lie within " + spec->allowed() + " (the range of " + key + "), got " + got.str());
  }
}

}  // namespace

void validate(const TuningSpec& s, bool evaluate) {
  if (s.t_iters.empty()) throw InputError("--t-iter", "needs at least one iteration duration");
  require_positive("dt-ilc", s.dt_ilc, "s");
  for (double t : s.t_iters) {
    require_positive("--t-iter", t, "s");
    require_whole_multiple("--t-iter", t, s.dt_ilc, std::to_string(t) + " s is not a multiple of dt_ILC");
  }
  if (!s.tune_kl && !s.tune_kf_ds) throw InputError("tune", "nothing to tune");
  if (!s.tune_kl && s.axes != TunedAxes::kBoth)
    throw InputError("--axis", "names whose k_l is tuned: it needs --tune kl or both");
  require_range_within_key("--kl-range", s.kl_lo, s.kl_hi,
                           s.axes == TunedAxes::kSagittal ? "learning.kl_sagittal" : "learning.kl_lateral");
  require_range_within_key("--kf-ds-range", s.kf_ds_lo, s.kf_ds_hi, "learning.kf_ds");
  require_option_value(option_row(tuning_option_table(), "max_evaluations"), s.max_evaluations,
                       "--max-evaluations");
  if (!evaluate) return;
  // Every timing must be computable at the start point before NLopt runs: an exception inside
  // the objective would reach the caller as NLopt's "invalid argument" (InputError is an
  // std::invalid_argument), naming nothing the user typed.
  {
    const double kl0 = s.tune_kl ? 0.5 * (s.kl_lo + s.kl_hi) : s.base.kl_lateral;
    const double kf0 = s.tune_kf_ds ? 0.5 * (s.kf_ds_lo + s.kf_ds_hi) : s.base.kf_ds;
    auto not_evaluable = [&](double t) {
      std::ostringstream os;
      os.precision(12);
      os << "T_iter = " << t << " s (n = " << std::lround(t / s.dt_ilc)
         << " waypoints) cannot be evaluated: ";
      return os.str();
    };
    for (double t : s.t_iters) {
      TuningSpec one = s;
      one.t_iters = {t};
      try {
        worst_case_radius(one, kl0, kf0);
      } catch (const InputError& e) {
        throw InputError("--t-iter",
                         not_evaluable(t) + std::string(e.what()).substr(e.parameter().size() + 2));
      } catch (const ResourceLimitError& e) {
        throw ResourceLimitError("--t-iter", not_evaluable(t) + e.reason());
      }
    }
  }
}

TuningResult tune_gains(const TuningSpec& s) {
  validate(s);
  std::vector<double> lo, hi, x;
  if (s.tune_kl) {
    lo.push_back(s.kl_lo);
    hi.push_back(s.kl_hi);
    x.push_back(0.5 * (s.kl_lo + s.kl_hi));
  }
  if (s.tune_kf_ds) {
    lo.push_back(s.kf_ds_lo);
    hi.push_back(s.kf_ds_hi);
    x.push_back(0.5 * (s.kf_ds_lo + s.kf_ds_hi));
  }
  TuningResult out;
  struct Context {
    const TuningSpec* spec;
    int* evaluations;
    std::exception_ptr error;  // an exception of the objective, rethrown after NLopt stops
  } ctx{&s, &out.evaluations, nullptr};
  auto unpack = [&s](const std::vector<double>& v, double& kl, double& kf_ds) {
    size_t i = 0;
    kl = s.tune_kl ? v[i++] : s.base.kl_lateral;
    kf_ds = s.tune_kf_ds ? v[i] : s.base.kf_ds;
  };
  auto objective = [](const std::vector<double>& v, std::vector<double>& /*grad*/, void* data) {
    auto* c = static_cast<Context*>(data);
    ++*c->evaluations;
    size_t i = 0;
    const double kl = c->spec->tune_kl ? v[i++] : c->spec->base.kl_lateral;
    const double kf_ds = c->spec->tune_kf_ds ? v[i] : c->spec->base.kf_ds;
    try {
      const double r = worst_case_radius(*c->spec, kl, kf_ds);
      if (c->spec->progress)
        c->spec->progress("evaluations", *c->evaluations,
                          evaluation_budget(c->spec->max_evaluations).total());
      return r;
    } catch (...) {
      c->error = std::current_exception();
      throw nlopt::forced_stop();
    }
  };
  const unsigned dim = static_cast<unsigned>(x.size());
  // Global search over the box, then a local polish from its best point.
  nlopt::opt global(nlopt::GN_DIRECT_L, dim);
  global.set_lower_bounds(lo);
  global.set_upper_bounds(hi);
  global.set_min_objective(objective, &ctx);
  global.set_maxeval(evaluation_budget(s.max_evaluations).global);
  global.set_xtol_abs(1e-4);
  double best = 0.0;
  try {
    global.optimize(x, best);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    throw NumericalError("NLopt DIRECT-L stopped");
  } catch (const std::exception& e) {
    throw NumericalError(std::string("NLopt DIRECT-L failed: ") + e.what());
  }
  nlopt::opt local(nlopt::LN_BOBYQA, dim);
  local.set_lower_bounds(lo);
  local.set_upper_bounds(hi);
  local.set_min_objective(objective, &ctx);
  local.set_maxeval(evaluation_budget(s.max_evaluations).local);
  local.set_xtol_abs(1e-7);
  try {
    local.optimize(x, best);
  } catch (const nlopt::roundoff_limited&) {
    // BOBYQA stops when rounding limits progress: x is still its best point.
  } catch (const nlopt::forced_stop&) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    throw NumericalError("NLopt BOBYQA stopped");
  } catch (const std::exception& e) {
    throw NumericalError(std::string("NLopt BOBYQA failed: ") + e.what());
  }
  unpack(x, out.kl, out.kf_ds);
  // The gains as printed, so that pasting them reproduces every number of the result.
  if (s.tune_kl) out.kl = pasted(out.kl);
  if (s.tune_kf_ds) out.kf_ds = pasted(out.kf_ds);
  // Every axis at every timing by the full search; the objective is the tuned axis's value, or
  // the plane's when the tuned gains move both axes.
  const std::string axis = objective_axis(s);
  for (double t : s.t_iters) {
    const IterationModel m = tuning_model(s, t, out.kl, out.kf_ds);
    const AxesAt at = axes_at(s, m);
    double objective = at.plane;
    for (const AxisRadius& a : at.axes) {
      if (a.axis == axis) objective = a.spectral_radius;
    }
    out.rho_per_t_iter.push_back(objective);
    out.worst_rho = std::max(out.worst_rho, objective);
    out.all_axes_rho = std::max(out.all_axes_rho, at.plane);
    for (const AxisRadius& a : at.axes) {
      auto same = std::find_if(out.axes.begin(), out.axes.end(),
                               [&](const AxisRadius& b) { return b.axis == a.axis; });
      if (same == out.axes.end()) {
        out.axes.push_back(a);
      } else {
        same->spectral_radius = std::max(same->spectral_radius, a.spectral_radius);
      }
    }
  }
  double deciding = -1.0;  // a tie goes to the first axis, sagittal
  for (const AxisRadius& a : out.axes) {
    if (a.spectral_radius > deciding) {
      deciding = a.spectral_radius;
      out.deciding_axis = a.axis;
    }
  }
  // The optimum of the search need not converge (the range or the timings allow no stable
  // gain): the verdict of oilc eig at each timing of the nominal plant, marginal included.
  for (double t : s.t_iters) {
    // Of the objective's loop: an untuned axis that is marginal is the note of oilc tune's output,
    // not a failure of the search.
    IterationModel m = tuning_model(s, t, out.kl, out.kf_ds);
    if (!axis.empty()) m = axis_model(m, axis);
    out.marginal = out.marginal || spectral_radius_estimate(m).marginal;
  }
  out.converges = out.worst_rho < 1.0 && !out.marginal;
  out.algorithm = "NLopt DIRECT-L + BOBYQA";
  return out;
}

}  // namespace oilc

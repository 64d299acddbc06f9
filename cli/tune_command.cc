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
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_tune(CLI::App& app) {
  // The defaults are the library's (TuningSpec, ParetoSpec and the choice lists' first entries).
  static const TuningSpec tuning;
  static const ParetoSpec front;
  const auto range_text = [](double lo, double hi) {
    std::ostringstream s;
    s << lo << ":" << hi;
    return s.str();
  };
  struct Opts {
    std::string gains, t_iters, tune, axis, kl_range, kf_ds_range;
    int max_evaluations = 0;
    bool json = false, force = false, quiet = false;
    std::string objective, convergence, output;
    double noise_sigma = 0.0;
    int points = 0, refine = 0;
    ModelOptions plant;  // only the plant flags: they override the gains file's keys
  };
  auto o = std::make_shared<Opts>();
  o->tune = kTunedGainChoices[0];
  o->axis = kTunedAxisChoices[0];
  o->kl_range = range_text(tuning.kl_lo, tuning.kl_hi);
  o->kf_ds_range = range_text(tuning.kf_ds_lo, tuning.kf_ds_hi);
  o->max_evaluations = tuning.max_evaluations;
  o->objective = kTuneObjectiveChoices[0];
  o->convergence = kConvergenceChoices[0];
  o->noise_sigma = front.noise_sigma;
  o->points = front.points;
  o->refine = front.refine;
  app.add_option("--gains", o->gains, "gains YAML (as for check): timing, model, fixed gains")->required();
  app.add_option("--t-iter", o->t_iters, "iteration durations to cover, a list [s] (default: the file's)");
  app.add_option("--tune", o->tune, "kl, kf-ds or both")
      ->check(CLI::IsMember(kTunedGainChoices))
      ->capture_default_str();
  app.add_option("--axis", o->axis,
                 "whose k_l to tune: both (together), sagittal or lateral (the other axis keeps the gains "
                 "file's k_l; the objective is that axis alone unless k_f in DS is tuned too)")
      ->check(CLI::IsMember(kTunedAxisChoices))
      ->capture_default_str();
  app.add_option("--kl-range", o->kl_range,
                 "search range FROM:TO of k_l, inside the range of learning.kl_lateral (learning.kl_sagittal "
                 "with --axis sagittal)")
      ->capture_default_str();
  app.add_option("--kf-ds-range", o->kf_ds_range,
                 "search range FROM:TO of k_f in DS, inside learning.kf_ds's range")
      ->capture_default_str();
  app.add_option("--max-evaluations", o->max_evaluations, "objective evaluations (--objective rho)")
      ->capture_default_str();
  app.add_option("--objective", o->objective,
                 "rho: the gains of the smallest worst-case rho (NLopt); pareto: the front of convergence "
                 "against noise over a grid")
      ->check(CLI::IsMember(kTuneObjectiveChoices))
      ->capture_default_str();
  app.add_option("--convergence", o->convergence,
                 "pareto: the convergence objective, rho (worst-case spectral radius) or iterations "
                 "(to reduce a repetitive error 10-fold)")
      ->check(CLI::IsMember(kConvergenceChoices))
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
  add_plant_options(app, o->plant, true);
  add_force_option(app, o->force);
  return [o, &app]() {
    const bool pareto = o->objective == "pareto";
    // Each option of one objective is refused with the other, by name.
    for (const char* flag : {"--convergence", "--noise-sigma", "--points", "--refine", "--output"}) {
      if (!pareto && app.count(flag) > 0) throw InputError(flag, "applies to --objective pareto only");
    }
    for (const char* flag : {"--max-evaluations", "--axis"}) {
      if (pareto && app.count(flag) > 0) throw InputError(flag, "applies to --objective rho only");
    }
    const GainsFile gains = load_gains_file(app, o->gains);
    const ParameterSet& p = gains.keys;
    const auto& renamed = gains.renamed;
    TuningSpec s;
    s.base = with_flag_names(renamed, [&] { return gain_file_model(p); });
    s.dt_ilc = p.real("walking.dt_ilc");
    s.t_iters =
        o->t_iters.empty() ? std::vector<double>{s.base.t_iter} : parse_values("--t-iter", o->t_iters).values;
    set_tuned(s, o->tune, o->axis);
    std::tie(s.kl_lo, s.kl_hi) = parse_range("--kl-range", o->kl_range);
    std::tie(s.kf_ds_lo, s.kf_ds_hi) = parse_range("--kf-ds-range", o->kf_ds_range);
    s.max_evaluations = o->max_evaluations;
    s.box = with_flag_names(renamed, [&] { return gain_file_uncertainty(p, s.base.plant); });
    // Progress lines on stderr (sweeps/progress.h) for the stages the tuning reports.
    auto progress = std::make_shared<StagedProgress>(std::cerr, "oilc tune", !o->quiet);
    s.progress = [progress](const std::string& stage, long done, long total) {
      progress->update(stage, done, total);
    };
    if (pareto) {
      ParetoSpec f;
      f.tuning = s;
      f.noise_sigma = o->noise_sigma;
      f.points = o->points;
      f.refine = o->refine;
      f.convergence = parse_convergence("--convergence", o->convergence);
      validate_front_options(f);
      validate(s, false);  // the ranges before the estimate (which assumes them)
      if (!o->output.empty()) check_output_pair(o->output);
      require_feasible(tuning_cost(s, &f), "--points", o->force, estimate_log(o->quiet), "oilc tune");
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
    // The cost grows with the timings and with the evaluations (each over the box's quick grid).
    require_feasible(tuning_cost(s), s.t_iters.size() > 1 ? "--t-iter" : "--max-evaluations", o->force,
                     estimate_log(o->quiet), "oilc tune");
    const TuningResult r = tune_gains(s);
    progress->finish();
    if (o->json) {
      std::cout << tune_json(s, r).dump(2) << "\n";
    } else {
      print_tune(std::cout, s, r);
    }
    // Gains that do not converge are no answer: exit 1 like a failed check.
    return r.converges ? 0 : 1;
  };
}

}  // namespace oilc::cli

#include "sweeps/tune_run.h"

#include <tuple>

#include "io/atomic_file.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "sweeps/grid.h"
#include "sweeps/work_cost.h"

namespace oilc {
namespace {

std::ostream& nowhere() {
  static std::ostream none(nullptr);  // a stream without a buffer writes nothing
  return none;
}

}  // namespace

const std::vector<ParameterSpec>& tune_option_table() {
  static const std::vector<ParameterSpec> table = [] {
    using namespace parameter_specs;
    std::vector<ParameterSpec> t = {
        text("t_iter", "", "iteration durations to cover, a list [s] (default: the file's)")};
    for (const auto* part : {&tuning_option_table(), &pareto_option_table()})
      t.insert(t.end(), part->begin(), part->end());
    t.push_back(path("output", "pareto: CSV of every gain evaluated (and a JSON sidecar)"));
    return t;
  }();
  return table;
}

TuneRun run_tune(const TuneRequest& q) {
  const FrontEnd fe = q.front_end;
  const auto name = [fe](const std::string& key) { return option_name(fe, key); };
  choice_index(name("objective"), q.objective, kTuneObjectiveChoices);
  TuneRun run;
  run.pareto = q.objective == "pareto";
  // Each option of one objective is refused with the other, by name.
  static const std::vector<std::string> pareto_only = {"convergence", "noise_sigma", "points", "refine",
                                                       "output"};
  static const std::vector<std::string> rho_only = {"max_evaluations", "axis"};
  for (const std::string& key : run.pareto ? rho_only : pareto_only) {
    if (q.given.count(key) > 0) {
      throw InputError(
          name(key),
          "applies to " + option_setting(fe, "objective", run.pareto ? "rho" : "pareto") + " only");
    }
  }
  const ParameterSet& p = q.gains;
  TuningSpec& s = run.tuning;
  s.base = with_option_names(q.renamed, [&] { return gain_file_model(p); });
  s.dt_ilc = p.real("walking.dt_ilc");
  s.t_iters =
      q.t_iter.empty() ? std::vector<double>{s.base.t_iter} : parse_values(name("t_iter"), q.t_iter).values;
  set_tuned(s, q.tune, q.axis, name("tune"), name("axis"));
  std::tie(s.kl_lo, s.kl_hi) = q.kl_range;
  std::tie(s.kf_ds_lo, s.kf_ds_hi) = q.kf_ds_range;
  s.max_evaluations = q.max_evaluations;
  s.box = with_option_names(q.renamed, [&] { return gain_file_uncertainty(p, s.base.plant); });
  s.progress = q.progress;
  std::ostream& log = q.estimate != nullptr ? *q.estimate : nowhere();
  if (run.pareto) {
    ParetoSpec& f = run.front;
    f.tuning = s;
    f.noise_sigma = q.noise_sigma;
    f.points = q.points;
    f.refine = q.refine;
    f.convergence = parse_convergence(name("convergence"), q.convergence);
    validate_front_options(f);
    validate(s, false);  // the ranges before the estimate (which assumes them)
    if (!q.output.empty()) {
      check_output_pair(q.output, name("output"));
      refuse_output_over_input({q.output, q.output + ".json"}, {q.gains_path}, name("output"));
    }
    require_feasible(tuning_cost(s, &f), name("points"), q.force, log, q.label);
    run.front_result = pareto_front(f);
    return run;
  }
  // The cost grows with the timings and with the evaluations (each over the box's quick grid);
  // the ranges first (the estimate assumes them).
  validate(s, false);
  require_feasible(tuning_cost(s), name(s.t_iters.size() > 1 ? "t_iter" : "max_evaluations"), q.force, log,
                   q.label);
  run.result = tune_gains(s);
  return run;
}

}  // namespace oilc

#include <algorithm>
#include <iostream>
#include <string>
#include <utility>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "model/errors.h"
#include "reports/sweep_output.h"
#include "sweeps/locus.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_locus(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string over = kLocusParameterChoices[0], method = spectrum_method_names()[0], output;
    double from = LocusSpec{}.from, to = LocusSpec{}.to;
    int steps = LocusSpec{}.steps;
    bool json = false, quiet = false, force = false;
  };
  auto o = std::make_shared<Opts>();
  o->model.kf = defaults::kForgettingFactor;  // the locus of Figure 3.8 (k_f = 1)
  add_model_options(app, o->model);
  app.add_option("--over", o->over, "parameter: kl, kf or t_iter")
      ->check(CLI::IsMember(kLocusParameterChoices))
      ->capture_default_str();
  app.add_option("--from", o->from, "first value")->capture_default_str();
  app.add_option("--to", o->to, "last value")->capture_default_str();
  app.add_option("--steps", o->steps, "values, both ends included")->capture_default_str();
  add_method_option(app, o->method);
  app.add_option("--output", o->output, "CSV of every branch (and a JSON sidecar)");
  app.add_flag("--json", o->json, "print the crossings as JSON");
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_force_option(app, o->force);
  return [o, &app]() {
    LocusSpec s;
    s.base = o->model.model();
    s.over = parse_locus_parameter("--over", o->over);
    s.from = o->from;
    s.to = o->to;
    s.steps = o->steps;
    s.method = parse_method(o->method);
    s.progress = !o->quiet;
    // The ends are typed as --from and --to, whatever parameter they set.
    if (!(s.to > s.from)) {
      throw InputError("--from", "must be below --to, got --from " + std::to_string(s.from) + " --to " +
                                     std::to_string(s.to));
    }
    // An end that is no valid value of the swept parameter names --from or --to; an error of
    // another option (--mass-error 5) names that option.
    const std::vector<std::string> swept =
        s.over == LocusParameter::kLearningGain       ? std::vector<std::string>{"--kl"}
        : s.over == LocusParameter::kForgettingFactor ? std::vector<std::string>{"--kf", "--kf-ds"}
                                                      : std::vector<std::string>{"--t-iter"};
    for (const auto& [flag, value] : {std::pair<const char*, double>{"--from", s.from}, {"--to", s.to}}) {
      try {
        validate(locus_model(s, value));
      } catch (const InputError& e) {
        const InputError typed = as_typed(e, &app);
        if (std::find(swept.begin(), swept.end(), typed.parameter()) == swept.end()) throw typed;
        throw InputError(flag, std::string(e.what()));
      }
    }
    if (!o->output.empty()) check_output_pair(o->output);
    require_feasible(locus_cost(s, !o->output.empty()), "--steps", o->force, estimate_log(o->quiet),
                     "oilc locus");
    // The estimate counts one spectrum per step; the step halvings are counted as they come.
    const bool force = o->force;
    s.on_work = [s, force](long spectra, int steps_done) {
      require_locus_feasible(s, spectra, steps_done, force);
    };
    const LocusResult r = compute_locus(s);
    if (!o->output.empty()) write_locus_csv(s, r, o->output);
    if (o->json) {
      std::cout << locus_json(s, r).dump(2) << "\n";
    } else {
      print_locus(std::cout, s, r);
    }
    return 0;
  };
}

}  // namespace oilc::cli

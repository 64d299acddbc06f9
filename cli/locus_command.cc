#include <iostream>
#include <optional>

#include "analysis/gain_check.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "model/errors.h"
#include "model/parameters.h"
#include "reports/sweep_output.h"
#include "sweeps/sweep.h"

namespace oilc::cli {

Action add_locus(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string over = "kl", method = "auto", output;
    double from = -1.2, to = 2.2;
    int steps = 341;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  o->model.kf = 1.0;
  add_model_options(app, o->model);
  app.add_option("--over", o->over, "parameter: kl, kf or t_iter")
      ->check(CLI::IsMember({"kl", "kf", "t_iter"}))->capture_default_str();
  app.add_option("--from", o->from, "first value")->capture_default_str();
  app.add_option("--to", o->to, "last value")->capture_default_str();
  app.add_option("--steps", o->steps, "values, both ends included")->capture_default_str();
  add_method_option(app, o->method);
  app.add_option("--output", o->output, "CSV of every branch (and a JSON sidecar)");
  app.add_flag("--json", o->json, "print the crossings as JSON");
  return [o]() {
    LocusSpec s;
    s.base = o->model.model();
    s.over = o->over == "kl" ? LocusParameter::kLearningGain
             : o->over == "kf" ? LocusParameter::kForgettingFactor
                               : LocusParameter::kIterationDuration;
    s.from = o->from;
    s.to = o->to;
    s.steps = o->steps;
    s.method = parse_method(o->method);
    if (!o->output.empty()) check_output_pair(o->output);
    const LocusResult r = compute_locus(s);
    if (!o->output.empty()) write_locus_csv(s, r, o->output);
    if (o->json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& c : r.crossings) {
        j.push_back({{"parameter", c.parameter}, {"eigenvalue", {c.eigenvalue.real(), c.eigenvalue.imag()}}, {"leaving", c.leaving}});
      }
      std::cout << nlohmann::json{{"crossings", j}, {"method", r.method}}.dump(2) << "\n";
    } else {
      print_locus(std::cout, s, r);
    }
    return 0;
  };
}

}  // namespace oilc::cli

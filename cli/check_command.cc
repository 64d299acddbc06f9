#include <iostream>

#include "analysis/gain_check.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/gain_check_output.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_check(CLI::App& app) {
  struct Opts {
    std::string gains;
    CheckOptions check;
    bool no_norms = false, json = false, force = false;
    ModelOptions plant;  // only the plant flags: they override the gains file's keys
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "YAML file with walking:, model:, learning: (and uncertainty:) keys")
      ->required();
  app.add_option("--margin", o->check.margin, "pass only if rho <= 1 - margin (the worst case with a box)")
      ->capture_default_str();
  app.add_flag("--no-norms", o->no_norms,
               "skip ||A||_2 and the transient peak of the nominal spectrum (the verdict does not use them)");
  app.add_option("--max-power", o->check.max_power, "powers A^k searched for the transient peak")
      ->check(CLI::Range(1, kMaxPowerLimit))
      ->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  add_plant_options(app, o->plant, true);
  add_force_option(app, o->force);
  return [o, &app]() {
    const GainsFile gains = load_gains_file(app, o->gains);
    const ParameterSet& p = gains.keys;
    const auto& renamed = gains.renamed;
    const GainVerdict v = with_flag_names(renamed, [&] {
      // The iteration's size comes from walking.dt_ilc; a refusal where the eigenvalues alone fit
      // names the transient search's powers instead.
      o->check.norms = !o->no_norms;
      if (app.count("--max-power") > 0 && !o->check.norms)
        throw InputError("--max-power", "sets the transient search, which --no-norms skips");
      require_spectrum_feasible(gain_file_model(p), o->check.method, o->check.norms, o->check.max_power,
                                "walking.dt_ilc", o->force, "oilc check");
      return check_gains(p, o->check);
    });
    if (o->json) {
      std::cout << check_json(v).dump(2) << "\n";
    } else {
      print_check(std::cout, v);
    }
    return v.pass ? 0 : 1;
  };
}

}  // namespace oilc::cli

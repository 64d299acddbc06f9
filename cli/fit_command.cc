// oilc fit: the DCM stage (b, d) and the plant stage (kappa, lag, delay, d) of a log, and the
// uncertainty block for `oilc check --gains`.
#include <iostream>
#include <optional>

#include "analysis/log_fit.h"
#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "reports/fit_output.h"

namespace oilc::cli {

Action add_fit(CLI::App& app) {
  struct Opts {
    std::string log, stage = kDefaultFitStage, uncertainty_out;
    double b_initial = defaults::kTimeConstant, b = PlantFitOptions{}.b, from = PlantFitOptions{}.from,
           to = PlantFitOptions{}.to;
    double sigmas = kDefaultUncertaintySigmas;
    int max_delay = PlantFitOptions{}.max_delay;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--log", o->log,
                 "CSV with t, v_c_x, v_c_y, xi_x, xi_y (and x_x, x_y for the plant stage), "
                 "as written by oilc simulate --trajectory-csv")
      ->required();
  app.add_option("--stage", o->stage,
                 "dcm (b and d), plant (kappa, lag, delay, d with the model's b) or both")
      ->check(CLI::IsMember(kFitStageChoices))
      ->capture_default_str();
  app.add_option("--b-initial", o->b_initial, "DCM stage: initial guess of b [s]")->capture_default_str();
  app.add_option("--b", o->b, "plant stage: the model's (controller's) b [s]")->capture_default_str();
  app.add_option("--max-delay", o->max_delay, "plant stage: delays tried, 0..K [control samples]")
      ->capture_default_str();
  app.add_option("--from", o->from, "first time used [s]");
  app.add_option("--to", o->to, "last time used [s]");
  app.add_option("--uncertainty-out", o->uncertainty_out,
                 "write the plant fit as an uncertainty: block for a gains file (YAML)");
  app.add_option("--sigmas", o->sigmas, "width of that block in standard deviations")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  return [o, &app]() {
    const bool dcm_stage = o->stage != "plant", plant_stage = o->stage != "dcm";
    // The width of the uncertainty block: refused when out of range, and when there is no block.
    require_in_range("--sigmas", o->sigmas, 0.0, kMaxUncertaintySigmas);
    if (app.count("--sigmas") > 0 && o->uncertainty_out.empty()) {
      throw InputError("--sigmas", "sets the width of the --uncertainty-out block; give --uncertainty-out");
    }
    if (!o->uncertainty_out.empty()) {
      if (!plant_stage)
        throw InputError("--uncertainty-out", "needs the plant stage (--stage plant or both)");
      resolve_output_path(o->uncertainty_out, "--uncertainty-out");  // refuse before the work
    }
    const DcmLog log = read_dcm_log(o->log);
    std::optional<DcmFit> dcm;
    std::optional<PlantFit> plant;
    if (dcm_stage) dcm = fit_dcm_model(log, o->b_initial, o->from, o->to);
    if (plant_stage) {
      PlantFitOptions po;
      po.b = o->b;
      po.from = o->from;
      po.to = o->to;
      po.max_delay = o->max_delay;
      plant = fit_plant_model(log, po);
    }
    if (!o->uncertainty_out.empty()) {
      const UncertaintyBox box = uncertainty_from_fit(*plant, o->sigmas);
      write_file_atomically(
          o->uncertainty_out,
          [&](std::ostream& os) { write_uncertainty_yaml(os, box, *plant, o->log, o->sigmas); },
          "--uncertainty-out");
    }
    if (o->json) {
      std::cout << fit_json(dcm, plant).dump(2) << "\n";
    } else {
      print_fit(std::cout, dcm, plant);
      if (!o->uncertainty_out.empty())
        std::cout << "  uncertainty block written to " << o->uncertainty_out << "\n";
    }
    return 0;
  };
}

}  // namespace oilc::cli

#include <iostream>

#include "analysis/frequency.h"
#include "analysis/spectrum_routes.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "reports/frequency_output.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_frequency(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    int points = kDefaultFrequencyPoints;
    bool json = false, force = false;
    std::string output;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  app.add_option("--points", o->points, "angles theta on [0, pi] of the Bode / Nyquist data")
      ->check(CLI::Range(2, kMaxFrequencyPoints))
      ->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object (the summary, no samples)");
  app.add_option("--output", o->output, "CSV of the samples (+ JSON sidecar FILE.json, e.g. h.csv.json)");
  add_force_option(app, o->force);
  return [o]() {
    if (!o->output.empty()) check_output_pair(o->output, "--output");
    const IterationModel m = o->model.model();
    // The exact rho beside H costs what `oilc eig --no-norms` costs: refused alike when it is long.
    require_spectrum_feasible(m, SpectrumMethod::kAuto, false, 0, "--waypoints", o->force, "oilc frequency");
    const FrequencyResponse r = frequency_response(m, o->points);
    const RadiusEstimate rho = spectral_radius_estimate(m);
    if (!o->output.empty()) write_frequency_csv(o->output, m, r, rho);
    if (o->json) {
      std::cout << frequency_json(m, r, rho).dump(2) << "\n";
    } else {
      print_frequency(std::cout, m, r, rho);
    }
    return 0;
  };
}

}  // namespace oilc::cli

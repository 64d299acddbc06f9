#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "model/parameters.h"
#include "reports/simulation_output.h"
#include "sweeps/progress.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_simulate(CLI::App& app) {
  struct Opts {
    std::string config;
    std::vector<std::string> sets;
    bool json = false;
    std::string trajectory_csv;
    int decimation = 1;
    bool force = false;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--config", o->config, "YAML file of configuration keys (see `oilc keys`)");
  app.add_option("--set", o->sets, "KEY=VALUE, overrides the file; repeatable");
  app.add_flag("--json", o->json, "print one JSON object instead of the summary");
  app.add_option("--trajectory-csv", o->trajectory_csv, "write the sampled trajectories here");
  app.add_option("--decimation", o->decimation, "keep every k-th sample in the CSV")
      ->check(CLI::Range(1, 1000000));
  add_force_option(app, o->force);
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  return [o]() {
    ParameterSet p;
    if (!o->config.empty()) p.load_yaml(o->config, "--config", true);  // empty: every default
    for (const auto& s : o->sets) p.set_assignment(s);
    SimulationOptions opt;
    opt.record_trajectory = !o->trajectory_csv.empty();
    opt.trajectory_decimation = o->decimation;
    const SimulationConfig config = to_simulation_config(p);
    require_feasible(simulation_cost(config, opt), "walk.iterations", o->force, estimate_log(o->quiet),
                     "oilc simulate");
    std::unique_ptr<Progress> progress;  // made at the first call, when the run's length is known
    if (!o->quiet) {
      opt.progress = [&progress](long done, long total) {
        if (!progress)
          progress = std::make_unique<Progress>(std::cerr, "oilc simulate (control ticks)", total, true);
        progress->set_done(done);
      };
    }
    const SimulationResult r = simulate(config, opt);
    if (progress) progress->finish();
    if (!o->trajectory_csv.empty()) {
      write_file_atomically(
          o->trajectory_csv, [&](std::ostream& os) { write_trajectory_csv(os, r); }, "--trajectory-csv");
    }
    if (o->json) {
      std::cout << simulation_json(p, r).dump(2) << "\n";
    } else {
      print_simulation_summary(std::cout, p, r);
    }
    return 0;
  };
}

Action add_keys(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  app.add_flag("--markdown", *markdown, "print the table as Markdown (docs/configuration.md)");
  return [markdown]() {
    const auto& specs = simulation_parameters();
    if (*markdown) {
      std::cout << "| key | default | allowed | meaning |\n|---|---|---|---|\n";
      for (const auto& s : specs) {
        std::cout << "| `" << s.key << "` | " << s.default_value << (s.unit.empty() ? "" : " " + s.unit)
                  << " | " << s.allowed() << " | " << s.description << " |\n";
      }
    } else {
      for (const auto& s : specs) {
        std::cout << s.key << " = " << s.default_value << (s.unit.empty() ? "" : " " + s.unit) << "   ("
                  << s.allowed() << ")  " << s.description << "\n";
      }
    }
    return 0;
  };
}

}  // namespace oilc::cli

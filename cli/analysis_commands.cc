#include <iostream>

#include "analysis/identification.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/defaults.h"
#include "reports/analysis_output.h"

namespace oilc::cli {

Action add_eig(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string method = "auto";
    bool json = false;
    bool no_norms = false;
    int max_power = 400;
    int list = 10;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  add_method_option(app, o->method);
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--no-norms", o->no_norms, "skip ||A||_2 and the transient peak (no dense matrix)");
  app.add_option("--max-power", o->max_power, "powers A^k searched for the transient peak")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--list", o->list, "eigenvalues listed in the text output")->capture_default_str();
  return [o]() {
    const IterationModel m = o->model.model();
    SpectrumOptions so;
    so.method = parse_method(o->method);
    so.norms = !o->no_norms;
    so.max_power = o->max_power;
    const SpectrumReport r = analyse_spectrum(m, so);
    if (o->json) {
      std::cout << spectrum_json(m, r).dump(2) << "\n";
    } else {
      print_spectrum(std::cout, m, r, o->list);
    }
    return 0;
  };
}

Action add_fixed_point(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    double force = defaults::kLateralForce;
    double mass = defaults::kMass;
    double sim_dt = 1e-4;
    bool no_simulation = false;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  o->model.waypoints = 1;
  add_model_options(app, o->model);
  app.add_option("--force-lateral", o->force, "constant lateral force on the CoM [N]")->capture_default_str();
  app.add_option("--mass", o->mass, "robot mass [kg]")->capture_default_str();
  app.add_option("--sim-dt", o->sim_dt, "largest simulation step [s]")->capture_default_str();
  app.add_flag("--no-simulation", o->no_simulation, "skip the closed-loop route");
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const IterationModel m = o->model.model();
    const FixedPointComparison c = compare_fixed_points(m, o->force, o->mass, !o->no_simulation, o->sim_dt);
    if (o->json) {
      std::cout << fixed_point_json(m, o->force, o->mass, c).dump(2) << "\n";
    } else {
      print_fixed_points(std::cout, m, o->force, c);
    }
    return 0;
  };
}

}  // namespace oilc::cli

#include "bench/bench.h"

namespace oilc::cli {

Action add_bench(CLI::App& app) {
  struct Opts {
    BenchOptions bench;
    bool json = false, no_numpy = false;
  };
  auto o = std::make_shared<Opts>();
  o->bench.numpy_script = std::string(OILC_SOURCE_DIR) + "/bench/numpy_eigvals.py";
  app.add_flag("--quick", o->bench.quick, "smaller sizes (200 x 200 map, fewer configurations)");
  app.add_flag("--json", o->json, "print the figures as JSON after the table");
  app.add_option("--python", o->bench.python, "Python with numpy for the numpy comparison")->capture_default_str();
  app.add_option("--numpy-script", o->bench.numpy_script, "bench/numpy_eigvals.py")->capture_default_str();
  app.add_flag("--no-numpy", o->no_numpy, "skip the numpy comparison");
  app.add_option("--threads", o->bench.threads, "threads for the map (0 = all cores)")->capture_default_str();
  return [o]() {
    BenchOptions b = o->bench;
    if (o->no_numpy) b.numpy_script.clear();
    const nlohmann::json j = run_benchmarks(b, std::cout);
    if (o->json) std::cout << j.dump(2) << "\n";
    return 0;
  };
}

}  // namespace oilc::cli

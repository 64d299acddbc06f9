#include <iostream>

#include "bench/bench.h"
#include "cli/commands.h"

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
  app.add_option("--python", o->bench.python, "Python with numpy for the numpy comparison")
      ->capture_default_str();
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

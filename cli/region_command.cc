#include <cmath>
#include <iostream>

#include "analysis/gain_check.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/errors.h"
#include "model/parameters.h"
#include "reports/sweep_output.h"
#include "sweeps/grid.h"
#include "sweeps/region.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

Action add_region(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    RegionSpec spec;
    std::string output, robust, shard;
    bool json = false, quiet = false, force = false;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model, false);
  app.add_option("--robust", o->robust,
                 "YAML with an uncertainty: block (a gains file): map the worst case over its box (only that "
                 "block is read: the model comes from the flags)");
  app.add_option("--kf", o->spec.kf, "k_f grid FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--kl", o->spec.kl, "k_l grid FROM:TO:STEP or list")->capture_default_str();
  app.add_option("--output", o->output, "CSV of the map (and a JSON sidecar)");
  CLI::Option* shard = app.add_option(
      "--shard", o->shard, "I/N: compute the I-th of N parts of the cells (0-based); oilc merge joins them");
  app.add_option("--threads", o->spec.threads, "worker threads (0 = all cores)")->capture_default_str();
  app.add_flag("--json", o->json, "print the summary as JSON")->excludes(shard);
  app.add_flag("--quiet", o->quiet, "no progress lines on stderr");
  add_force_option(app, o->force);
  return [o]() {
    RegionSpec s = o->spec;
    s.base = o->model.model();
    s.progress = !o->quiet;
    if (!o->robust.empty()) {
      ParameterSet p(gain_file_parameters());
      load_yaml_file(p, o->robust, "--robust", false);
      s.box = gain_file_uncertainty(p, s.base.plant, false);
      if (!s.box) throw InputError("--robust", "'" + o->robust + "' has no uncertainty: block");
      // The map's model comes from the flags: say which of the file's settings it does not use.
      std::string unused;
      for (const ParameterSpec& k : p.specs()) {
        const bool swept = k.key == "learning.kf_ss" || k.key == "learning.kl_sagittal" ||
                           k.key == "learning.kl_lateral";  // the map's axes
        if (k.key.rfind("uncertainty.", 0) != 0 && !swept && !p.is_default(k.key))
          unused += (unused.empty() ? "" : ", ") + k.key;
      }
      if (!unused.empty() && !o->quiet) {
        std::cerr << "oilc: note: --robust reads only the uncertainty: block of '" << o->robust
                  << "'; the map's model comes from the flags, so these settings of the file are not used: "
                  << unused << " (give them as flags, `oilc region --help`)\n";
      }
      if (s.box->delay_samples.second > 0 && !(s.base.plant.sample_time > 0.0)) {
        throw InputError(
            "--robust",
            "'" + o->robust + "' has a delay range (uncertainty.delay_samples): it needs --sample-time > 0");
      }
    }
    if (!o->shard.empty()) {
      parse_shard(o->shard, s.shard_index, s.shard_count);
      s.sharded = true;
      if (o->output.empty())
        throw InputError("--shard", "a shard is a file for oilc merge: give --output FILE.csv");
    }
    if (!o->output.empty()) {
      check_output_pair(o->output);
      refuse_output_over_input({o->output, o->output + ".json"}, {o->robust});
    }
    require_feasible(region_cost(s, !o->output.empty()), "--kl", o->force, estimate_log(o->quiet),
                     "oilc region");
    const RegionMap map = compute_region(s);
    if (!o->output.empty()) write_region_csv(s, map, o->output);
    if (s.sharded) {
      const ShardRange r = region_shard(s, map);
      std::cerr << "oilc region: shard " << s.shard_index << "/" << s.shard_count << ", cells [" << r.begin
                << ", " << r.end << ") of " << map.cells << " -> " << o->output << "\n";
    } else if (o->json)
      std::cout << region_json(s, map).dump(2) << "\n";
    else
      print_region(std::cout, s, map);
    return 0;
  };
}

}  // namespace oilc::cli

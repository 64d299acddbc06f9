#include <iostream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/log_fit.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/errors.h"
#include "sweeps/grid.h"

namespace oilc::cli {

Action add_tune(CLI::App& app) {
  struct Opts {
    std::string gains, t_iters, tune = "kl", kl_range = "0.05:2.5", kf_ds_range = "0.3:1";
    int max_evaluations = 200;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  app.add_option("--gains", o->gains, "gains YAML (as for check): timing, model, fixed gains")->required();
  app.add_option("--t-iter", o->t_iters, "iteration durations to cover, a list [s] (default: the file's)");
  app.add_option("--tune", o->tune, "kl, kf-ds or both")->check(CLI::IsMember({"kl", "kf-ds", "both"}))
      ->capture_default_str();
  app.add_option("--kl-range", o->kl_range, "search range FROM:TO of k_l, inside learning.kl_lateral's range")->capture_default_str();
  app.add_option("--kf-ds-range", o->kf_ds_range, "search range FROM:TO of k_f in DS, inside learning.kf_ds's range")->capture_default_str();
  app.add_option("--max-evaluations", o->max_evaluations, "objective evaluations")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    ParameterSet p(gain_file_parameters());
    p.load_yaml(o->gains, "--gains", false);  // an empty gains file names no gains
    TuningSpec s;
    s.base = gain_file_model(p);
    s.dt_ilc = p.real("walking.dt_ilc");
    s.t_iters = o->t_iters.empty() ? std::vector<double>{s.base.t_iter} : parse_values("--t-iter", o->t_iters).values;
    s.tune_kl = o->tune != "kf-ds";
    s.tune_kf_ds = o->tune != "kl";
    std::tie(s.kl_lo, s.kl_hi) = parse_range("--kl-range", o->kl_range);
    std::tie(s.kf_ds_lo, s.kf_ds_hi) = parse_range("--kf-ds-range", o->kf_ds_range);
    s.max_evaluations = o->max_evaluations;
    s.box = gain_file_uncertainty(p, s.base.plant);
    const TuningResult r = tune_gains(s);
    if (o->json) {
      std::cout << nlohmann::json{{"kl", r.kl}, {"kf_ds", r.kf_ds}, {"worst_spectral_radius", r.worst_rho},
                                  {"t_iter", s.t_iters}, {"spectral_radius_per_t_iter", r.rho_per_t_iter},
                                  {"evaluations", r.evaluations}, {"algorithm", r.algorithm},
                                  {"over_uncertainty_box", s.box.has_value()}}.dump(2)
                << "\n";
    } else {
      std::cout << "oilc tune (" << r.algorithm << ", " << r.evaluations << " evaluations): k_l = " << r.kl
                << ", k_f in DS = " << r.kf_ds << ", k_f in SS = " << s.base.kf_ss << "\n";
      for (size_t i = 0; i < s.t_iters.size(); ++i) {
        std::cout << "  T_iter = " << s.t_iters[i] << " s: rho = " << r.rho_per_t_iter[i] << "\n";
      }
      std::cout << "  worst-case rho = " << r.worst_rho
                << (s.box ? " (over the timings and the gains file's uncertainty box)" : "") << "\n";
    }
    return 0;
  };
}

}  // namespace oilc::cli

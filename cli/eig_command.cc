#include <iostream>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "reports/analysis_output.h"
#include "reports/noise_output.h"

namespace oilc::cli {

Action add_eig(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::string method = "auto";
    bool json = false;
    bool no_norms = false;
    bool force = false;
    int max_power = 400;
    int list = 10;
  };
  auto o = std::make_shared<Opts>();
  add_model_options(app, o->model);
  add_method_option(app, o->method);
  app.add_flag("--json", o->json, "print one JSON object");
  app.add_flag("--no-norms", o->no_norms, "skip ||A||_2 and the transient peak (no dense matrix)");
  app.add_option("--max-power", o->max_power, "powers A^k searched for the transient peak")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--list", o->list, "eigenvalues listed in the text output")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  add_force_option(app, o->force);
  return [o]() {
    const IterationModel m = o->model.model();
    SpectrumOptions so;
    so.method = parse_method(o->method);
    so.norms = !o->no_norms;
    so.max_power = o->max_power;
    require_spectrum_feasible(m, so.method, so.norms, so.max_power, "--waypoints", o->force, "oilc eig",
                              "--no-norms skips ||A||_2 and the transient peak, --method auto takes the "
                              "polynomial route where it applies");
    const SpectrumReport r = analyse_spectrum(m, so);
    if (o->json) {
      nlohmann::json j = spectrum_json(m, r);
      // The physical transient figures (m per m, dt_ILC-invariant; docs/lifted-model.md), lateral axis.
      // (Skipped above 2000 waypoints: each iteration examined costs two n^3 products; and with
      // the Q-filter, which they do not model yet: null.)
      const bool metrics =
          r.norm2 && r.spectral_radius < 1.0 && m.turn_angle == 0.0 && m.n <= 2000 && m.q_filter == 0;
      TransientMetricOptions learned;
      learned.start_on_learned_reference = true;
      j["transient_metrics"] =
          metrics ? transient_metrics_json(transient_metrics(m)) : nlohmann::json(nullptr);
      j["transient_metrics_on_learned_reference"] =
          metrics ? transient_metrics_json(transient_metrics(m, learned)) : nlohmann::json(nullptr);
      // How far rho sits from |k_f - k_l| to first order in e^{-T_iter/b} (docs/lifted-model.md).
      const bool shift = polynomial_route_applies(m) && !m.needs_plane() && m.kf_ss != m.kl_lateral;
      j["rho_shift"] =
          shift ? nlohmann::json{{"first_order_spectral_radius",
                                  first_order_spectral_radius(m.n, m.t_iter, m.b, m.kxi, m.kf_ss,
                                                              m.kl_lateral)},
                                 {"continuum_spectral_radius",
                                  continuum_spectral_radius(m.t_iter, m.b, m.kxi, m.kf_ss, m.kl_lateral)},
                                 {"shift_parameter",
                                  rho_shift_parameter(m.t_iter, m.b, m.kxi, m.kf_ss, m.kl_lateral)}}
                : nlohmann::json(nullptr);
      std::cout << j.dump(2) << "\n";
    } else {
      print_spectrum(std::cout, m, r, o->list);
    }
    return 0;
  };
}

}  // namespace oilc::cli

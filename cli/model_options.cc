#include "cli/model_options.h"

#include <cmath>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc::cli {

IterationModel ModelOptions::model() const {
  IterationModel m;
  m.n = waypoints;
  m.t_iter = t_iter;
  m.b = b;
  m.kxi = kxi;
  m.kf_ss = kf;
  m.kf_ds = std::isnan(kf_ds) ? kf : kf_ds;
  m.kl_lateral = kl;
  m.kl_sagittal = std::isnan(kl_sagittal) ? kl : kl_sagittal;
  m.turn_angle = turn_angle_deg * M_PI / 180.0;
  m.ds_share = ds_share;
  m.planar = planar;
  m.mode = mode == "commanded" ? ErrorSignal::kCommanded : ErrorSignal::kMeasured;
  m.terminal = terminal == "printed" ? TerminalAnchor::kPrinted : TerminalAnchor::kAnalysis;
  return m;
}

void add_model_options(CLI::App& app, ModelOptions& o, bool with_gains) {
  app.add_option("--waypoints", o.waypoints, "waypoints per iteration n = T_iter / dt_ILC")->capture_default_str();
  app.add_option("--t-iter", o.t_iter, "iteration duration T_iter = 2 (T_SS + T_DS) [s]")->capture_default_str();
  if (with_gains) {
    app.add_option("--kf", o.kf, "forgetting factor k_f (in SS when --kf-ds is given)")->capture_default_str();
    app.add_option("--kl", o.kl, "learning gain k_l (lateral when --kl-sagittal is given)")->capture_default_str();
  }
  app.add_option("--b", o.b, "DCM time constant b [s]")->capture_default_str();
  app.add_option("--kxi", o.kxi, "DCM controller gain k_xi [1/s]")->capture_default_str();
  app.add_option("--mode", o.mode, "learn from the measured or the commanded VRP error")
      ->check(CLI::IsMember({"measured", "commanded"}))
      ->capture_default_str();
  app.add_option("--terminal", o.terminal, "learned-DCM anchor: analysis or Algorithm 1 as printed")
      ->check(CLI::IsMember({"analysis", "printed"}))
      ->capture_default_str();
  app.add_option("--kf-ds", o.kf_ds, "forgetting factor in DS (varying k_f, Section 4.1.1)");
  app.add_option("--kl-sagittal", o.kl_sagittal, "sagittal learning gain (planar model)");
  app.add_option("--turn-angle", o.turn_angle_deg, "Delta alpha per iteration [deg] (planar model)")
      ->capture_default_str();
  app.add_option("--ds-share", o.ds_share, "T_DS / (T_SS + T_DS) for the SS/DS pattern")->capture_default_str();
  app.add_flag("--planar", o.planar, "model both axes even with equal gains and no turning");
}

void add_method_option(CLI::App& app, std::string& method) {
  app.add_option("--method", method, "spectrum route: auto, dense (Eigen) or poly (four-term polynomial)")
      ->check(CLI::IsMember({"auto", "dense", "poly"}))
      ->capture_default_str();
}

SpectrumMethod parse_method(const std::string& method) {
  if (method == "dense") return SpectrumMethod::kDense;
  if (method == "poly") return SpectrumMethod::kPolynomial;
  return SpectrumMethod::kAuto;
}

std::pair<double, double> parse_range(const std::string& name, const std::string& text) {
  const auto c = text.find(':');
  if (c == std::string::npos) throw InputError(name, "expected FROM:TO, got '" + text + "'");
  return {parse_real(name, text.substr(0, c)), parse_real(name, text.substr(c + 1))};
}

}  // namespace oilc::cli

#include <iostream>
#include <optional>
#include <sstream>

#include "analysis/frequency.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "model/errors.h"
#include "reports/frequency_output.h"
#include "reports/sweep_output.h"
#include "sweeps/boundary.h"

namespace oilc::cli {

Action add_boundary(CLI::App& app) {
  struct Opts {
    ModelOptions model;
    std::optional<double> kf, kl;
    std::string range;
    bool critical = false, json = false, certificate = false;
    std::string t_range;
    double tolerance = kDefaultBoundaryTolerance;
  };
  auto o = std::make_shared<Opts>();
  const auto range_text = [](const double(&r)[2]) {
    std::ostringstream s;
    s << r[0] << ":" << r[1];
    return s.str();
  };
  o->range = range_text(kDefaultGainSearchRange);
  o->t_range = range_text(kDefaultCriticalTIterRange);
  add_model_options(app, o->model, false);
  add_optional_real(app, "--kf", o->kf, "fix k_f and find the stable k_l intervals");
  add_optional_real(app, "--kl", o->kl, "fix k_l and find the stable k_f intervals");
  CLI::Option* range =
      app.add_option("--range", o->range, "search range FROM:TO of the free gain")->capture_default_str();
  CLI::Option* critical =
      app.add_flag("--critical-t-iter", o->critical, "with --kf and --kl: T_iter where rho crosses 1");
  // Each range belongs to one mode: given in the other, it would be ignored, bad value or not.
  app.add_option("--t-range", o->t_range, "search range FROM:TO of T_iter [s] (with --critical-t-iter)")
      ->capture_default_str()
      ->needs(critical);
  range->excludes(critical);
  app.add_option("--tolerance", o->tolerance, "accuracy of the ends")->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object");
  CLI::Option* certificate = app.add_flag(
      "--certificate", o->certificate,
      "with --kf: also the k_l intervals the small-gain condition max |H| < 1 certifies (docs/frequency.md)");
  certificate->excludes(critical);
  return [o]() {
    IterationModel m = o->model.model();
    const bool has_kf = o->kf.has_value(), has_kl = o->kl.has_value();
    if (has_kf) m.kf_ss = m.kf_ds = *o->kf;
    if (o->model.kf_ds) m.kf_ds = *o->model.kf_ds;
    if (has_kl) m.kl_lateral = m.kl_sagittal = *o->kl;
    if (o->model.kl_sagittal) m.kl_sagittal = *o->model.kl_sagittal;
    if (o->critical) {
      if (!has_kf || !has_kl) throw InputError("--critical-t-iter", "needs both --kf and --kl");
      const auto [lo, hi] = parse_range("--t-range", o->t_range);
      if (!(lo > 0.0))
        throw InputError("--t-range", "needs FROM > 0 s (a duration), got '" + o->t_range + "'");
      if (!(hi > lo)) throw InputError("--t-range", "needs FROM < TO, got '" + o->t_range + "'");
      const CriticalDuration c = critical_iteration_duration(m, lo, hi, 600, o->tolerance);
      if (o->json)
        std::cout << critical_json(m, c).dump(2) << "\n";
      else
        print_critical(std::cout, m, c);
      return 0;
    }
    if (has_kf == has_kl) throw InputError("--kf/--kl", "give exactly one of them (the other is free)");
    const FreeGain free = has_kf ? FreeGain::kLearningGain : FreeGain::kForgettingFactor;
    const auto [lo, hi] = parse_range("--range", o->range);
    if (!(hi > lo)) throw InputError("--range", "needs FROM < TO, got '" + o->range + "'");
    // The model's own errors name their flags; an end of the range that is no valid gain names --range.
    validate(m);
    for (const double g : {lo, hi}) {
      try {
        validate(with_free_gain(m, free, g));
      } catch (const InputError& e) {
        throw InputError("--range", "an end of '" + o->range + "' is not a valid " +
                                        (free == FreeGain::kLearningGain ? "k_l" : "k_f") + ": " +
                                        e.reason());
      }
    }
    if (o->certificate && !has_kf)
      throw InputError("--certificate", "needs --kf (the certificate's free gain is k_l)");
    std::vector<CertifiedInterval> certified;  // first: it refuses what it does not cover at once
    if (o->certificate) certified = certified_learning_gain_intervals(m, lo, hi, o->tolerance);
    StabilityIntervals s;
    try {
      s = stability_intervals(m, free, lo, hi, o->tolerance);
    } catch (const NumericalError& e) {
      // The spectra's advice of --method dense is for oilc eig: boundary has no such option.
      const std::string what = e.what(), advice = "run it explicitly with --method dense";
      const auto at = what.find(advice);
      if (at == std::string::npos) throw;
      throw NumericalError(what.substr(0, at) +
                           "oilc boundary does not take --method (it would need that dense solve at each "
                           "of its scan points); check single gains with oilc eig --method dense");
    }
    if (o->certificate) require_certified_inside_exact(certified, s);
    if (o->json) {
      nlohmann::json j = intervals_json(m, free, s);
      if (o->certificate) j["certified_intervals"] = certified_intervals_json(certified);
      std::cout << j.dump(2) << "\n";
    } else {
      print_intervals(std::cout, m, free, s);
      if (o->certificate) print_certified_intervals(std::cout, certified);
    }
    return 0;
  };
}

}  // namespace oilc::cli

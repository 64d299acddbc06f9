#include "cli/model_options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "analysis/gain_check.h"
#include "analysis/spectrum_routes.h"
#include "io/input_file.h"
#include "model/choice_names.h"
#include "sweeps/work_cost.h"

namespace oilc::cli {

void add_model_options(CLI::App& app, ModelOptions& o, bool with_gains, bool with_scalars) {
  if (with_scalars) {
    app.add_option("--waypoints", o.waypoints, "waypoints per iteration n = T_iter / dt_ILC")
        ->capture_default_str();
    app.add_option("--t-iter", o.t_iter, "iteration duration T_iter = 2 (T_SS + T_DS) [s]")
        ->capture_default_str();
  }
  if (with_gains) {
    app.add_option("--kf", o.kf, "forgetting factor k_f (in SS when --kf-ds is given)")
        ->capture_default_str();
    app.add_option("--kl", o.kl, "learning gain k_l (lateral when --kl-sagittal is given)")
        ->capture_default_str();
  }
  if (with_scalars) {
    app.add_option("--b", o.b, "DCM time constant b [s]")->capture_default_str();
    app.add_option("--kxi", o.kxi, "DCM controller gain k_xi [1/s]")->capture_default_str();
  }
  app.add_option("--mode", o.mode, "learn from the measured or the commanded VRP error")
      ->check(CLI::IsMember(error_signal_names()))
      ->capture_default_str();
  app.add_option("--terminal", o.terminal, "learned-DCM anchor: analysis or Algorithm 1 as printed")
      ->check(CLI::IsMember(terminal_anchor_names()))
      ->capture_default_str();
  add_optional_real(app, "--kf-ds", o.kf_ds, "forgetting factor in DS (varying k_f, Section 4.1.1)");
  add_optional_real(app, "--kl-sagittal", o.kl_sagittal, "sagittal learning gain (planar model)");
  app.add_option("--turn-angle", o.turn_angle_deg, "Delta alpha per iteration [deg] (planar model)")
      ->capture_default_str();
  app.add_option("--ds-share", o.ds_share, "T_DS / (T_SS + T_DS) for the SS/DS pattern")
      ->capture_default_str();
  app.add_flag("--planar", o.planar, "model both axes even with equal gains and no turning");
  app.add_option("--q-filter", o.q_filter,
                 "Q-filter half-width w [waypoints]: k_f scales the binomial average of 2w+1 offsets; "
                 "0 off (" +
                     simulation_parameter("learning.q_filter").allowed() + ", below --waypoints)")
      ->capture_default_str();
  add_plant_options(app, o);
}

void add_plant_options(CLI::App& app, ModelOptions& o, bool over_gains_file) {
  // Over a gains file a flag left out keeps the file's value: --help says so instead of the
  // built-in default, which would not apply.
  const auto by_default = [over_gains_file](CLI::Option* opt) {
    if (over_gains_file) {
      opt->description(opt->get_description() + " (default: the gains file's value, else the built-in one)");
    } else {
      opt->capture_default_str();
    }
    return opt;
  };
  auto range = [](const char* key) {
    const ParameterSpec& s = simulation_parameter(key);
    return " (" + s.allowed() + ")";
  };
  by_default(app.add_option("--mass-error", o.mass_error,
                            "plant: true mass / model mass - 1" + range("model.mass_error")));
  by_default(app.add_option("--height-error", o.height_error,
                            "plant: CoM height estimate error [m]" + range("model.height_error")));
  by_default(
      app.add_option("--actuation-lag", o.actuation_lag,
                     "plant: first-order lag of the contact force [s]" + range("model.actuation_lag")));
  by_default(app.add_option("--delay-samples", o.delay_samples,
                            "plant: pure delay of the contact force [control samples]" +
                                range("model.delay_samples") +
                                (over_gains_file ? "; needs a control period (--sample-time or the file's "
                                                   "control.sample_time)"
                                                 : "; needs --sample-time")));
  by_default(app.add_option("--measurement", o.measurement, "the learner's VRP measurement")
                 ->check(CLI::IsMember(measurement_names())));
  CLI::Option* lowpass =
      by_default(app.add_option("--lowpass-cutoff", o.lowpass_cutoff,
                                "dcm-model low-pass cutoff [Hz]" + range("measurement.lowpass_cutoff")));
  // The cutoff of the dcm-model filters means nothing for another measurement: refused, not
  // ignored. With a gains file the file may set the measurement (apply_plant_flags checks then).
  app.parse_complete_callback([&app, &o, lowpass]() {
    if (lowpass->count() > 0 && o.measurement != "dcm-model" &&
        app.get_option_no_throw("--gains") == nullptr) {
      throw CLI::ValidationError(
          "--lowpass-cutoff",
          "sets the filters of --measurement dcm-model; the measurement is " + o.measurement);
    }
  });
  by_default(app.add_option("--sample-time", o.sample_time,
                            "control period dt_s of the sampled loop [s]; 0 = continuous time"));
}

void add_method_option(CLI::App& app, std::string& method) {
  app.add_option("--method", method,
                 "spectrum route: auto, dense (Eigen), poly (the characteristic polynomial) or arnoldi "
                 "(matrix-free, the few largest eigenvalues)")
      ->check(CLI::IsMember(spectrum_method_names()))
      ->capture_default_str();
}

SpectrumMethod parse_method(const std::string& method) { return parse_spectrum_method("--method", method); }

CLI::Validator finite_number(bool integer) {
  return CLI::Validator(
      [integer](std::string& text) -> std::string {
        if (text.empty()) return "expected a number, got an empty value";
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        if (integer) {
          const long long v = std::strtoll(begin, &end, 10);
          if (end == begin || *end != '\0') return "expected a whole number, got '" + text + "'";
          if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
            return "must be a whole number in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
                   std::to_string(std::numeric_limits<int>::max()) + "], got '" + text + "'";
          }
          return "";
        }
        const double v = std::strtod(begin, &end);
        if (end == begin || *end != '\0') return "expected a number, got '" + text + "'";
        if (!std::isfinite(v) || errno == ERANGE) return "must be a finite number, got '" + text + "'";
        return "";
      },
      "");
}

CLI::Validator non_empty_text() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "expected a value, got an empty one" : "";
      },
      "");
}

void require_finite_numbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    if (type == "FLOAT") opt->check(finite_number(false));
    if (type == "INT" || type == "UINT") opt->check(finite_number(true));
    if (type.rfind("TEXT", 0) == 0) opt->check(non_empty_text());
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_finite_numbers(*sub);
}

namespace {

template <class T>
CLI::Option* add_row(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                     T& target) {
  const ParameterSpec& row = option_row(table, key);
  CLI::Option* opt = app.add_option(option_name(FrontEnd::kCommandLine, key), target, option_help(row));
  if (row.type == ParameterSpec::Type::kChoice) opt->check(CLI::IsMember(row.choices));
  if (row.type != ParameterSpec::Type::kPath) opt->capture_default_str();
  return opt;
}

}  // namespace

CLI::Option* add_table_option(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                              double& target) {
  return add_row(app, table, key, target);
}
CLI::Option* add_table_option(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                              int& target) {
  return add_row(app, table, key, target);
}
CLI::Option* add_table_option(CLI::App& app, const std::vector<ParameterSpec>& table, const std::string& key,
                              std::string& target) {
  return add_row(app, table, key, target);
}

std::set<std::string> given_options(const CLI::App& app, const std::vector<ParameterSpec>& table) {
  std::set<std::string> given;
  for (const ParameterSpec& row : table) {
    const CLI::Option* opt = app.get_option_no_throw(option_name(FrontEnd::kCommandLine, row.key));
    if (opt != nullptr && opt->count() > 0) given.insert(row.key);
  }
  return given;
}

CLI::Option* add_optional_real(CLI::App& app, const std::string& name, std::optional<double>& target,
                               const std::string& description) {
  return app.add_option_function<double>(
      name, [&target](const double& v) { target = v; }, description);
}

std::map<std::string, std::string> apply_plant_flags(const CLI::App& app, ParameterSet& p) {
  // The plant flags are the settings' names with '-' for '_' (gain_file_plant_keys).
  std::vector<PlantKeyValue> given;
  for (const auto& [name, key] : gain_file_plant_keys()) {
    std::string flag = "--" + name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    const CLI::Option* opt = app.get_option_no_throw(flag);
    if (opt == nullptr || opt->count() == 0) continue;
    given.push_back(
        {key, opt->results().back(), flag});  // the text as typed, checked against the key's range
  }
  return set_plant_keys(p, given);
}

void set_assignments(ParameterSet& p, const std::vector<std::string>& assignments,
                     const std::string& option) {
  for (const std::string& a : assignments) {
    try {
      p.set_assignment(a);
    } catch (const InputError& e) {
      if (e.parameter() != "--set") throw;
      throw InputError(option, std::string(e.what()).substr(e.parameter().size() + 2));
    }
  }
}

GainsFile load_gains_file(const CLI::App& app, const std::string& path) {
  GainsFile g{ParameterSet(gain_file_parameters()), {}};
  load_yaml_file(g.keys, path, "--gains", false);  // an empty gains file names no gains
  g.renamed = apply_plant_flags(app, g.keys);
  return g;
}

InputError as_typed(const InputError& e, const CLI::App* command,
                    const std::map<std::string, std::string>& renamed) {
  const std::string& name = e.parameter();
  const std::string message = std::string(e.what()).substr(name.size() + 2);
  if (const auto it = renamed.find(name); it != renamed.end()) return InputError(it->second, message);
  if (command == nullptr || name.empty() || name[0] == '-' || name.find('.') != std::string::npos) return e;
  // The library's spellings of a quantity a flag sets.
  static const std::map<std::string, std::string> aliases = {{"k_f", "--kf"},
                                                             {"k_l", "--kl"},
                                                             {"k_l,la", "--kl"},
                                                             {"k_l,sa", "--kl-sagittal"},
                                                             {"force", "--force-lateral"},
                                                             {"force_lateral", "--force-lateral"},
                                                             {"mass", "--mass"},
                                                             {"T", "--t"}};
  std::string flag = "--" + name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  if (const auto a = aliases.find(name); a != aliases.end()) flag = a->second;
  if (command->get_option_no_throw(flag) == nullptr) return e;
  return InputError(flag, message);
}

void add_force_option(CLI::App& app, bool& force) {
  app.add_flag("--force", force,
               "run work estimated beyond the time, memory or output limits (see docs/configuration.md)");
}

std::ostream& estimate_log(bool quiet) {
  static std::ostream nowhere(nullptr);  // a stream without a buffer writes nothing
  return quiet ? nowhere : std::cerr;
}

std::pair<double, double> parse_range(const std::string& name, const std::string& text) {
  const auto c = text.find(':');
  if (c == std::string::npos) throw InputError(name, "expected FROM:TO, got '" + text + "'");
  return {parse_real(name, text.substr(0, c)), parse_real(name, text.substr(c + 1))};
}

}  // namespace oilc::cli

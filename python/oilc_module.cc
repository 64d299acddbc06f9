// The compiled part of the Python module `oilc` (docs/python.md). Each function does what the
// matching `oilc` command does with the same library calls (cli/*_command.cc) and returns the
// command's JSON object as a dict, with the arrays as numpy arrays; python/oilc/__init__.py
// wraps the dicts into result objects. Keyword arguments are the command's options with '-'
// written '_'. An argument of the wrong type is a TypeError naming it; oilc::InputError becomes
// oilc.InputError (a ValueError) naming the argument as the Python caller wrote it;
// oilc::ResourceLimitError (the cost-estimate refusal that `force=True` overrides, and a matrix
// too large for the dense route) oilc.ResourceLimitError (a RuntimeError) with the same
// `parameter`; oilc::NumericalError oilc.NumericalError (a RuntimeError). defaults() gives the
// library's defaults and choice lists, from which python/oilc/__init__.py writes the signatures.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/fixed_point.h"
#include "analysis/frequency.h"
#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/identification.h"
#include "analysis/log_fit.h"
#include "analysis/model_settings.h"
#include "analysis/noise.h"
#include "analysis/pareto.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/option_table.h"
#include "model/parameters.h"
#include "model/simulation_config.h"
#include "oilc_version.h"
#include "reports/fit_output.h"
#include "reports/fixed_point_output.h"
#include "reports/frequency_output.h"
#include "reports/gain_check_output.h"
#include "reports/noise_output.h"
#include "reports/pareto_output.h"
#include "reports/simulation_output.h"
#include "reports/spectrum_output.h"
#include "reports/sweep_output.h"
#include "sweeps/boundary.h"
#include "sweeps/fit_run.h"
#include "sweeps/grid.h"
#include "sweeps/locus.h"
#include "sweeps/noise_run.h"
#include "sweeps/region.h"
#include "sweeps/sweep.h"
#include "sweeps/threads.h"
#include "sweeps/tune_run.h"
#include "sweeps/work_cost.h"

namespace py = pybind11;
using namespace oilc;

namespace {

// ---- JSON to Python -------------------------------------------------------------------------

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    default:
      return py::none();
  }
}

py::array_t<std::complex<double>> complex_array(const std::vector<Complex>& z) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(z.size()));
  auto w = a.mutable_unchecked<1>();
  for (size_t i = 0; i < z.size(); ++i) w(static_cast<py::ssize_t>(i)) = z[i];
  return a;
}

py::array_t<double> real_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  auto w = a.mutable_unchecked<1>();
  for (size_t i = 0; i < v.size(); ++i) w(static_cast<py::ssize_t>(i)) = v[i];
  return a;
}

// ---- Python arguments to the library's types ---------------------------------------------

// The Python name of a library parameter name: "--t-iter" and "t-iter" are `t_iter`.
std::string python_name(std::string name) {
  while (!name.empty() && name[0] == '-') name.erase(0, 1);
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  for (std::string::size_type p; (p = name.find("/_")) != std::string::npos;) name.erase(p + 1, 1);
  return name;
}

// A message's command-line flags as keyword arguments: "needs --sample-time > 0" reads
// "needs sample_time > 0".
std::string python_flags(const std::string& message) {
  std::string out;
  for (size_t i = 0; i < message.size(); ++i) {
    const bool flag = message.compare(i, 2, "--") == 0 && i + 2 < message.size() &&
                      std::islower(static_cast<unsigned char>(message[i + 2])) &&
                      (i == 0 || !std::isalnum(static_cast<unsigned char>(message[i - 1])));
    if (!flag) {
      out += message[i];
      continue;
    }
    size_t j = i + 2;
    std::string name;
    for (; j < message.size() && (std::isalnum(static_cast<unsigned char>(message[j])) || message[j] == '-');
         ++j) {
      name += message[j] == '-' ? '_' : message[j];
    }
    // The switches are keywords set to a value: --force is force=True, --no-norms norms=False.
    if (name == "force") name += "=True";
    if (name.rfind("no_", 0) == 0) name = name.substr(3) + "=False";
    out += name;
    i = j - 1;
  }
  return out;
}

double real_arg(const std::string& name, const py::handle& v) {
  // Numbers and numpy scalars (anything with __float__), but not True/False or text.
  if (py::isinstance<py::bool_>(v) || py::isinstance<py::str>(v) || !py::hasattr(v, "__float__")) {
    throw py::type_error(name + ": expected a number, got " + py::repr(v).cast<std::string>());
  }
  const double x = py::float_(py::reinterpret_borrow<py::object>(v));
  if (!std::isfinite(x))
    throw InputError(name, "must be a finite number, got " + py::repr(v).cast<std::string>());
  return x;
}

long integer_arg(const std::string& name, const py::handle& v) {
  const double x = real_arg(name, v);
  if (x != std::floor(x) || std::abs(x) > 2e9) {
    throw InputError(name, "expected a whole number, got " + py::repr(v).cast<std::string>());
  }
  return static_cast<long>(x);
}

bool bool_arg(const std::string& name, const py::handle& v) {
  if (!py::isinstance<py::bool_>(v))
    throw py::type_error(name + ": expected True or False, got " + py::repr(v).cast<std::string>());
  return v.cast<bool>();
}

std::string choice_arg(const std::string& name, const py::handle& v,
                       const std::vector<std::string>& choices) {
  std::string allowed;
  for (const auto& c : choices) allowed += (allowed.empty() ? "" : " | ") + c;
  if (!py::isinstance<py::str>(v))
    throw py::type_error(name + ": expected one of " + allowed + ", got " + py::repr(v).cast<std::string>());
  const std::string s = v.cast<std::string>();
  for (const auto& c : choices) {
    if (s == c) return s;
  }
  throw InputError(name, "expected one of " + allowed + ", got '" + s + "'");
}

// A number as the shortest text that reads back as the same double (Python's repr), so that
// a grid's text in a sidecar is the one the command line would have been given.
std::string number_text(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::int_>(v) && !py::isinstance<py::bool_>(v)) return py::str(v).cast<std::string>();
  return py::repr(py::float_(real_arg(name, v))).cast<std::string>();
}

// A number, a sequence of numbers or the CLI's "FROM:TO:STEP" / "a,b,c" text, as grid text.
std::string grid_arg(const std::string& name, const py::handle& v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::sequence>(v) || py::hasattr(v, "__array__")) {
    py::list l = py::list(py::iter(v));
    if (l.empty()) throw InputError(name, "expected at least one value");
    std::string out;
    for (size_t i = 0; i < l.size(); ++i) out += (i ? "," : "") + number_text(name, l[i]);
    return out;
  }
  return number_text(name, v);
}

// Keyword arguments, each taken once; unknown ones are a TypeError as for any Python function.
class Kwargs {
 public:
  Kwargs(const std::string& function, py::kwargs kw) : function_(function), kw_(std::move(kw)) {}
  bool has(const char* key) const { return kw_.contains(key) && !kw_[key].is_none(); }
  py::object take(const char* key) {
    used_.emplace_back(key);
    return kw_.contains(key) ? py::reinterpret_borrow<py::object>(kw_[key]) : py::none();
  }
  double real(const char* key, double def) {
    py::object v = take(key);
    return v.is_none() ? def : real_arg(key, v);
  }
  std::optional<double> optional_real(const char* key) {
    py::object v = take(key);
    if (v.is_none()) return std::nullopt;
    return real_arg(key, v);
  }
  long integer(const char* key, long def) {
    py::object v = take(key);
    return v.is_none() ? def : integer_arg(key, v);
  }
  bool flag(const char* key, bool def) {
    py::object v = take(key);
    return v.is_none() ? def : bool_arg(key, v);
  }
  std::string choice(const char* key, const std::string& def, const std::vector<std::string>& choices) {
    py::object v = take(key);
    return v.is_none() ? def : choice_arg(key, v, choices);
  }
  // A file to write: None is not given (""), an empty text is refused (as the commands refuse
  // `--output ''`).
  std::string output_path(const char* key) {
    const bool given = has(key);
    const std::string p = text(key, "");
    if (p.empty() && given) throw InputError(key, "is empty: give a file name, or None for no file");
    return p;
  }
  std::string text(const char* key, const std::string& def) {
    py::object v = take(key);
    if (v.is_none()) return def;
    if (!py::isinstance<py::str>(v))
      throw py::type_error(std::string(key) + ": expected a string, got " + py::repr(v).cast<std::string>());
    return v.cast<std::string>();
  }
  std::string grid(const char* key, const std::string& def) {
    py::object v = take(key);
    return v.is_none() ? def : grid_arg(key, v);
  }
  std::pair<double, double> range(const char* key, std::pair<double, double> def) {
    py::object v = take(key);
    if (v.is_none()) return def;
    if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
      throw py::type_error(std::string(key) + ": expected (FROM, TO), got " +
                           py::repr(v).cast<std::string>());
    if (py::len(v) != 2) throw InputError(key, "expected (FROM, TO), got " + py::repr(v).cast<std::string>());
    py::sequence s = v.cast<py::sequence>();
    return {real_arg(key, s[0]), real_arg(key, s[1])};
  }
  /// TypeError for every keyword not taken.
  void finish() const {
    for (auto item : kw_) {
      const std::string k = item.first.cast<std::string>();
      bool known = false;
      for (const auto& u : used_) known = known || u == k;
      if (!known) throw py::type_error(function_ + "() got an unexpected keyword argument '" + k + "'");
    }
  }

 private:
  std::string function_;
  py::kwargs kw_;
  std::vector<std::string> used_;
};

// The model options of `oilc eig` and the other model commands as keywords, with the CLI's
// defaults (ModelSettings). `with_gains` false leaves kf and kl to the
// caller. `with_axes` false leaves waypoints, t_iter, b and kxi to a sweep.
IterationModel model_from(Kwargs& a, bool with_gains, int default_waypoints = 240, bool with_axes = true) {
  ModelSettings m;  // the CLI's defaults; one mapping to the model for both (analysis/model_settings.h)
  if (with_axes) {
    m.waypoints = static_cast<int>(a.integer("waypoints", default_waypoints));
    m.t_iter = a.real("t_iter", m.t_iter);
    m.b = a.real("b", m.b);
    m.kxi = a.real("kxi", m.kxi);
  }
  if (with_gains) {
    m.kf = a.real("kf", m.kf);
    m.kl = a.real("kl", m.kl);
  }
  m.kf_ds = a.optional_real("kf_ds");
  m.kl_sagittal = a.optional_real("kl_sagittal");
  m.turn_angle_deg = a.real("turn_angle", m.turn_angle_deg);
  m.ds_share = a.real("ds_share", m.ds_share);
  m.planar = a.flag("planar", m.planar);
  m.q_filter = static_cast<int>(a.integer("q_filter", m.q_filter));
  m.mode = a.choice("mode", m.mode, error_signal_names());
  m.terminal = a.choice("terminal", m.terminal, terminal_anchor_names());
  m.mass_error = a.real("mass_error", m.mass_error);
  m.height_error = a.real("height_error", m.height_error);
  m.actuation_lag = a.real("actuation_lag", m.actuation_lag);
  m.delay_samples = static_cast<int>(a.integer("delay_samples", m.delay_samples));
  m.measurement = a.choice("measurement", m.measurement, measurement_names());
  m.lowpass_cutoff = a.real("lowpass_cutoff", m.lowpass_cutoff);
  m.sample_time = a.real("sample_time", m.sample_time);
  return to_iteration_model(m);
}

SpectrumMethod method_from(Kwargs& a) {
  return parse_spectrum_method("method",
                               a.choice("method", spectrum_method_names()[0], spectrum_method_names()));
}

// Where the cost estimates of the work the functions refuse would be printed: nowhere (a
// notebook reads the refusal, ResourceLimitError, and passes force=True).
std::ostream& no_log() {
  static std::ostream nowhere(nullptr);
  return nowhere;
}

// A configuration as nested dicts ({"walking": {"t_ss": 0.7}}) or dotted keys ({"walking.t_ss": 0.7})
// into a parameter set; each value is validated by the set (InputError naming the key).
std::string value_text(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::sequence>(v)) {  // an interval [lo, hi]
    std::string out;
    py::sequence s = v.cast<py::sequence>();
    for (size_t i = 0; i < s.size(); ++i) out += (i ? "," : "") + number_text(key, s[i]);
    return out;
  }
  return number_text(key, v);
}

void dict_assignments(const py::dict& d, const std::string& prefix,
                      std::vector<std::pair<std::string, std::string>>& out) {
  for (auto item : d) {
    if (!py::isinstance<py::str>(item.first))
      throw InputError(prefix.empty() ? "config" : prefix, "keys must be strings");
    const std::string key = prefix + item.first.cast<std::string>();
    if (py::isinstance<py::dict>(item.second)) {
      dict_assignments(item.second.cast<py::dict>(), key + ".", out);
    } else {
      out.emplace_back(key, value_text(key, item.second));
    }
  }
}

// A key and its old name with different values are refused, as in a file.
void set_from_dict(ParameterSet& p, const py::dict& d) {
  std::vector<std::pair<std::string, std::string>> assignments;
  dict_assignments(d, "", assignments);
  refuse_alias_conflicts(assignments, p.specs(), "the dict");
  for (const auto& [key, value] : assignments) p.set(key, value);
}

bool is_path(const py::handle& v) { return py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__"); }

std::string path_text(const py::handle& v) {
  return py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>();
}

// ---- the functions ------------------------------------------------------------------------

py::dict py_eig(py::kwargs kw) {
  Kwargs a("eig", kw);
  const IterationModel m = model_from(a, true);
  SpectrumOptions so;
  so.method = method_from(a);
  so.norms = a.flag("norms", true);
  so.max_power = static_cast<int>(a.integer("max_power", kDefaultMaxPower));
  require_int_in_range("max_power", so.max_power, 1, kMaxPowerLimit);
  const bool force = a.flag("force", false);
  a.finish();
  require_spectrum_feasible(m, so.method, so.norms, so.max_power, "waypoints", force, "oilc.eig");
  SpectrumReport r;
  EigenExtras extras;
  {
    py::gil_scoped_release unlocked;
    r = analyse_spectrum(m, so);
    extras = eigen_extras(m, r);  // what `oilc eig --json` adds: the transient figures, the rho shift
  }
  py::dict d = to_python(eig_json(m, r, extras));
  d["eigenvalues"] = complex_array(r.eigenvalues);
  d["spectral_radius_uncertainty"] = r.rho_uncertainty;
  d["marginal"] = r.marginal;
  return d;
}

Eigen::MatrixXd py_iteration_matrix(py::kwargs kw) {
  Kwargs a("iteration_matrix", kw);
  const IterationModel m = model_from(a, true);
  a.finish();
  validate(m);
  py::gil_scoped_release unlocked;
  return build_iteration_matrix(m);
}

py::dict py_boundary(py::kwargs kw) {
  Kwargs a("boundary", kw);
  IterationModel m = model_from(a, false);
  const std::optional<double> kf = a.optional_real("kf"), kl = a.optional_real("kl");
  const std::pair<double, double> range =
      a.range("range", {kDefaultGainSearchRange[0], kDefaultGainSearchRange[1]});
  const bool critical = a.flag("critical_t_iter", false);
  const std::pair<double, double> t_range =
      a.range("t_range", {kDefaultCriticalTIterRange[0], kDefaultCriticalTIterRange[1]});
  const double tolerance = a.real("tolerance", kDefaultBoundaryTolerance);
  const bool given_kf_ds = a.has("kf_ds"), given_kl_sagittal = a.has("kl_sagittal");
  a.finish();
  // As `oilc boundary`: the fixed gain applies to both phases / axes unless those were given.
  const double kf_ds = m.kf_ds, kl_sagittal = m.kl_sagittal;
  if (kf) m.kf_ss = m.kf_ds = *kf;
  if (given_kf_ds) m.kf_ds = kf_ds;
  if (kl) m.kl_lateral = m.kl_sagittal = *kl;
  if (given_kl_sagittal) m.kl_sagittal = kl_sagittal;
  if (critical) {
    if (!kf || !kl) throw InputError("critical_t_iter", "needs both kf and kl");
    CriticalDuration c;
    {
      py::gil_scoped_release unlocked;
      c = critical_iteration_duration(m, t_range.first, t_range.second, 600, tolerance);
    }
    py::dict d = to_python(critical_json(m, c));
    d["crossings"] = real_array(c.crossings);
    return d;
  }
  if (kf.has_value() == kl.has_value())
    throw InputError("kf/kl", "give exactly one of them (the other is free)");
  const FreeGain free = kf ? FreeGain::kLearningGain : FreeGain::kForgettingFactor;
  StabilityIntervals s;
  {
    py::gil_scoped_release unlocked;
    s = stability_intervals(m, free, range.first, range.second, tolerance);
  }
  py::dict d = to_python(intervals_json(m, free, s));
  py::list intervals;
  for (const auto& i : s.intervals) intervals.append(py::make_tuple(i.lo, i.hi));
  d["intervals"] = intervals;
  d["crossings"] = real_array(s.crossings);
  return d;
}

// Writes the sweep's CSV and sidecar (python/oilc/__init__.py reads them back), as `oilc sweep`.
void py_sweep_to(const std::string& csv_path, py::kwargs kw) {
  Kwargs a("sweep", kw);
  SweepSpec s;
  s.waypoints = a.grid("waypoints", s.waypoints);
  const bool has_t = a.has("t");
  if (has_t && a.has("t_iter")) throw InputError("t", "excludes t_iter (sweep T or T_iter, not both)");
  s.duration = has_t ? a.grid("t", "") : a.grid("t_iter", s.duration);
  if (has_t)
    a.take("t_iter");
  else
    a.take("t");
  s.sweep_waypoint_duration = has_t;
  s.kf = a.grid("kf", s.kf);
  s.kl = a.grid("kl", s.kl);
  s.b = a.grid("b", s.b);
  s.kxi = a.grid("kxi", s.kxi);
  s.kf_ds_follows_kf = !a.has("kf_ds");
  s.kl_sagittal_follows_kl = !a.has("kl_sagittal");
  s.base = model_from(a, false, 240, false);
  s.method = method_from(a);
  s.eigenvalues = a.flag("eigenvalues", false);
  s.norms = a.flag("norms", false);
  s.threads = static_cast<int>(a.integer("threads", s.threads));
  s.progress = false;
  a.finish();
  py::gil_scoped_release unlocked;
  run_sweep(s, csv_path);
}

py::dict py_region(py::kwargs kw) {
  Kwargs a("region", kw);
  RegionSpec s;
  s.kf = a.grid("kf", s.kf);
  s.kl = a.grid("kl", s.kl);
  s.threads = static_cast<int>(a.integer("threads", 0));
  py::object robust = a.take("robust");
  const bool force = a.flag("force", false);
  s.base = model_from(a, false);
  a.finish();
  s.progress = false;
  if (!robust.is_none()) {
    ParameterSet p(gain_file_parameters());
    if (py::isinstance<py::dict>(robust)) {
      set_from_dict(p, robust.cast<py::dict>());
    } else if (is_path(robust)) {
      load_yaml_file(p, path_text(robust), "robust", false);
    } else {
      throw py::type_error("robust: expected a gains dict or the path of a gains file, got " +
                           py::repr(robust).cast<std::string>());
    }
    s.box = gain_file_uncertainty(p, s.base.plant, false);
    if (!s.box) throw InputError("robust", "has no uncertainty block");
    if (s.box->delay_samples.second > 0 && !(s.base.plant.sample_time > 0.0)) {
      throw InputError("robust", "has a delay range (uncertainty.delay_samples): it needs sample_time > 0");
    }
  }
  require_feasible(region_cost(s, false), "kl", force, no_log(), "oilc.region");
  RegionMap map;
  {
    py::gil_scoped_release unlocked;
    map = compute_region(s);
  }
  py::dict d = to_python(region_json(s, map));
  const auto nk = static_cast<py::ssize_t>(map.kf.values.size()),
             nl = static_cast<py::ssize_t>(map.kl.values.size());
  py::array_t<double> rho({nk, nl});
  py::array_t<bool> marginal({nk, nl});
  auto r = rho.mutable_unchecked<2>();
  auto mc = marginal.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < nk; ++i) {
    for (py::ssize_t j = 0; j < nl; ++j) {
      const size_t c = static_cast<size_t>(i * nl + j);
      r(i, j) = map.rho[c];
      mc(i, j) = map.marginal_cell.empty() ? false : map.marginal_cell[c] != 0;
    }
  }
  d["kf_values"] = real_array(map.kf.values);
  d["kl_values"] = real_array(map.kl.values);
  d["spectral_radius"] = rho;
  d["marginal"] = marginal;
  return d;
}

py::dict py_locus(py::kwargs kw) {
  Kwargs a("locus", kw);
  LocusSpec s;
  const std::string over = a.choice("over", kLocusParameterChoices[0], kLocusParameterChoices);
  s.over = parse_locus_parameter("over", over);
  s.from = a.real("from_", s.from);
  s.to = a.real("to", s.to);
  s.steps = static_cast<int>(a.integer("steps", s.steps));
  s.method = method_from(a);
  s.base = model_from(a, true);
  a.finish();
  LocusResult r;
  {
    py::gil_scoped_release unlocked;
    r = compute_locus(s);
  }
  const auto nb = static_cast<py::ssize_t>(r.branches.size()),
             ns = static_cast<py::ssize_t>(r.parameters.size());
  py::array_t<std::complex<double>> branches({nb, ns});
  auto w = branches.mutable_unchecked<2>();
  for (py::ssize_t b = 0; b < nb; ++b) {
    for (py::ssize_t k = 0; k < ns; ++k) w(b, k) = r.branches[static_cast<size_t>(b)][static_cast<size_t>(k)];
  }
  py::list crossings;
  for (const auto& c : r.crossings) {
    py::dict e;
    e["parameter"] = c.parameter;
    e["eigenvalue"] = c.eigenvalue;
    e["leaving"] = c.leaving;
    crossings.append(e);
  }
  py::dict d;
  d["over"] = over;
  d["parameters"] = real_array(r.parameters);
  d["branches"] = branches;
  d["max_branch"] = py::array_t<int>(static_cast<py::ssize_t>(r.max_branch.size()), r.max_branch.data());
  d["crossings"] = crossings;
  d["method"] = r.method;
  d["refinements"] = r.refinements;
  return d;
}

py::dict py_fixed_point(py::kwargs kw) {
  Kwargs a("fixed_point", kw);
  const IterationModel m = model_from(a, true, kFixedPointWaypoints);
  const double force = a.real("force_lateral", defaults::kLateralForce);
  const double mass = a.real("mass", defaults::kMass);
  const double sim_dt = a.real("sim_dt", kDefaultFixedPointSimDt);
  const bool simulation = a.flag("simulation", true);
  a.finish();
  FixedPointComparison c;
  {
    py::gil_scoped_release unlocked;
    c = compare_fixed_points(m, force, mass, simulation, sim_dt);
  }
  // converges, marginal and the note as the command's JSON has them.
  return to_python(fixed_point_json(m, force, mass, c));
}

py::dict py_simulate_config(py::object config, py::kwargs kw) {
  Kwargs a("simulate", kw);
  const bool trajectory = a.flag("trajectory", true);
  const long decimation = a.integer("decimation", 1);
  a.finish();
  require_int_in_range("decimation", decimation, 1, 1000000);
  ParameterSet p;
  if (config.is_none()) {
  } else if (py::isinstance<py::dict>(config)) {
    set_from_dict(p, config.cast<py::dict>());
  } else if (is_path(config)) {
    load_yaml_file(p, path_text(config), "config", true);
  } else {
    throw py::type_error("config: expected a dict of configuration keys or the path of a YAML file, got " +
                         py::repr(config).cast<std::string>());
  }
  SimulationOptions opt;
  opt.record_trajectory = trajectory;
  opt.trajectory_decimation = static_cast<int>(decimation);
  SimulationResult r;
  {
    const SimulationConfig c = load_simulation_config(p);
    py::gil_scoped_release unlocked;
    r = simulate(c, opt);
  }
  py::dict d = to_python(simulation_json(p, r));
  // The per-iteration errors as arrays, one per field of the JSON's "iterations" entries.
  const auto ni = static_cast<py::ssize_t>(r.iterations.size());
  py::dict errors;
  auto column = [&](const char* name, auto get) {
    py::array_t<double> c(ni);
    auto w = c.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < ni; ++i) w(i) = get(r.iterations[static_cast<size_t>(i)]);
    errors[name] = c;
  };
  column("index", [](const IterationErrors& e) { return static_cast<double>(e.index); });
  column("e_m", [](const IterationErrors& e) { return e.e_m; });
  column("e_c", [](const IterationErrors& e) { return e.e_c; });
  column("e_m_sagittal", [](const IterationErrors& e) { return e.e_m_sagittal; });
  column("e_m_lateral", [](const IterationErrors& e) { return e.e_m_lateral; });
  column("e_c_sagittal", [](const IterationErrors& e) { return e.e_c_sagittal; });
  column("e_c_lateral", [](const IterationErrors& e) { return e.e_c_lateral; });
  column("e_true", [](const IterationErrors& e) { return e.e_true; });
  d["errors"] = errors;
  if (trajectory) {
    const auto nt = static_cast<py::ssize_t>(r.trajectory.size());
    py::dict tr;
    py::array_t<double> t(nt);
    auto tw = t.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < nt; ++i) tw(i) = r.trajectory[static_cast<size_t>(i)].t;
    tr["t"] = t;
    auto vec = [&](const char* name, Eigen::Vector3d TrajectoryRow::*field) {
      py::array_t<double> v({nt, static_cast<py::ssize_t>(3)});
      auto w = v.mutable_unchecked<2>();
      for (py::ssize_t i = 0; i < nt; ++i) {
        for (py::ssize_t k = 0; k < 3; ++k) w(i, k) = (r.trajectory[static_cast<size_t>(i)].*field)(k);
      }
      tr[name] = v;
    };
    vec("v_d", &TrajectoryRow::v_d);
    vec("v_l", &TrajectoryRow::v_l);
    vec("v_c", &TrajectoryRow::v_c);
    vec("v_m", &TrajectoryRow::v_m);
    vec("xi_d", &TrajectoryRow::xi_d);
    vec("xi_l", &TrajectoryRow::xi_l);
    vec("xi", &TrajectoryRow::xi);
    vec("x", &TrajectoryRow::x);
    d["trajectory"] = tr;
  }
  return d;
}

// A gains file as a dict of its keys (nested or dotted) or its path, read as `oilc check
// --gains` reads it (an empty file names no gains and is refused).
ParameterSet gains_from(const py::object& gains) {
  ParameterSet p(gain_file_parameters());
  if (py::isinstance<py::dict>(gains)) {
    set_from_dict(p, gains.cast<py::dict>());
  } else if (is_path(gains)) {
    load_yaml_file(p, path_text(gains), "gains", false);
  } else {
    throw py::type_error("gains: expected a dict of gains-file keys or the path of a gains file, got " +
                         py::repr(gains).cast<std::string>());
  }
  return p;
}

// The plant keywords of check and tune (gain_file_plant_keys): each given one (not None) written
// over the gains file's key, as the commands' plant flags; returns key -> keyword.
std::map<std::string, std::string> plant_keywords(Kwargs& a, ParameterSet& p) {
  std::vector<PlantKeyValue> given;
  for (const auto& [setting, key] : gain_file_plant_keys()) {
    py::object v = a.take(setting.c_str());
    if (v.is_none()) continue;
    std::string text;
    if (setting == "measurement") {
      text = choice_arg(setting, v, measurement_names());
    } else if (setting == "delay_samples") {
      text = std::to_string(integer_arg(setting, v));
    } else {
      text = number_text(setting, v);
    }
    given.push_back({key, text, setting});
  }
  return set_plant_keys(p, given);
}

py::dict py_check(py::object gains, py::kwargs kw) {
  Kwargs a("check", kw);
  CheckOptions options;
  options.margin = a.real("margin", options.margin);
  options.norms = a.flag("norms", options.norms);
  options.max_power = static_cast<int>(a.integer("max_power", options.max_power));
  const bool force = a.flag("force", false);
  ParameterSet p = gains_from(gains);
  const auto renamed = plant_keywords(a, p);
  a.finish();
  require_int_in_range("max_power", options.max_power, 1, kMaxPowerLimit);
  // As `oilc check --no-norms --max-power`: a keyword left at its default is not given.
  if (!options.norms && options.max_power != CheckOptions{}.max_power)
    throw InputError("max_power", "sets the transient search, which norms=False skips");
  GainVerdict v = with_option_names(renamed, [&] {
    // As `oilc check`: the iteration's size comes from walking.dt_ilc.
    require_spectrum_feasible(gain_file_model(p), options.method, options.norms, options.max_power,
                              "walking.dt_ilc", force, "oilc.check");
    py::gil_scoped_release unlocked;
    return check_gains(p, options);
  });
  return to_python(check_json(v));
}

py::dict py_robust(py::object gains, py::kwargs kw) {
  Kwargs a("robust", kw);
  RobustOptions o;
  o.grid = static_cast<int>(a.integer("grid", o.grid));
  o.delay_points = static_cast<int>(a.integer("delay_points", o.delay_points));
  o.refine_starts = static_cast<int>(a.integer("refine_starts", o.refine_starts));
  o.refine_evaluations = static_cast<int>(a.integer("refine_evaluations", o.refine_evaluations));
  o.scale_cap = a.real("scale_cap", o.scale_cap);
  o.scale_tolerance = a.real("scale_tolerance", o.scale_tolerance);
  o.quick_grid = static_cast<int>(a.integer("quick_grid", o.quick_grid));
  const int threads = static_cast<int>(a.integer("threads", kAllCores));
  const bool force = a.flag("force", false);
  a.finish();
  const auto limit = limit_threads(threads);
  validate(o);
  const ParameterSet p = gains_from(gains);
  const IterationModel m = gain_file_model(p);
  const std::optional<UncertaintyBox> box = gain_file_uncertainty(p, m.plant);
  if (!box) throw InputError("gains", "has no uncertainty block");
  validate(m);
  require_feasible(robust_cost(m, *box, o), "grid", force, no_log(), "oilc.robust");
  RobustReport r;
  {
    py::gil_scoped_release unlocked;
    r = robust_analysis(m, *box, o);
  }
  return to_python(robust_json(m, r));
}

py::dict py_tune(py::object gains, py::kwargs kw) {
  Kwargs a("tune", kw);
  const TuneRequest defaults;  // the command's defaults: an option of the other objective left at
                               // its default is not given
  TuneRequest q;
  q.front_end = FrontEnd::kPython;
  q.label = "oilc.tune";
  py::object t_iter = a.take("t_iter");
  q.tune = a.choice("tune", q.tune, kTunedGainChoices);
  q.axis = a.choice("axis", q.axis, kTunedAxisChoices);
  q.kl_range = a.range("kl_range", q.kl_range);
  q.kf_ds_range = a.range("kf_ds_range", q.kf_ds_range);
  // A value beyond an int is clamped to one (still outside the range run_tune checks).
  const auto clamped = [](long v) {
    return static_cast<int>(
        std::clamp<long>(v, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  };
  q.max_evaluations = clamped(a.integer("max_evaluations", q.max_evaluations));
  q.objective = a.choice("objective", q.objective, kTuneObjectiveChoices);
  q.convergence = a.choice("convergence", q.convergence, kConvergenceChoices);
  q.noise_sigma = a.real("noise_sigma", q.noise_sigma);
  q.points = clamped(a.integer("points", q.points));
  q.refine = clamped(a.integer("refine", q.refine));
  q.output = a.output_path("output");
  q.force = a.flag("force", false);
  q.gains = gains_from(gains);
  if (is_path(gains)) q.gains_path = path_text(gains);
  q.renamed = plant_keywords(a, q.gains);
  a.finish();
  if (!t_iter.is_none()) q.t_iter = grid_arg("t_iter", t_iter);
  if (q.axis != defaults.axis) q.given.insert("axis");
  if (q.max_evaluations != defaults.max_evaluations) q.given.insert("max_evaluations");
  if (q.convergence != defaults.convergence) q.given.insert("convergence");
  if (q.noise_sigma != defaults.noise_sigma) q.given.insert("noise_sigma");
  if (q.points != defaults.points) q.given.insert("points");
  if (q.refine != defaults.refine) q.given.insert("refine");
  if (!q.output.empty()) q.given.insert("output");
  TuneRun run;
  {
    py::gil_scoped_release unlocked;
    run = run_tune(q);
  }
  if (run.pareto) {
    const ParetoSpec& f = run.front;
    const ParetoResult& r = run.front_result;
    if (!q.output.empty()) write_pareto_csv(f, r, q.output);
    py::dict d = to_python(pareto_json(f, r));
    // Every gain evaluated, as the columns of the command's --output CSV (NaN where absent).
    const auto np = static_cast<py::ssize_t>(r.points.size());
    py::array_t<double> kl(np), kf_ds(np), rho(np), iterations(np), rms(np);
    py::array_t<bool> converges(np), on_front(np);
    py::array_t<long> round(np);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (py::ssize_t i = 0; i < np; ++i) {
      const ParetoPoint& pt = r.points[static_cast<size_t>(i)];
      kl.mutable_at(i) = pt.kl;
      kf_ds.mutable_at(i) = pt.kf_ds;
      rho.mutable_at(i) = pt.worst_spectral_radius;
      iterations.mutable_at(i) = pt.iterations_to_10x ? static_cast<double>(*pt.iterations_to_10x) : nan;
      rms.mutable_at(i) = pt.stochastic_rms ? *pt.stochastic_rms : nan;
      converges.mutable_at(i) = pt.converges;
      on_front.mutable_at(i) = pt.on_front;
      round.mutable_at(i) = pt.round;
    }
    py::dict data;
    data["kl"] = kl;
    data["kf_ds"] = kf_ds;
    data["converges"] = converges;
    data["worst_spectral_radius"] = rho;
    data["iterations_to_10x"] = iterations;
    data["stochastic_rms"] = rms;
    data["on_front"] = on_front;
    data["round"] = round;
    d["data"] = data;
    return d;
  }
  py::dict d = to_python(tune_json(run.tuning, run.result));
  d["spectral_radius_per_t_iter"] = real_array(run.result.rho_per_t_iter);
  return d;
}

py::dict py_noise(py::kwargs kw) {
  Kwargs a("noise", kw);
  NoiseRequest q;
  q.front_end = FrontEnd::kPython;
  q.label = "oilc.noise";
  q.model = model_from(a, true);
  NoiseOptions& no = q.options;
  no.sigma = a.real("sigma", no.sigma);
  q.force_lateral = a.real("force_lateral", q.force_lateral);
  no.mass = a.real("mass", no.mass);
  no.touchdown_impulse_std = a.real("touchdown_impulse_std", no.touchdown_impulse_std);
  no.cop_offset_std = a.real("cop_offset_std", no.cop_offset_std);
  no.sensor_position_std = a.real("noise_position", no.sensor_position_std);
  no.sensor_velocity_std = a.real("noise_velocity", no.sensor_velocity_std);
  q.route = a.choice("route", q.route, kNoiseRouteChoices);
  q.force = a.flag("force", false);
  a.finish();
  NoiseStatistics s;
  {
    py::gil_scoped_release unlocked;
    s = run_noise(q);
  }
  py::dict d = to_python(noise_json(q.model, q.force_lateral, no.mass, s));
  // The per-waypoint statistics of the JSON's per_waypoint records as arrays, one per field [m].
  py::dict data;
  std::vector<double> index(s.rms_offset_per_waypoint.size());
  for (size_t k = 0; k < index.size(); ++k) index[k] = static_cast<double>(k);
  data["waypoint"] = real_array(index);
  data["rms_offset"] = real_array(s.rms_offset_per_waypoint);
  data["rms_commanded_error"] = real_array(s.rms_commanded_per_waypoint);
  data["rms_measured_error"] = real_array(s.rms_measured_per_waypoint);
  data["mean_offset"] = real_array(s.mean_offset_per_waypoint);
  data["mean_commanded_error"] = real_array(s.mean_commanded_per_waypoint);
  data["mean_measured_error"] = real_array(s.mean_measured_per_waypoint);
  d["data"] = data;
  return d;
}

py::dict py_frequency(py::kwargs kw) {
  Kwargs a("frequency", kw);
  const IterationModel m = model_from(a, true);
  const long points = a.integer("points", kDefaultFrequencyPoints);
  const bool force = a.flag("force", false);
  a.finish();
  require_int_in_range("points", points, 2, kMaxFrequencyPoints);
  // The exact rho beside H costs what `oilc eig --no-norms` costs: refused alike when it is long.
  require_spectrum_feasible(m, SpectrumMethod::kAuto, false, 0, "waypoints", force, "oilc.frequency");
  FrequencyResponse r;
  RadiusEstimate rho;
  {
    py::gil_scoped_release unlocked;
    r = frequency_response(m, static_cast<int>(points));
    rho = spectral_radius_estimate(m);
  }
  py::dict d = to_python(frequency_json(m, r, rho));
  // The samples, as the columns of the command's --output CSV, and H itself (complex).
  const auto np = static_cast<py::ssize_t>(r.points.size());
  py::array_t<double> theta(np), hz(np), magnitude(np), phase(np);
  py::array_t<std::complex<double>> h(np);
  for (py::ssize_t i = 0; i < np; ++i) {
    const FrequencyPoint& q = r.points[static_cast<size_t>(i)];
    theta.mutable_at(i) = q.theta;
    hz.mutable_at(i) = q.frequency;
    magnitude.mutable_at(i) = q.magnitude;
    phase.mutable_at(i) = q.phase;
    h.mutable_at(i) = q.H;
  }
  py::dict data;
  data["theta"] = theta;
  data["frequency_hz"] = hz;
  data["magnitude"] = magnitude;
  data["phase"] = phase;
  data["H"] = h;
  d["data"] = data;
  d["poles"] = complex_array(r.poles);
  return d;
}

py::dict py_fit(py::object log, py::kwargs kw) {
  Kwargs a("fit", kw);
  FitRequest q;
  q.front_end = FrontEnd::kPython;
  q.stage = a.choice("stage", q.stage, kFitStageChoices);
  q.b_initial = a.real("b_initial", q.b_initial);
  q.plant.b = a.real("b", q.plant.b);
  q.plant.max_delay = static_cast<int>(a.integer("max_delay", q.plant.max_delay));
  q.plant.from = a.real("from_", q.plant.from);
  q.plant.to = a.real("to", q.plant.to);
  q.sigmas = a.real("sigmas", q.sigmas);
  q.uncertainty_out = a.output_path("uncertainty_out");
  a.finish();
  if (!is_path(log))
    throw py::type_error("log: expected the path of a CSV log, got " + py::repr(log).cast<std::string>());
  q.log = path_text(log);
  q.sigmas_given = q.sigmas != FitRequest{}.sigmas;  // a keyword left at its default is not given
  FitRun run;
  {
    py::gil_scoped_release unlocked;
    run = run_fit(q);
  }
  write_fit_uncertainty(q, run);
  py::dict d = to_python(fit_json(run.dcm, run.plant));
  if (run.plant) d["rms_per_delay"] = real_array(run.plant->rms_per_delay);
  return d;
}

// The library's defaults and choice lists, for the signatures of python/oilc/__init__.py (the
// same values the commands' options default to).
py::dict py_defaults() {
  const ModelSettings m;
  py::dict model;
  model["waypoints"] = m.waypoints;
  model["t_iter"] = m.t_iter;
  model["kf"] = m.kf;
  model["kl"] = m.kl;
  model["b"] = m.b;
  model["kxi"] = m.kxi;
  model["mode"] = m.mode;
  model["terminal"] = m.terminal;
  model["turn_angle"] = m.turn_angle_deg;
  model["ds_share"] = m.ds_share;
  model["planar"] = m.planar;
  model["q_filter"] = m.q_filter;
  model["mass_error"] = m.mass_error;
  model["height_error"] = m.height_error;
  model["actuation_lag"] = m.actuation_lag;
  model["delay_samples"] = m.delay_samples;
  model["measurement"] = m.measurement;
  model["lowpass_cutoff"] = m.lowpass_cutoff;
  model["sample_time"] = m.sample_time;
  py::dict spectrum;
  spectrum["method"] = spectrum_method_names()[0];
  spectrum["norms"] = SpectrumOptions{}.norms;
  spectrum["max_power"] = kDefaultMaxPower;
  const CheckOptions c;
  py::dict check;
  check["margin"] = c.margin;
  check["norms"] = c.norms;
  check["max_power"] = c.max_power;
  const RobustOptions r;
  py::dict robust;
  robust["grid"] = r.grid;
  robust["delay_points"] = r.delay_points;
  robust["refine_starts"] = r.refine_starts;
  robust["refine_evaluations"] = r.refine_evaluations;
  robust["scale_cap"] = r.scale_cap;
  robust["scale_tolerance"] = r.scale_tolerance;
  robust["quick_grid"] = r.quick_grid;
  robust["threads"] = kAllCores;
  const TuneRequest t;  // the requests of run_tune, run_noise and run_fit hold the commands' defaults
  py::dict tune;
  tune["tune"] = t.tune;
  tune["axis"] = t.axis;
  tune["kl_range"] = py::make_tuple(t.kl_range.first, t.kl_range.second);
  tune["kf_ds_range"] = py::make_tuple(t.kf_ds_range.first, t.kf_ds_range.second);
  tune["max_evaluations"] = t.max_evaluations;
  tune["objective"] = t.objective;
  tune["convergence"] = t.convergence;
  tune["noise_sigma"] = t.noise_sigma;
  tune["points"] = t.points;
  tune["refine"] = t.refine;
  const NoiseRequest n;
  py::dict noise;
  noise["sigma"] = n.options.sigma;
  noise["force_lateral"] = n.force_lateral;
  noise["mass"] = n.options.mass;
  noise["touchdown_impulse_std"] = n.options.touchdown_impulse_std;
  noise["cop_offset_std"] = n.options.cop_offset_std;
  noise["noise_position"] = n.options.sensor_position_std;
  noise["noise_velocity"] = n.options.sensor_velocity_std;
  noise["route"] = n.route;
  py::dict frequency;
  frequency["points"] = kDefaultFrequencyPoints;
  const FitRequest fr;
  py::dict fit;
  fit["stage"] = fr.stage;
  fit["b_initial"] = fr.b_initial;
  fit["b"] = fr.plant.b;
  fit["max_delay"] = fr.plant.max_delay;
  fit["sigmas"] = fr.sigmas;
  const RegionSpec g;
  py::dict region;
  region["kf"] = g.kf;
  region["kl"] = g.kl;
  region["threads"] = g.threads;
  py::dict boundary;
  boundary["range"] = py::make_tuple(kDefaultGainSearchRange[0], kDefaultGainSearchRange[1]);
  boundary["t_range"] = py::make_tuple(kDefaultCriticalTIterRange[0], kDefaultCriticalTIterRange[1]);
  boundary["tolerance"] = kDefaultBoundaryTolerance;
  const LocusSpec l;
  py::dict locus;
  locus["over"] = kLocusParameterChoices[0];
  locus["from_"] = l.from;
  locus["to"] = l.to;
  locus["steps"] = l.steps;
  py::dict fixed_point;
  fixed_point["waypoints"] = kFixedPointWaypoints;
  fixed_point["force_lateral"] = defaults::kLateralForce;
  fixed_point["mass"] = defaults::kMass;
  fixed_point["sim_dt"] = kDefaultFixedPointSimDt;
  const SweepSpec w;
  py::dict sweep;
  sweep["waypoints"] = w.waypoints;
  sweep["t_iter"] = w.duration;
  sweep["kf"] = w.kf;
  sweep["kl"] = w.kl;
  sweep["b"] = w.b;
  sweep["kxi"] = w.kxi;
  sweep["eigenvalues"] = w.eigenvalues;
  sweep["norms"] = w.norms;
  sweep["threads"] = w.threads;
  py::dict choices;
  choices["over"] = kLocusParameterChoices;
  choices["mode"] = error_signal_names();
  choices["terminal"] = terminal_anchor_names();
  choices["measurement"] = measurement_names();
  choices["method"] = spectrum_method_names();
  choices["tune"] = kTunedGainChoices;
  choices["axis"] = kTunedAxisChoices;
  choices["objective"] = kTuneObjectiveChoices;
  choices["convergence"] = kConvergenceChoices;
  choices["route"] = kNoiseRouteChoices;
  choices["stage"] = kFitStageChoices;
  py::dict d;
  d["model"] = model;
  d["spectrum"] = spectrum;
  d["check"] = check;
  d["robust"] = robust;
  d["tune"] = tune;
  d["noise"] = noise;
  d["frequency"] = frequency;
  d["fit"] = fit;
  d["region"] = region;
  d["boundary"] = boundary;
  d["locus"] = locus;
  d["fixed_point"] = fixed_point;
  d["sweep"] = sweep;
  d["choices"] = choices;
  return d;
}

}  // namespace

PYBIND11_MODULE(_oilc, m) {
  m.doc() = "oilc: analysis of VRP-OILC (compiled part; use the package `oilc`)";
  m.attr("__version__") = OILC_VERSION;
  // The exception types live as long as the interpreter (no static destructor after it ends).
  static PyObject* input_error = py::exception<InputError>(m, "InputError", PyExc_ValueError).release().ptr();
  static PyObject* numerical_error =
      py::exception<NumericalError>(m, "NumericalError", PyExc_RuntimeError).release().ptr();
  static PyObject* resource_error =
      py::exception<ResourceLimitError>(m, "ResourceLimitError", PyExc_RuntimeError).release().ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const std::string name = python_name(e.parameter());
      const std::string what = e.what();
      const std::string tail = python_flags(what.substr(std::min(what.size(), e.parameter().size() + 2)));
      py::object err = py::reinterpret_borrow<py::object>(input_error)(name + ": " + tail);
      err.attr("parameter") = name;
      PyErr_SetObject(input_error, err.ptr());
    } catch (const ResourceLimitError& e) {
      const std::string name = python_name(e.parameter());
      py::object err =
          py::reinterpret_borrow<py::object>(resource_error)(name + ": " + python_flags(e.reason()));
      err.attr("parameter") = name;
      PyErr_SetObject(resource_error, err.ptr());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error, e.what());
    }
  });
  m.def("eig", &py_eig);
  m.def("iteration_matrix", &py_iteration_matrix);
  m.def("boundary", &py_boundary);
  m.def("sweep_to", &py_sweep_to, py::arg("csv_path"));
  m.def("region", &py_region);
  m.def("locus", &py_locus);
  m.def("fixed_point", &py_fixed_point);
  m.def("simulate", &py_simulate_config, py::arg("config") = py::none());
  m.def("check", &py_check, py::arg("gains"));
  m.def("robust", &py_robust, py::arg("gains"));
  m.def("tune", &py_tune, py::arg("gains"));
  m.def("noise", &py_noise);
  m.def("frequency", &py_frequency);
  m.def("fit", &py_fit, py::arg("log"));
  m.def("defaults", &py_defaults);
}

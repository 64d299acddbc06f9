#include "model/prelearn.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>

#include "model/errors.h"
#include "model/limits.h"
#include "model/parameters.h"

namespace oilc {
namespace {

using nlohmann::json;

double iteration_duration(const PrelearnTiming& t) { return 2.0 * (t.t_ss + t.t_ds); }

PrelearnTiming timing_of(const PrelearnSample& s) { return {s.t_ss, s.t_ds, s.dt_ilc}; }

// The start of each of the four phases of an iteration (SS, DS, SS, DS) and its end.
std::array<double, 5> phase_bounds(const PrelearnTiming& t) {
  return {0.0, t.t_ss, t.t_ss + t.t_ds, 2.0 * t.t_ss + t.t_ds, iteration_duration(t)};
}

}  // namespace

int prelearn_waypoints(const PrelearnTiming& t, const std::string& name) {
  require_positive(name, t.dt_ilc, "s");
  return static_cast<int>(
      require_whole_multiple(name, iteration_duration(t), t.dt_ilc,
                             "T_iter = 2 (T_SS + T_DS) must be an integer multiple of dt_ILC"));
}

std::vector<Eigen::Vector2d> resample_delta_v(const PrelearnSample& s, const PrelearnTiming& target,
                                              PrelearnResampling mode) {
  const long ni = static_cast<long>(s.delta_v.size());
  const long nt = prelearn_waypoints(target);
  if (ni < 1) throw InputError("delta_v", "a sample needs at least one waypoint");
  std::vector<Eigen::Vector2d> out(static_cast<size_t>(nt));
  switch (mode) {
    case PrelearnResampling::kIndex:
      for (long j = 0; j < nt; ++j) out[static_cast<size_t>(j)] = s.delta_v[static_cast<size_t>(j * ni / nt)];
      break;
    case PrelearnResampling::kThesis: {
      // (3.9) as printed: entry floor(j T_iter,i / T_iter*) of the 1-based list, j = 1 .. n*.
      const double ratio = iteration_duration(timing_of(s)) / iteration_duration(target);
      for (long j = 1; j <= nt; ++j) {
        long entry = static_cast<long>(std::floor(static_cast<double>(j) * ratio + 1e-9));
        entry = std::clamp(entry, 1L, ni);  // (3.9) leaves the list when T_iter,i != T_iter*
        out[static_cast<size_t>(j - 1)] = s.delta_v[static_cast<size_t>(entry - 1)];
      }
      break;
    }
    case PrelearnResampling::kPhase: {
      const std::array<double, 5> to = phase_bounds(target), from = phase_bounds(timing_of(s));
      const double tol = 1e-9 * to[4];
      for (long j = 0; j < nt; ++j) {
        const double t = static_cast<double>(j) * target.dt_ilc;
        int q = 0;
        while (q < 3 && t + tol >= to[q + 1]) ++q;
        const double phase = std::clamp((t - to[q]) / (to[q + 1] - to[q]), 0.0, 1.0);
        // The same fraction of the same phase in the sample, in its waypoints.
        double u = (from[q] + phase * (from[q + 1] - from[q])) / s.dt_ilc;
        if (std::abs(u - std::round(u)) <= 1e-7) u = std::round(u);  // on a waypoint: that waypoint
        long i0 = static_cast<long>(std::floor(u));
        double f = u - static_cast<double>(i0);
        if (i0 >= ni) {  // only at the very end of the last DS: the next iteration's first waypoint
          i0 = ni - 1;
          f = 1.0;
        }
        const Eigen::Vector2d& a = s.delta_v[static_cast<size_t>(i0)];
        const Eigen::Vector2d& b = s.delta_v[static_cast<size_t>((i0 + 1) % ni)];
        out[static_cast<size_t>(j)] = f == 0.0 ? a : Eigen::Vector2d((1.0 - f) * a + f * b);
      }
      break;
    }
  }
  return out;
}

Eigen::MatrixXd prelearn_metric(const PrelearnDatabase& db, PrelearnDistance mode, int exclude) {
  const int n = static_cast<int>(db.axes.size());
  std::vector<int> used;
  for (int i = 0; i < static_cast<int>(db.samples.size()); ++i) {
    if (i != exclude) used.push_back(i);
  }
  if (used.empty()) throw InputError("samples", "the database has no sample to predict from");
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  for (int i : used) mean += Eigen::Map<const Eigen::VectorXd>(db.samples[i].theta.data(), n);
  mean /= static_cast<double>(used.size());
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(n, n);  // covariance of Theta (population)
  for (int i : used) {
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(db.samples[i].theta.data(), n) - mean;
    sigma += d * d.transpose();
  }
  sigma /= static_cast<double>(used.size());
  if (mode == PrelearnDistance::kThesis) return sigma;  // (3.7) as printed
  for (int a = 0; a < n; ++a) {
    const double scale = std::max(1.0, mean(a) * mean(a));
    if (!(sigma(a, a) > 1e-18 * scale)) {
      throw InputError(
          "axes[" + std::to_string(a) + "]",
          "'" + db.axes[a].key +
              "' has the same value in every sample; a Mahalanobis distance "
              "cannot scale it (build the database without this axis, or with samples that vary it)");
    }
  }
  const Eigen::MatrixXd diag = sigma.diagonal().asDiagonal();
  if (mode == PrelearnDistance::kStandardised) return sigma.diagonal().cwiseInverse().asDiagonal();
  const Eigen::MatrixXd shrunk = (1.0 - kPrelearnShrinkage) * sigma + kPrelearnShrinkage * diag;
  const Eigen::LLT<Eigen::MatrixXd> llt(shrunk);
  if (llt.info() != Eigen::Success)
    throw NumericalError("shrunk covariance of the database is not positive definite");
  return llt.solve(Eigen::MatrixXd::Identity(n, n));
}

PrelearnPrediction predict_delta_v(const PrelearnDatabase& db, const PrelearnQuery& q) {
  const int n = static_cast<int>(db.axes.size());
  if (static_cast<int>(q.theta.size()) != n) {
    throw InputError("theta", "needs " + std::to_string(n) + " values, one per database axis");
  }
  require_int_in_range("learning.prelearn_k", q.k, 1, 1000000);
  const Eigen::MatrixXd m = prelearn_metric(db, q.distance, q.exclude);
  const Eigen::Map<const Eigen::VectorXd> star(q.theta.data(), n);
  std::vector<PrelearnNeighbour> all;
  double dmax = 0.0;
  for (int i = 0; i < static_cast<int>(db.samples.size()); ++i) {
    if (i == q.exclude) continue;
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(db.samples[i].theta.data(), n) - star;
    const double dist = std::sqrt(std::max(0.0, d.dot(m * d)));  // (3.7)
    if (!std::isfinite(dist)) throw NumericalError("a prelearning distance is not finite");
    all.push_back({i, dist, 0.0});
    dmax = std::max(dmax, dist);
  }
  // Nearest first; equal distances in database order (deterministic).
  std::stable_sort(all.begin(), all.end(), [](const PrelearnNeighbour& a, const PrelearnNeighbour& b) {
    return a.distance < b.distance;
  });
  all.resize(std::min(all.size(), static_cast<size_t>(q.k)));
  // (3.8); d = 0 (theta* in the database, to rounding) takes the whole weight, shared equally.
  const double tol = 1e-9 * dmax;
  int exact = 0;
  for (const auto& nb : all) exact += nb.distance <= tol;
  double sum = 0.0;
  for (auto& nb : all) {
    nb.weight = exact > 0 ? (nb.distance <= tol ? 1.0 : 0.0) : 1.0 / nb.distance;
    sum += nb.weight;
  }
  for (auto& nb : all) nb.weight /= sum;

  PrelearnPrediction out;
  out.delta_v.assign(static_cast<size_t>(prelearn_waypoints(q.timing)), Eigen::Vector2d::Zero());
  for (const auto& nb : all) {
    if (nb.weight == 0.0) continue;
    const std::vector<Eigen::Vector2d> r = resample_delta_v(db.samples[nb.sample], q.timing, q.resampling);
    for (size_t j = 0; j < r.size(); ++j) out.delta_v[j] += nb.weight * r[j];  // (3.10)
  }
  out.neighbours = std::move(all);
  return out;
}

// ---------------------------------------------------------------------------------------------
// The file.

std::string prelearn_database_text(const PrelearnDatabase& db) {
  std::ostringstream os;
  json axes = json::array();
  for (const auto& a : db.axes) axes.push_back({{"key", a.key}, {"unit", a.unit}});
  os << "{\n  \"format\": " << json(kPrelearnFormat).dump() << ",\n  \"version\": " << kPrelearnVersion
     << ",\n  \"extract_iteration\": " << db.extract_iteration << ",\n  \"axes\": " << axes.dump()
     << ",\n  \"conditions\": " << json(db.conditions).dump() << ",\n  \"samples\": [";
  for (size_t i = 0; i < db.samples.size(); ++i) {
    const PrelearnSample& s = db.samples[i];
    json head = {{"label", s.label},
                 {"theta", s.theta},
                 {"t_ss", s.t_ss},
                 {"t_ds", s.t_ds},
                 {"dt_ilc", s.dt_ilc},
                 {"settings", s.settings},
                 {"gains",
                  {{"kf_ss", s.kf_ss},
                   {"kf_ds", s.kf_ds},
                   {"kl_sagittal", s.kl_sagittal},
                   {"kl_lateral", s.kl_lateral}}}};
    std::string h = head.dump();
    h.pop_back();  // reopen the object for delta_v
    os << (i ? ",\n" : "\n") << "    " << h << ",\n     \"delta_v\": [";
    for (size_t j = 0; j < s.delta_v.size(); ++j) {
      os << (j ? ",\n      " : "\n      ") << json::array({s.delta_v[j].x(), s.delta_v[j].y()}).dump();
    }
    os << "]}";
  }
  os << "\n  ]\n}\n";
  return os.str();
}

namespace {

class Reader {
 public:
  Reader(std::string path, std::string option) : path_(std::move(path)), option_(std::move(option)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(option_, "'" + path_ + "': field '" + field + "': " + what);
  }
  const json& member(const json& obj, const std::string& name, const std::string& field) const {
    const auto it = obj.find(name);
    if (it == obj.end()) fail(field, "missing");
    return *it;
  }
  double number(const json& v, const std::string& field, bool positive = false) const {
    if (!v.is_number()) fail(field, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(field, "must be finite");
    if (positive && !(x > 0.0)) fail(field, "must be > 0");
    return x;
  }
  std::string text(const json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "expected a string");
    return v.get<std::string>();
  }
  std::map<std::string, std::string> strings(const json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "expected an object of strings");
    std::map<std::string, std::string> out;
    for (const auto& [k, x] : v.items()) out[k] = text(x, field + "." + k);
    return out;
  }
  void only(const json& obj, const std::set<std::string>& names, const std::string& field) const {
    for (const auto& [k, x] : obj.items()) {
      if (!names.count(k))
        fail(field.empty() ? k : field + "." + k,
             "unknown field (not in version " + std::to_string(kPrelearnVersion) + ")");
    }
  }

 private:
  std::string path_, option_;
};

}  // namespace

PrelearnDatabase parse_prelearn_database(const std::string& text, const std::string& path,
                                         const std::string& option) {
  const Reader r(path, option);
  json j;
  // A key repeated in one object: JSON readers differ (nlohmann keeps the last, others the
  // first), so it is refused, named with the keys of the objects it lies in.
  std::vector<std::set<std::string>> keys_of_object;
  std::vector<std::string> open_keys;
  std::string repeated;
  const json::parser_callback_t repeated_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      keys_of_object.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      keys_of_object.pop_back();
      if (open_keys.size() > keys_of_object.size()) open_keys.resize(keys_of_object.size());
    } else if (event == json::parse_event_t::key && !keys_of_object.empty()) {
      const std::string key = parsed.get<std::string>();
      open_keys.resize(keys_of_object.size());
      open_keys.back() = key;
      if (!keys_of_object.back().insert(key).second && repeated.empty()) {
        for (const std::string& k : open_keys) repeated += (repeated.empty() ? "" : ".") + k;
      }
    }
    return true;
  };
  try {
    j = json::parse(text, repeated_keys);
  } catch (const json::exception& e) {
    throw InputError(option, "'" + path + "': not a JSON file (" + std::string(e.what()) + ")");
  }
  if (!repeated.empty()) {
    r.fail(repeated, "given twice in one object (JSON readers differ on which one counts); give it once");
  }
  if (!j.is_object()) r.fail("(top level)", "expected a JSON object");
  const json& format = r.member(j, "format", "format");
  if (!format.is_string() || format.get<std::string>() != kPrelearnFormat) {
    r.fail("format", std::string("expected \"") + kPrelearnFormat + "\": not a pre-learning database");
  }
  const json& version = r.member(j, "version", "version");
  if (!version.is_number_integer() || version.get<long>() != kPrelearnVersion) {
    r.fail("version", "this oilc reads version " + std::to_string(kPrelearnVersion) + ", the file has " +
                          version.dump());
  }
  r.only(j, {"format", "version", "extract_iteration", "axes", "conditions", "samples"}, "");
  PrelearnDatabase db;
  const json& ex = r.member(j, "extract_iteration", "extract_iteration");
  if (!ex.is_number_integer() || ex.get<long>() < 1 || ex.get<long>() > 100000) {
    r.fail("extract_iteration", "expected an integer >= 1");
  }
  db.extract_iteration = ex.get<int>();
  // Keys under their names of now: a database written before the one vocabulary holds old names
  // (walk.t_ss: walking.t_ss, key_aliases()).
  const auto renamed = [&](const std::map<std::string, std::string>& keys, const std::string& field) {
    std::map<std::string, std::string> out;
    for (const auto& [key, value] : keys) {
      if (!out.emplace(canonical_key(key, simulation_parameters()), value).second) {
        r.fail(field + "." + key, "names a key given also under its other name");
      }
    }
    return out;
  };
  db.conditions = renamed(r.strings(r.member(j, "conditions", "conditions"), "conditions"), "conditions");
  // Every condition is a configuration key with a value in its range (a path key may be empty:
  // not given).
  ParameterSet keys_checked;
  const auto check_key = [&](ParameterSet& into, const std::string& key, const std::string& value,
                             const std::string& field) {
    try {
      const ParameterSpec& spec = simulation_parameter(key);
      if (!(spec.type == ParameterSpec::Type::kPath && value.empty())) into.set(key, value);
    } catch (const InputError& e) {
      r.fail(field + "." + key, e.reason());
    }
  };
  for (const auto& [key, value] : db.conditions) check_key(keys_checked, key, value, "conditions");
  const json& axes = r.member(j, "axes", "axes");
  if (!axes.is_array() || axes.empty()) r.fail("axes", "expected a non-empty array");
  std::set<std::string> keys;
  for (size_t a = 0; a < axes.size(); ++a) {
    const std::string f = "axes[" + std::to_string(a) + "]";
    if (!axes[a].is_object()) r.fail(f, "expected an object {key, unit}");
    r.only(axes[a], {"key", "unit"}, f);
    PrelearnAxis ax{r.text(r.member(axes[a], "key", f + ".key"), f + ".key"),
                    r.text(r.member(axes[a], "unit", f + ".unit"), f + ".unit")};
    ax.key = canonical_key(ax.key, simulation_parameters());
    if (ax.key.empty() || !keys.insert(ax.key).second) r.fail(f + ".key", "empty or repeated");
    // A numeric configuration key, in that key's unit (the ranges below are the key's).
    const ParameterSpec* spec = nullptr;
    for (const ParameterSpec& k : simulation_parameters()) {
      if (k.key == ax.key) spec = &k;
    }
    if (spec == nullptr ||
        (spec->type != ParameterSpec::Type::kReal && spec->type != ParameterSpec::Type::kInteger)) {
      r.fail(f, "'" + ax.key + "' is not a numeric configuration key of the walk");
    }
    if (spec->unit != ax.unit) {
      r.fail(f, "unit '" + ax.unit + "' differs from the unit of " + ax.key + " ('" + spec->unit + "')");
    }
    db.axes.push_back(std::move(ax));
  }
  const json& samples = r.member(j, "samples", "samples");
  if (!samples.is_array() || samples.empty()) r.fail("samples", "expected a non-empty array");
  for (size_t i = 0; i < samples.size(); ++i) {
    const std::string f = "samples[" + std::to_string(i) + "]";
    const json& s = samples[i];
    if (!s.is_object()) r.fail(f, "expected an object");
    r.only(s, {"label", "theta", "t_ss", "t_ds", "dt_ilc", "settings", "gains", "delta_v"}, f);
    PrelearnSample out;
    out.label = r.text(r.member(s, "label", f + ".label"), f + ".label");
    const json& theta = r.member(s, "theta", f + ".theta");
    if (!theta.is_array() || theta.size() != db.axes.size()) {
      r.fail(f + ".theta", "expected " + std::to_string(db.axes.size()) + " numbers, one per axis");
    }
    // Each number in the range of the configuration key it is (an axis value, a timing, a gain).
    const auto in_range = [&](double x, const std::string& key, const std::string& field) {
      const ParameterSpec& spec = simulation_parameter(key);
      if (x < spec.min || x > spec.max) r.fail(field, "must be " + spec.allowed() + " (as " + key + ")");
      return x;
    };
    for (size_t a = 0; a < theta.size(); ++a) {
      const std::string fa = f + ".theta[" + std::to_string(a) + "]";
      out.theta.push_back(in_range(r.number(theta[a], fa), db.axes[a].key, fa));
    }
    out.t_ss =
        in_range(r.number(r.member(s, "t_ss", f + ".t_ss"), f + ".t_ss", true), "walking.t_ss", f + ".t_ss");
    out.t_ds =
        in_range(r.number(r.member(s, "t_ds", f + ".t_ds"), f + ".t_ds", true), "walking.t_ds", f + ".t_ds");
    out.dt_ilc = in_range(r.number(r.member(s, "dt_ilc", f + ".dt_ilc"), f + ".dt_ilc", true),
                          "walking.dt_ilc", f + ".dt_ilc");
    out.settings =
        renamed(r.strings(r.member(s, "settings", f + ".settings"), f + ".settings"), f + ".settings");
    ParameterSet walk = keys_checked;  // the conditions, then the sample's own settings
    for (const auto& [key, value] : out.settings) check_key(walk, key, value, f + ".settings");
    const json& g = r.member(s, "gains", f + ".gains");
    if (!g.is_object()) r.fail(f + ".gains", "expected an object");
    r.only(g, {"kf_ss", "kf_ds", "kl_sagittal", "kl_lateral"}, f + ".gains");
    const auto gain = [&](const std::string& name) {
      const std::string fg = f + ".gains." + name;
      return in_range(r.number(r.member(g, name, fg), fg), "ilc." + name, fg);
    };
    out.kf_ss = gain("kf_ss");
    out.kf_ds = gain("kf_ds");
    out.kl_sagittal = gain("kl_sagittal");
    out.kl_lateral = gain("kl_lateral");
    long n = 0;
    try {
      n = prelearn_waypoints(timing_of(out), "dt_ilc");
    } catch (const InputError& e) {
      r.fail(f + ".dt_ilc", e.what());
    }
    const json& dv = r.member(s, "delta_v", f + ".delta_v");
    if (!dv.is_array() || static_cast<long>(dv.size()) != n) {
      r.fail(f + ".delta_v",
             "expected n = 2 (t_ss + t_ds) / dt_ilc = " + std::to_string(n) + " [x, y] pairs");
    }
    for (size_t w = 0; w < dv.size(); ++w) {
      const std::string fw = f + ".delta_v[" + std::to_string(w) + "]";
      if (!dv[w].is_array() || dv[w].size() != 2) r.fail(fw, "expected [x, y] in metres");
      const Eigen::Vector2d d(r.number(dv[w][0], fw), r.number(dv[w][1], fw));
      if (!(d.cwiseAbs().maxCoeff() <= limits::kMaxPrelearnOffset)) {
        char bound[32];
        std::snprintf(bound, sizeof bound, "%g", limits::kMaxPrelearnOffset);
        r.fail(fw, std::string("must lie within +-") + bound +
                       " m (a learned VRP offset; a walk learns centimetres)");
      }
      out.delta_v.push_back(d);
    }
    // The k-NN prediction tells samples apart by label and by theta only.
    for (size_t k = 0; k < db.samples.size(); ++k) {
      if (db.samples[k].label == out.label) {
        r.fail(f + ".label", "'" + out.label + "' is also the label of samples[" + std::to_string(k) + "]");
      }
      if (db.samples[k].theta == out.theta) {
        r.fail(f + ".theta", "is also the theta of samples[" + std::to_string(k) +
                                 "]: two samples at one point cannot be told apart (a duplicate?)");
      }
    }
    db.samples.push_back(std::move(out));
  }
  return db;
}

PrelearnDistance parse_prelearn_distance(const std::string& name, const std::string& key) {
  if (name == "mahalanobis") return PrelearnDistance::kMahalanobis;
  if (name == "standardised") return PrelearnDistance::kStandardised;
  if (name == "thesis") return PrelearnDistance::kThesis;
  throw InputError(key, "must be one of mahalanobis | standardised | thesis, got '" + name + "'");
}

PrelearnResampling parse_prelearn_resampling(const std::string& name, const std::string& key) {
  if (name == "phase") return PrelearnResampling::kPhase;
  if (name == "index") return PrelearnResampling::kIndex;
  if (name == "thesis") return PrelearnResampling::kThesis;
  throw InputError(key, "must be one of phase | index | thesis, got '" + name + "'");
}

}  // namespace oilc

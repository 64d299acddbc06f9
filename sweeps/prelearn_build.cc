#include "sweeps/prelearn_build.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>

#include "io/input_file.h"
#include "model/errors.h"
#include "model/geometry.h"
#include "model/parameters.h"
#include "model/simulation_config.h"
#include "model/simulator.h"
#include "sweeps/progress.h"
#include "sweeps/threads.h"

namespace oilc {

std::vector<PrelearnSampleSpec> thesis_prelearn_samples() {
  std::vector<PrelearnSampleSpec> out;
  const std::pair<const char*, const char*> timings[] = {{"0.8", "0.2"}, {"0.9", "0.3"}};
  for (const auto& [ss, ds] : timings) {
    const std::string t = std::string(" T_SS ") + ss + " T_DS " + ds;
    auto walk = [&](std::string label, const char* d_sa, const char* d_la, const char* turn) {
      out.push_back({std::move(label) + t,
                     {{"walking.t_ss", ss},
                      {"walking.t_ds", ds},
                      {"walking.step_length", d_sa},
                      {"walking.step_lateral", d_la},
                      {"walking.turn_angle", turn}},
                     ""});
    };
    walk("SSW d_sa -0.10 m", "-0.10", "0", "0");
    walk("SSW d_sa 0.15 m", "0.15", "0", "0");
    walk("LSW d_la -0.08 m", "0", "-0.08", "0");
    walk("LSW d_la 0.08 m", "0", "0.08", "0");
    walk("circle -10 deg", "0.15", "0", "-10");
    walk("circle 10 deg", "0.15", "0", "10");
  }
  return out;
}

std::vector<std::string> thesis_prelearn_axes() {
  return {"walking.t_ss", "walking.t_ds", "walking.step_length", "walking.step_lateral",
          "walking.turn_angle"};
}

std::vector<std::string> split_prelearn_axes(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (out.back().empty())
      throw InputError("--axes", "expected comma-separated configuration keys, got '" + text + "'");
    const std::string key = canonical_key(out.back(), simulation_parameters());  // an old name: its key
    if (key != out.back()) std::cerr << alias_note(out.back(), key) << "\n";
    out.back() = key;
    bool known = false;
    for (const ParameterSpec& s : simulation_parameters()) known = known || s.key == out.back();
    if (!known)
      throw InputError("--axes", "unknown configuration key '" + out.back() + "' (see `oilc keys`)");
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

void apply_thesis_prelearn_defaults(ParameterSet& p) {
  p.set("learning.kl_sagittal", "1");
  p.set("learning.kl_lateral", "0.5");
  p.set("learning.kf_ss", "1");
  p.set("learning.kf_ds", "0.5");
  p.set("walking.iterations", "3");
}

namespace {

std::string p_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// The sample's walk, checked: errors name the key (and the sample).
SimulationConfig checked_sample_config(const PrelearnBuildSpec& spec, const PrelearnSampleSpec& sample) {
  ParameterSet p = spec.conditions;
  for (const auto& [key, value] : sample.settings) p.set(key, value);
  // Before the walk's configuration, which would read the database.
  if (!p.text("learning.prelearn").empty()) {
    throw InputError("learning.prelearn",
                     "a database is built from walks learned from an empty list; leave it empty");
  }
  SimulationConfig c = load_simulation_config(p);
  if (c.walk.iterations < spec.extract_iteration + 2) {
    throw InputError("walking.iterations",
                     "must be >= the extract iteration + 2 = " + std::to_string(spec.extract_iteration + 2) +
                         " (sample '" + sample.label + "')");
  }
  if (!c.ilc_enabled || c.learner != LearnerKind::kVrpOilc) {
    throw InputError(
        "learning.learner",
        "a database is learned by VRP-OILC (learning.enabled = true, learning.learner = vrp-oilc)");
  }
  waypoints_per_iteration(c);  // T_iter a multiple of dt_ILC
  return c;
}

// ... with the errors of a sample from a file naming the file and the sample (--samples).
SimulationConfig sample_config(const PrelearnBuildSpec& spec, const PrelearnSampleSpec& sample) {
  try {
    return checked_sample_config(spec, sample);
  } catch (const InputError& e) {
    if (sample.origin.empty()) throw;
    throw InputError("--samples", sample.origin + ": " + e.what());
  }
}

PrelearnSample learn_sample(const PrelearnBuildSpec& spec, const PrelearnSampleSpec& sample) {
  ParameterSet p = spec.conditions;
  for (const auto& [key, value] : sample.settings) p.set(key, value);
  PrelearnSample s;
  s.label = sample.label;
  for (const auto& [key, value] : sample.settings) s.settings[key] = value;
  for (const std::string& axis : spec.axes) s.theta.push_back(p.real(axis));
  const SimulationConfig c = load_simulation_config(p);
  s.t_ss = c.walk.single_support;
  s.t_ds = c.walk.double_support;
  s.dt_ilc = c.dt_ilc;
  s.kf_ss = c.gains.kf_single_support;
  s.kf_ds = c.gains.kf_double_support;
  s.kl_sagittal = c.gains.kl_sagittal;
  s.kl_lateral = c.gains.kl_lateral;
  SimulationOptions o;
  o.stop_after_iterations = spec.extract_iteration;  // t = 0 of iteration 1: V_l,1 (3.5)
  const SimulationResult r = simulate(c, o);
  // (3.4): into the frame G_i of the extract iteration (heading i Delta alpha, step_plan.h).
  const Eigen::Matrix2d to_local = rotation(spec.extract_iteration * c.walk.turn_angle).transpose();
  for (const Eigen::Vector2d& d : r.final_deviations) s.delta_v.push_back(to_local * d);
  return s;
}

}  // namespace

PrelearnDatabase build_prelearn_database(const PrelearnBuildSpec& spec) {
  require_int_in_range("--extract-iteration", spec.extract_iteration, 1, 1000);
  if (spec.samples.empty()) throw InputError("samples", "the sample set is empty");
  if (spec.axes.empty()) throw InputError("--axes", "name at least one configuration key");
  PrelearnDatabase db;
  db.extract_iteration = spec.extract_iteration;
  for (const std::string& axis : spec.axes) {
    const ParameterSpec& ps = simulation_parameter(spec.conditions.resolve(axis));  // an old name noted
    if (ps.type != ParameterSpec::Type::kReal && ps.type != ParameterSpec::Type::kInteger) {
      throw InputError("--axes", "'" + axis + "' is not a numeric configuration key");
    }
    for (const auto& a : db.axes) {
      if (a.key == ps.key) throw InputError("--axes", "'" + axis + "' is named twice");
    }
    db.axes.push_back({ps.key, ps.unit});
  }
  for (const ParameterSpec& ps : spec.conditions.specs())
    db.conditions[ps.key] = spec.conditions.text(ps.key);
  // Validate every sample before any simulation, in order (the first bad one is reported).
  for (const PrelearnSampleSpec& sample : spec.samples) sample_config(spec, sample);
  // The database must be one a prediction can use (parse_prelearn_database refuses it otherwise):
  // each axis varies over the samples, and no two samples share a theta.
  std::vector<std::vector<double>> theta;
  for (const PrelearnSampleSpec& sample : spec.samples) {
    ParameterSet p = spec.conditions;
    for (const auto& [key, value] : sample.settings) p.set(key, value);
    std::vector<double> t;
    for (const std::string& axis : spec.axes) t.push_back(p.real(axis));
    theta.push_back(t);
  }
  const std::string option = spec.samples.front().origin.empty() ? "--axes" : "--samples";
  for (size_t a = 0; a < spec.axes.size() && theta.size() > 1; ++a) {
    bool varies = false;
    for (const auto& t : theta) varies = varies || t[a] != theta.front()[a];
    if (!varies) {
      throw InputError("--axes", "'" + spec.axes[a] + "' has the same value, " + p_text(theta.front()[a]) +
                                     ", in every sample: the prediction cannot scale that axis (vary it "
                                     "in the samples, --samples, or leave it out)");
    }
  }
  for (size_t i = 0; i < theta.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (theta[i] == theta[j]) {
        throw InputError(option, "samples '" + spec.samples[j].label + "' and '" + spec.samples[i].label +
                                     "' have the same theta on the axes: the prediction cannot tell them "
                                     "apart (add an axis they differ in, or leave one out)");
      }
    }
  }
  db.samples.resize(spec.samples.size());
  const auto limit = limit_threads(spec.threads);
  Progress progress(std::cerr, "oilc prelearn build", static_cast<long>(spec.samples.size()), spec.progress);
  std::mutex mutex;
  long done = 0;
  tbb::parallel_for(size_t{0}, spec.samples.size(), [&](size_t i) {
    db.samples[i] = learn_sample(spec, spec.samples[i]);
    const std::lock_guard<std::mutex> lock(mutex);
    progress.set_done(++done);
  });
  progress.finish();
  return db;
}

std::vector<PrelearnValidationRow> validate_prelearn_database(const PrelearnDatabase& db, int k,
                                                              PrelearnDistance distance,
                                                              PrelearnResampling resampling) {
  if (db.samples.size() < 2) throw InputError("samples", "leave-one-out needs at least two samples");
  std::vector<PrelearnValidationRow> out;
  for (int i = 0; i < static_cast<int>(db.samples.size()); ++i) {
    const PrelearnSample& s = db.samples[static_cast<size_t>(i)];
    PrelearnQuery q;
    q.theta = s.theta;
    q.timing = {s.t_ss, s.t_ds, s.dt_ilc};
    q.k = k;
    q.distance = distance;
    q.resampling = resampling;
    q.exclude = i;
    const PrelearnPrediction p = predict_delta_v(db, q);
    PrelearnValidationRow row;
    row.sample = i;
    row.label = s.label;
    double e2 = 0.0, v2 = 0.0;
    for (size_t j = 0; j < s.delta_v.size(); ++j) {
      e2 += (p.delta_v[j] - s.delta_v[j]).squaredNorm();
      v2 += s.delta_v[j].squaredNorm();
    }
    row.rms_error = std::sqrt(e2 / static_cast<double>(s.delta_v.size()));
    row.rms_delta_v = std::sqrt(v2 / static_cast<double>(s.delta_v.size()));
    row.neighbours = p.neighbours;
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace oilc

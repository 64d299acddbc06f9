#include "model/prelearn_config.h"

#include <set>

#include "model/errors.h"
#include "model/yaml_document.h"

namespace oilc {

std::vector<PrelearnSampleSpec> parse_prelearn_samples(const std::string& text, const std::string& path,
                                                       const std::string& option) {
  const YAML::Node root = parse_yaml_document(text, path, option);
  const std::string file = "'" + path + "': ";
  try {
    refuse_repeated_keys(root, "", path);
  } catch (const InputError& e) {
    throw InputError(option, file + e.what());
  }
  if (!root.IsMap() || root.size() != 1 || !root["samples"]) {
    throw InputError(option, file + "must hold a map with the one key 'samples' (a list of walks)");
  }
  const YAML::Node list = root["samples"];
  if (!list.IsSequence() || list.size() == 0) {
    throw InputError(option, file + "'samples' must be a non-empty list of walks");
  }
  std::vector<PrelearnSampleSpec> out;
  ParameterSet check;  // every value against its key's range
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = file + "samples[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    if (!entry.IsMap()) throw InputError(option, where + " must be a map (label and configuration keys)");
    PrelearnSampleSpec sample;
    YamlAssignments keys;
    try {
      refuse_repeated_keys(entry, "", path);
    } catch (const InputError& e) {
      throw InputError(option, where + ": " + e.what());
    }
    for (const auto& kv : entry) {
      if (kv.first.IsScalar() && kv.first.Scalar() == "label") {
        if (!sample.label.empty()) throw InputError(option, where + ".label is given more than once");
        if (!kv.second.IsScalar() || kv.second.Scalar().empty()) {
          throw InputError(option, where + ".label must be a non-empty name");
        }
        for (const unsigned char c : kv.second.Scalar()) {
          if (c < 0x20 || c == 0x7f) {
            throw InputError(option, where + ".label must be printable text (no control characters)");
          }
        }
        sample.label = kv.second.Scalar();
        continue;
      }
      YAML::Node one;
      one[kv.first] = kv.second;
      std::set<std::string> quoted;
      try {
        flatten_yaml_keys(one, "", keys, path, option, &quoted);
        refuse_quoted_numbers(keys, quoted, simulation_parameter, path);
      } catch (const InputError& e) {
        throw InputError(option, where + ": " + e.what());
      }
    }
    try {
      refuse_alias_conflicts(keys, simulation_parameters(), path);
    } catch (const InputError& e) {
      throw InputError(option, where + ": " + e.what());
    }
    if (sample.label.empty()) throw InputError(option, where + " has no label");
    for (const PrelearnSampleSpec& other : out) {
      if (other.label == sample.label) {
        throw InputError(option, where + ".label '" + sample.label + "' is given twice");
      }
    }
    for (const auto& [key, value] : keys) {
      try {
        check.set(key, value);
      } catch (const InputError& e) {
        throw InputError(option, where + " ('" + sample.label + "'): " + e.what());
      }
      sample.settings.emplace_back(check.resolve(key), value);  // an old name noted once per file
    }
    sample.origin = where + " ('" + sample.label + "')";
    out.push_back(std::move(sample));
  }
  return out;
}

PrelearnQuery prelearn_query(const ParameterSet& p, const PrelearnDatabase& db, const std::string& path,
                             const std::string& option) {
  PrelearnQuery q;
  for (size_t a = 0; a < db.axes.size(); ++a) {
    const std::string field = "'" + path + "': field 'axes[" + std::to_string(a) + "]': ";
    const PrelearnAxis& ax = db.axes[a];
    const ParameterSpec* spec = nullptr;
    const std::string key = canonical_key(ax.key, p.specs());
    for (const ParameterSpec& s : p.specs()) {
      if (s.key == key) spec = &s;
    }
    if (spec == nullptr ||
        (spec->type != ParameterSpec::Type::kReal && spec->type != ParameterSpec::Type::kInteger)) {
      throw InputError(option, field + "'" + ax.key + "' is not a numeric configuration key of the walk");
    }
    if (spec->unit != ax.unit) {
      throw InputError(option, field + "unit '" + ax.unit + "' differs from the unit of " + ax.key + " ('" +
                                   spec->unit + "')");
    }
    q.theta.push_back(p.real(key));
  }
  q.timing = {p.real("walking.t_ss"), p.real("walking.t_ds"), p.real("walking.dt_ilc")};
  q.k = static_cast<int>(p.integer("learning.prelearn_k"));
  q.distance = parse_prelearn_distance(p.text("learning.prelearn_distance"), "learning.prelearn_distance");
  q.resampling =
      parse_prelearn_resampling(p.text("learning.prelearn_resampling"), "learning.prelearn_resampling");
  return q;
}

PrelearnPrediction predict_from_file(const PrelearnDatabase& db, const PrelearnQuery& q,
                                     const std::string& path, const std::string& option) {
  try {
    return predict_delta_v(db, q);
  } catch (const InputError& e) {  // a database that cannot predict: name the key and the file
    throw InputError(option, "'" + path + "': field " + e.what());
  }
}

std::vector<Eigen::Vector2d> prelearned_offsets(const ParameterSet& p, const PrelearnDatabase& db) {
  const std::string& path = p.text("learning.prelearn");
  const PrelearnQuery q = prelearn_query(p, db, path, "learning.prelearn");
  return predict_from_file(db, q, path, "learning.prelearn").delta_v;
}

}  // namespace oilc

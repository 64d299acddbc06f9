#pragma once
// Configuration keys read from YAML, shared by the configuration files (ParameterSet::load_yaml)
// and the sample sets of `oilc prelearn build --samples`. Internal to the model library (yaml-cpp
// is its private dependency): not installed.
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

namespace oilc {

/// (key, value) in file order, each key once; an interval [lo, hi] as "lo,hi".
using YamlAssignments = std::vector<std::pair<std::string, std::string>>;

/// The one YAML document of the file at `path` (a null node when it is empty). InputError naming
/// `option` for a directory, an unreadable file, malformed YAML or more than one document.
YAML::Node read_yaml_document(const std::string& path, const std::string& option);

/// Nested maps (walk: {t_ss: 0.7}) and dotted keys (walk.t_ss: 0.7) as dotted assignments under
/// `prefix`; `type` inside a map sets the map's own key (measurement: {type: dcm-model}). Errors at
/// the file's top level name `option`, inside a key the key: a key that is not a plain name, a value
/// that is neither a scalar, a pair nor a map, a key given twice (also nested and dotted).
void flatten_yaml_keys(const YAML::Node& node, const std::string& prefix, YamlAssignments& out,
                       const std::string& path, const std::string& option);

}  // namespace oilc

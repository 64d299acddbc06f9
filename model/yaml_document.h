#pragma once
// Configuration keys read from YAML, shared by the configuration files (ParameterSet::read_yaml)
// and the sample sets of `oilc prelearn build --samples`. Internal to the model library (yaml-cpp
// is its private dependency): not installed.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "model/parameter_spec.h"

namespace oilc {

/// (key, value) in file order, each key once; an interval [lo, hi] as "lo,hi".
using YamlAssignments = std::vector<std::pair<std::string, std::string>>;

/// The one YAML document of `text`, read from the file `path` (io/input_file.h; a null node when
/// it is empty). InputError naming `option` for malformed YAML or more than one document.
YAML::Node parse_yaml_document(const std::string& text, const std::string& path, const std::string& option);

/// InputError naming a key that the map `node` holds twice (under `prefix`), with the lines of both: YAML
/// parsers differ on a repeated key (PyYAML keeps the last, yaml-cpp both), so it is refused at any depth.
/// Nothing for a node that is not a map.
void refuse_repeated_keys(const YAML::Node& node, const std::string& prefix, const std::string& path);

/// Nested maps (walking: {t_ss: 0.7}) and dotted keys (walking.t_ss: 0.7) as dotted assignments under
/// `prefix`; `type` inside a map sets the map's own key (measurement: {type: dcm-model}). Errors at
/// the file's top level name `option`, inside a key the key: a key that is not a plain name, a value
/// that is neither a scalar, a pair nor a map, a key given twice (also nested and dotted, and a
/// map key repeated at any depth: refuse_repeated_keys).
/// `quoted`, when given, gets the keys whose value was written quoted ("0.7", '0.7').
void flatten_yaml_keys(const YAML::Node& node, const std::string& prefix, YamlAssignments& out,
                       const std::string& path, const std::string& option,
                       std::set<std::string>* quoted = nullptr);

/// InputError naming the key when a value that its key (spec_of) reads as a number, a range or a
/// boolean was written quoted in the file (t_ss: "0.7"): PyYAML and the robot's own tools read
/// that as text, so oilc does not take it for a number either.
void refuse_quoted_numbers(const YamlAssignments& assignments, const std::set<std::string>& quoted,
                           const std::function<const ParameterSpec&(const std::string&)>& spec_of,
                           const std::string& path);

}  // namespace oilc

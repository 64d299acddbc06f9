#include "model/yaml_document.h"

#include <map>

#include "model/errors.h"

namespace oilc {

YAML::Node parse_yaml_document(const std::string& text, const std::string& path, const std::string& option) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(option, "malformed YAML in '" + path + "': " + e.what());
  }
  if (documents.size() > 1) {
    throw InputError(option, "'" + path + "' holds " + std::to_string(documents.size()) +
                                 " YAML documents; it must hold one");
  }
  return documents.empty() ? YAML::Node() : documents.front();
}

void refuse_repeated_keys(const YAML::Node& node, const std::string& prefix, const std::string& path) {
  if (!node.IsMap()) return;
  std::map<std::string, YAML::Mark> first;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) continue;  // refused by the caller as not a plain name
    const std::string& name = kv.first.Scalar();
    const YAML::Mark at = kv.first.Mark();
    const auto [it, fresh] = first.emplace(name, at);
    if (!fresh) {
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      const YAML::Mark& before = it->second;
      const std::string where =
          before.line == at.line
              ? "line " + std::to_string(at.line + 1) + ", columns " + std::to_string(before.column + 1) +
                    " and " + std::to_string(at.column + 1)
              : "lines " + std::to_string(before.line + 1) + " and " + std::to_string(at.line + 1);
      throw InputError(key, "is given twice in " + path + " (" + where +
                                "): YAML readers differ on a repeated key (PyYAML keeps the last), so "
                                "it is refused; give it once");
    }
  }
}

// Errors of the file's top level name `option`; inside a key, the key.
void flatten_yaml_keys(const YAML::Node& node, const std::string& prefix, YamlAssignments& out,
                       const std::string& path, const std::string& option, std::set<std::string>* quoted) {
  if (node.IsMap()) {
    refuse_repeated_keys(node, prefix, path);
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw InputError(prefix.empty() ? option : prefix,
                         "a key in '" + path + "' is not a plain name (a sequence or map used as a key)");
      }
      const std::string name = kv.first.Scalar();
      // `measurement: {type: dcm-model, noise_position: ...}` sets `measurement` itself.
      const std::string key = name == "type" && !prefix.empty() ? prefix
                              : prefix.empty()                  ? name
                                                                : prefix + "." + name;
      flatten_yaml_keys(kv.second, key, out, path, option, quoted);
    }
    return;
  }
  std::string value;
  // yaml-cpp tags a quoted (non-plain) scalar "!", a plain one "?".
  const auto is_quoted = [](const YAML::Node& n) { return n.Tag() == "!"; };
  if (node.IsScalar()) {
    value = node.Scalar();
    if (quoted && is_quoted(node)) quoted->insert(prefix);
  } else if (node.IsSequence() && node.size() == 2 && node[0].IsScalar() && node[1].IsScalar()) {
    value = node[0].Scalar() + "," + node[1].Scalar();  // [lo, hi]
    if (quoted && (is_quoted(node[0]) || is_quoted(node[1]))) quoted->insert(prefix);
  } else if (node.IsSequence()) {
    throw InputError(prefix.empty() ? option : prefix,
                     "expected a value or a range [lo, hi] (two values), got a list of " +
                         std::to_string(node.size()) + (node.size() == 1 ? " item" : " items") +
                         (node.size() == 2 ? " that are not both values" : "") + " in " + path);
  } else {
    throw InputError(prefix.empty() ? option : prefix, "expected a value or a map in " + path);
  }
  for (const auto& [k, v] : out) {
    if (k == prefix) {
      throw InputError(prefix, "is given more than once in " + path +
                                   " (a repeated key, or a nested and a dotted spelling of it)");
    }
  }
  out.emplace_back(prefix, value);
}

void refuse_quoted_numbers(const YamlAssignments& assignments, const std::set<std::string>& quoted,
                           const std::function<const ParameterSpec&(const std::string&)>& spec_of,
                           const std::string& path) {
  using T = ParameterSpec::Type;
  for (const auto& [key, value] : assignments) {
    if (!quoted.count(key)) continue;
    const T type = spec_of(key).type;
    if (type == T::kReal || type == T::kInteger || type == T::kInterval || type == T::kBoolean) {
      throw InputError(key, "is written quoted in " + path + " (\"" + value +
                                "\"): a quoted value is text to YAML readers (PyYAML), not " +
                                (type == T::kBoolean ? "true or false" : "a number") +
                                "; write it without quotes");
    }
  }
}

}  // namespace oilc

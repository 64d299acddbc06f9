#include "model/yaml_document.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/errors.h"

namespace oilc {

YAML::Node read_yaml_document(const std::string& path, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(option, "'" + path + "' is a directory, not a YAML file");
  }
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    // A FIFO or a device would block or never end.
    throw InputError(option, "'" + path + "' is not a regular file");
  }
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  if (file) text << file.rdbuf();
  if (!file || file.bad()) throw InputError(option, "cannot read '" + path + "'");
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError(option, "malformed YAML in '" + path + "': " + e.what());
  }
  if (documents.size() > 1) {
    throw InputError(option, "'" + path + "' holds " + std::to_string(documents.size()) +
                                 " YAML documents; it must hold one");
  }
  return documents.empty() ? YAML::Node() : documents.front();
}

// Errors of the file's top level name `option`; inside a key, the key.
void flatten_yaml_keys(const YAML::Node& node, const std::string& prefix, YamlAssignments& out,
                       const std::string& path, const std::string& option) {
  if (node.IsMap()) {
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
      flatten_yaml_keys(kv.second, key, out, path, option);
    }
    return;
  }
  std::string value;
  if (node.IsScalar()) {
    value = node.Scalar();
  } else if (node.IsSequence() && node.size() == 2 && node[0].IsScalar() && node[1].IsScalar()) {
    value = node[0].Scalar() + "," + node[1].Scalar();  // [lo, hi]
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

}  // namespace oilc

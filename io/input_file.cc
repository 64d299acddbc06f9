#include "io/input_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/errors.h"
#include "model/simulation_config.h"

namespace oilc {

std::string read_input_file(const std::string& path, const std::string& option, const std::string& kind) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(option, "'" + path + "' is a directory, not " + kind);
  }
  require_regular_input(path, option);  // a FIFO or a device would block or never end
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  if (file) text << file.rdbuf();
  if (!file || file.bad() || path.empty()) throw InputError(option, "cannot read '" + path + "'");
  return text.str();
}

void load_yaml_file(ParameterSet& p, const std::string& path, const std::string& option, bool empty_ok) {
  p.read_yaml(read_input_file(path, option, "a YAML file"), path, option, empty_ok);
}

std::vector<PrelearnSampleSpec> read_prelearn_samples(const std::string& path, const std::string& option) {
  return parse_prelearn_samples(read_input_file(path, option, "a YAML file"), path, option);
}

PrelearnDatabase read_prelearn_database(const std::string& path, const std::string& option) {
  return parse_prelearn_database(read_input_file(path, option, "a database"), path, option);
}

SimulationConfig load_simulation_config(const ParameterSet& p) {
  const std::string& path = p.text("learning.prelearn");
  if (path.empty()) return to_simulation_config(p);
  const PrelearnDatabase db = read_prelearn_database(path, "learning.prelearn");
  return to_simulation_config(p, &db);
}

DcmLog read_dcm_log(const std::string& path) {
  require_regular_input(path, "--log");  // a FIFO or a device would block
  std::ifstream file(path);
  if (!file) throw InputError("--log", "'" + path + "': cannot read the file");
  return parse_dcm_log(file, path);
}

}  // namespace oilc

#pragma once
// The input files of the commands, opened and read here; model/ and analysis/ parse the text or
// stream they are handed and never open a file (docs/architecture.md). Each reader keeps the
// errors of its parser: a message names the option or key that gave the path, as typed.
#include <string>
#include <vector>

#include "analysis/log_fit.h"
#include "model/parameters.h"
#include "model/prelearn.h"
#include "model/prelearn_config.h"
#include "model/simulator.h"

namespace oilc {

/// The bytes of the file at `path`. InputError naming `option`: a directory ("'p' is a
/// directory, not `kind`"), a FIFO, device or socket (it would block or never end), a file that
/// cannot be read.
std::string read_input_file(const std::string& path, const std::string& option, const std::string& kind);

/// ParameterSet::read_yaml of the file at `path` (the errors there; file errors name `option`).
void load_yaml_file(ParameterSet& p, const std::string& path, const std::string& option = "--config",
                    bool empty_ok = true);

/// parse_prelearn_samples of the file at `path` (`oilc prelearn build --samples`).
std::vector<PrelearnSampleSpec> read_prelearn_samples(const std::string& path, const std::string& option);

/// parse_prelearn_database of the file at `path`.
PrelearnDatabase read_prelearn_database(const std::string& path, const std::string& option);

/// The simulation configuration of `p` with the files its keys name read: the pre-learned
/// offsets of the database of learning.prelearn (errors name learning.prelearn).
SimulationConfig load_simulation_config(const ParameterSet& p);

/// parse_dcm_log of the CSV log at `path` (InputError naming --log).
DcmLog read_dcm_log(const std::string& path);

}  // namespace oilc

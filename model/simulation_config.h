#pragma once
// The simulation configuration a set of `oilc simulate` keys describes (model/parameters.h):
// the walk, the controller, the learner, the plant's errors, the disturbances, the measurement
// and, with learning.prelearn, the pre-learned offsets (model/prelearn_config.h).
#include "model/parameters.h"
#include "model/prelearn.h"
#include "model/simulator.h"

namespace oilc {

/// `prelearn`: the database learning.prelearn names, read by the caller (model/ opens no file;
/// io/input_file.h: load_simulation_config reads it). std::logic_error when the key names a
/// database and none is given: a caller that forgot it must not walk without its offsets.
SimulationConfig to_simulation_config(const ParameterSet& p, const PrelearnDatabase* prelearn = nullptr);

}  // namespace oilc

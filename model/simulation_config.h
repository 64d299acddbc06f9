#pragma once
// The simulation configuration a set of `oilc simulate` keys describes (model/parameters.h):
// the walk, the controller, the learner, the plant's errors, the disturbances, the measurement
// and, with ilc.prelearn, the pre-learned offsets (model/prelearn_config.h).
#include "model/parameters.h"
#include "model/simulator.h"

namespace oilc {

SimulationConfig to_simulation_config(const ParameterSet& p);

}  // namespace oilc

#pragma once
// Scenarios the report and the claims share.
#include "model/simulator.h"

namespace oilc {

/// Straight walking with the thesis's timing and the 30 N lateral push of Figure 3.2.
inline SimulationConfig pushed_walk(int iterations) {
  SimulationConfig c;
  c.walk.iterations = iterations;
  c.disturbances.force = {0.0, 30.0};
  return c;
}

}  // namespace oilc

#pragma once
// Writers of simulation results: the JSON object of `oilc simulate --json`, the trajectory CSV
// and the human-readable summary.
#include <nlohmann/json.hpp>
#include <ostream>

#include "model/parameters.h"
#include "model/simulator.h"

namespace oilc {

nlohmann::json parameters_json(const ParameterSet& parameters);
nlohmann::json simulation_json(const ParameterSet& parameters, const SimulationResult& result);
/// One row per recorded sample: t [s] and v_d, v_l, v_c, v_m, xi_d, xi_l, xi, x (x, y, z) [m].
void write_trajectory_csv(std::ostream& out, const SimulationResult& result);
void print_simulation_summary(std::ostream& out, const ParameterSet& parameters,
                              const SimulationResult& result);

}  // namespace oilc

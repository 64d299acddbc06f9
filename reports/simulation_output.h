#pragma once
// Writers of simulation results: the JSON object of `oilc simulate --json`, the trajectory CSV
// and the human-readable summary.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "model/parameters.h"
#include "model/simulator.h"

namespace oilc {

nlohmann::json parameters_json(const ParameterSet& parameters);
/// With the plant: "plant", "robot_mass" [kg], "fell" and "fall" ({time [s], cause} or null),
/// "wall_time" [s] and "real_time_factor" beside the iterations.
nlohmann::json simulation_json(const ParameterSet& parameters, const SimulationResult& result,
                               PlantKind plant = PlantKind::kPointMass);
/// One row per recorded sample: t [s] and v_d, v_l, v_c, v_m, xi_d, xi_l, xi, x (x, y, z) [m].
void write_trajectory_csv(std::ostream& out, const SimulationResult& result);
/// One row per iteration of each run: run (its label), iteration, e_m, e_c, e_true [m].
void write_iteration_errors_csv(const std::string& path,
                                const std::vector<std::pair<std::string, SimulationResult>>& runs);
/// The mean e_m (e_true with `true_error`) of the last k iterations of a run [m].
double mean_of_last_iterations(const SimulationResult& r, int k, bool true_error = false);
void print_simulation_summary(std::ostream& out, const ParameterSet& parameters,
                              const SimulationResult& result, PlantKind plant = PlantKind::kPointMass);
/// The table of `oilc keys`: one line per key (key = default unit (allowed) meaning), or with
/// `markdown` the table of the docs (docs/configuration.md), a '|' inside a cell escaped as "\|".
/// `first_column` heads the key column ("gains-file key" tells the two tables of
/// docs/configuration.md apart).
void print_key_table(std::ostream& out, const std::vector<ParameterSpec>& specs, bool markdown,
                     const std::string& first_column = "key");
/// The table of `oilc keys --aliases`: each old name of a key (key_aliases()), its key and the
/// files that read it (`simulation`: simulate's configuration, prelearn sample sets; `gains`: the
/// gains file's table), one line each or as the Markdown table of docs/configuration.md.
void print_alias_table(std::ostream& out, const std::vector<ParameterSpec>& simulation,
                       const std::vector<ParameterSpec>& gains, bool markdown);

}  // namespace oilc

#pragma once
// The output of `oilc validate` (docs/validation.md): the JSON object and the summary.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "sweeps/validation.h"

namespace oilc {

/// Keys: plant, measured_rate, nominal_spectral_radius, fitted_spectral_radius,
/// fitted_sampled_spectral_radius (each
/// {sagittal, lateral, overall}; a rate not resolved is null with its upper bound beside it),
/// fitted_plant, uncertainty_box, robust_worst_case, fell/fall, iterations, log_end.
nlohmann::json validation_json(const ValidationResult& r, PlantKind plant, const std::string& gains_path);
void print_validation(std::ostream& out, const ValidationResult& r, PlantKind plant,
                      const std::string& gains_path);

}  // namespace oilc

#pragma once
#include <nlohmann/json.hpp>

#include "analysis/iteration_model.h"

namespace oilc {

/// The parameters of an iteration model as JSON (keys sorted, so the text is deterministic).
nlohmann::json model_json(const IterationModel& m);
/// {"mass_error": ..., "height_error": ..., "actuation_lag": ..., "delay_samples": ...}
nlohmann::json plant_errors_json(const PlantMismatch& p);
/// {"mass_error": [lo, hi], ...} of an uncertainty box.
nlohmann::json box_json(const UncertaintyBox& box);

}  // namespace oilc

#pragma once
#include <nlohmann/json.hpp>

#include "analysis/iteration_model.h"

namespace oilc {

/// The parameters of an iteration model as JSON (keys sorted, so the text is deterministic).
nlohmann::json model_json(const IterationModel& m);

}  // namespace oilc

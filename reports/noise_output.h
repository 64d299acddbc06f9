#pragma once
// JSON and text for `oilc noise` (docs/noise.md), and the transient metrics block that
// `oilc eig --json` adds (docs/lifted-model.md).
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/iteration_model.h"
#include "analysis/noise.h"
#include "analysis/transient_metrics.h"

namespace oilc {

nlohmann::json noise_json(const IterationModel& m, double force, double mass, const NoiseStatistics& s);
void print_noise(std::ostream& out, const IterationModel& m, double force, const NoiseStatistics& s);

/// {"offset_amplification": m/m, "offset_peak_iteration", "dcm_response": m/m,
///  "iterations_to_10x": int or null, "iterations_examined", "units"}.
nlohmann::json transient_metrics_json(const TransientMetrics& t);

}  // namespace oilc

#pragma once
// Writers of `oilc fit`: the JSON object, the text summary and the uncertainty block for a
// gains file.
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "analysis/log_fit.h"
#include "sweeps/fit_run.h"

namespace oilc {

/// Keys b, b_std, d, d_std, rms (the DCM stage), kappa, kappa_std, actuation_lag,
/// actuation_lag_std, delay_samples, mass_error_equivalent(_std), plant_d, plant_d_std,
/// plant_rms, model_b, rms_per_delay (the plant stage), samples and units. The keys of a stage
/// that did not run are null.
nlohmann::json fit_json(const std::optional<DcmFit>& dcm, const std::optional<PlantFit>& plant);
void print_fit(std::ostream& out, const std::optional<DcmFit>& dcm, const std::optional<PlantFit>& plant);

/// A YAML file with only the `uncertainty:` map of a gains file (`oilc check --gains`), with a
/// comment saying where it came from.
void write_uncertainty_yaml(std::ostream& out, const UncertaintyBox& box, const PlantFit& fit,
                            const std::string& log, double sigmas);

/// The uncertainty block of `run` written to request.uncertainty_out (atomically; errors name
/// that option as request.front_end spells it); nothing without a file.
void write_fit_uncertainty(const FitRequest& request, const FitRun& run);

}  // namespace oilc

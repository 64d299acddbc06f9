#pragma once
// JSON and text of `oilc check`, `oilc robust` and `oilc tune`: the verdict on a gains file, the
// worst case over its uncertainty box and where it is attained, the tuned gains.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/robustness.h"

namespace oilc {

/// "mass_error M, height_error H m, actuation_lag L s, delay K samples": a plant in the texts.
std::string errors_text(const PlantMismatch& p);

nlohmann::json check_json(const GainVerdict& v);
void print_check(std::ostream& out, const GainVerdict& v);

nlohmann::json robust_json(const IterationModel& m, const RobustReport& r);
void print_robust(std::ostream& out, const IterationModel& m, const RobustReport& r);

/// Keys kl, kf_ds, worst_spectral_radius, t_iter, spectral_radius_per_t_iter, evaluations,
/// algorithm, over_uncertainty_box, model (the gains file's model with the plant flags).
nlohmann::json tune_json(const TuningSpec& s, const TuningResult& r);
void print_tune(std::ostream& out, const TuningSpec& s, const TuningResult& r);

}  // namespace oilc

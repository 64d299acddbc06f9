#pragma once
// JSON, text and CSV (+ JSON sidecar) for `oilc frequency`, and the certified_intervals block of
// `oilc boundary --certificate` (docs/frequency.md).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/frequency.h"
#include "analysis/spectrum_routes.h"

namespace oilc {

/// {"parameters", "source", "max_gain", "theta_at_max", "frequency_at_max", "poles",
///  "poles_outside", "poles_allowed_outside", "h_stable", "certified", "spectral_radius",
///  "marginal", "units", ...}. `rho` is the exact spectral radius for comparison, with the marginal
///  verdict of `oilc eig` (spectral_radius_estimate).
nlohmann::json frequency_json(const IterationModel& m, const FrequencyResponse& r, const RadiusEstimate& rho);
void print_frequency(std::ostream& out, const IterationModel& m, const FrequencyResponse& r,
                     const RadiusEstimate& rho);

/// theta,frequency_hz,magnitude,phase,re,im (one row per angle) to `path` and
/// frequency_json as its sidecar `path`.json, committed together (io/atomic_file.h).
void write_frequency_csv(const std::string& path, const IterationModel& m, const FrequencyResponse& r,
                         const RadiusEstimate& rho);

/// [[lo, hi], ...].
nlohmann::json certified_intervals_json(const std::vector<CertifiedInterval>& intervals);
void print_certified_intervals(std::ostream& out, const std::vector<CertifiedInterval>& intervals);

}  // namespace oilc

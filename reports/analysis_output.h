#pragma once
// JSON and text for `oilc eig` and `oilc fixed-point`.
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/identification.h"
#include "analysis/iteration_model.h"

namespace oilc {

nlohmann::json spectrum_json(const IterationModel& m, const SpectrumReport& r);
void print_spectrum(std::ostream& out, const IterationModel& m, const SpectrumReport& r, int max_listed);
/// With `converges` (rho < 1); when the learning diverges a `note` says the offsets are an
/// unstable equilibrium, and the text says there are no converged offsets.
nlohmann::json fixed_point_json(const IterationModel& m, double force, double mass,
                                const FixedPointComparison& c);
void print_fixed_points(std::ostream& out, const IterationModel& m, double force,
                        const FixedPointComparison& c);

}  // namespace oilc

#pragma once
// JSON and text for `oilc fixed-point`: the converged VRP offsets by each route.
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/identification.h"
#include "analysis/iteration_model.h"

namespace oilc {

/// With `converges` (rho < 1); when the learning diverges a `note` says the offsets are an
/// unstable equilibrium, and the text says there are no converged offsets.
nlohmann::json fixed_point_json(const IterationModel& m, double force, double mass,
                                const FixedPointComparison& c);
void print_fixed_points(std::ostream& out, const IterationModel& m, double force,
                        const FixedPointComparison& c);

}  // namespace oilc

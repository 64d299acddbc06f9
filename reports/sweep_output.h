#pragma once
// Text and JSON for `oilc boundary`, `oilc region` and `oilc locus`.
#include <nlohmann/json.hpp>
#include <ostream>

#include "sweeps/boundary.h"
#include "sweeps/locus.h"
#include "sweeps/region.h"

namespace oilc {

nlohmann::json intervals_json(const IterationModel& m, FreeGain free, const StabilityIntervals& s);
void print_intervals(std::ostream& out, const IterationModel& m, FreeGain free, const StabilityIntervals& s);
nlohmann::json critical_json(const IterationModel& m, const CriticalDuration& c);
void print_critical(std::ostream& out, const IterationModel& m, const CriticalDuration& c);
nlohmann::json region_json(const RegionSpec& spec, const RegionMap& map);
void print_region(std::ostream& out, const RegionSpec& spec, const RegionMap& map);
/// Keys crossings (parameter, eigenvalue [re, im], leaving), method, over, from, to, steps, model.
nlohmann::json locus_json(const LocusSpec& spec, const LocusResult& r);
void print_locus(std::ostream& out, const LocusSpec& spec, const LocusResult& r);

}  // namespace oilc

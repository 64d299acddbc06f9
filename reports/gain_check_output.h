#pragma once
// JSON and text of `oilc check` and `oilc robust`: the verdict on a gains file, the worst case
// over its uncertainty box and where it is attained.
#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/gain_check.h"
#include "analysis/robustness.h"

namespace oilc {

nlohmann::json check_json(const GainVerdict& v);
void print_check(std::ostream& out, const GainVerdict& v);

nlohmann::json robust_json(const IterationModel& m, const RobustReport& r);
void print_robust(std::ostream& out, const IterationModel& m, const RobustReport& r);

}  // namespace oilc

#pragma once
// The trade-off part of the report (docs/gain-selection.md, "Choosing k_l by the trade-off"):
// the Pareto front of convergence against noise over k_l for the TORO schedule (k_f = 1 in SS,
// 0.5 in DS, commanded-error learning, n = 240, T_iter = 2.4 s), with the thesis's two gains
// k_l,la = 0.5 and k_l,sa = 1 scored by the same functions.
#include <string>
#include <vector>

namespace oilc {

/// Writes pareto_front.csv and its sidecar (as `oilc tune --objective pareto --output`, plus
/// "thesis_gains": the points of the thesis's gains with their labels) into `folder`; returns
/// the file names.
std::vector<std::string> write_pareto_data(const std::string& folder);

}  // namespace oilc

#pragma once
// The robustness part of the report: the thesis's gains against each plant error alone, the
// largest error each tolerates, a robust (k_f, k_l) map, and the thesis observations the
// nominal model could not reproduce, revisited with the mismatch model (each verdict computed
// from the lifted model's prediction and a simulation that confirms it).
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "reports/verdict.h"

namespace oilc {

/// The two gain sets of the thesis's experiments, named: "toro" (Section 4.2.2: k_l,sa = 1,
/// k_l,la = 0.5, k_f = 1 in SS and 0.5 in DS) and "section-4.1" (k_f = k_l = 1).
std::vector<std::pair<std::string, IterationModel>> thesis_gain_sets();

/// Writes robust_sensitivity.csv, robust_tolerance.csv and robust_region_2.4.csv (+ sidecar)
/// into `folder`; returns the file names.
std::vector<std::string> write_robustness_data(const std::string& folder);

/// The thesis observations the nominal model could not reproduce, revisited with the mismatch
/// model, each a row of the claims table (reports/claims.h) with the plant error that
/// reproduces it: Figure 4.5's divergence at k_l = 1.4, Figure 4.4's drift with a constant k_f,
/// Section 4.2.1's DCM-model divergence.
Claim fig45_mismatch_claim();
Claim fig44_mismatch_claim();
Claim dcm_model_lifted_claim();

}  // namespace oilc

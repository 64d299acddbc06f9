#pragma once
// The frequency view in the report (docs/frequency.md): |H(e^{i theta})| over frequency and the
// Nyquist curve of H for the thesis's constant gains, nominal and at the worst plant of the
// docs' uncertainty box, through the same library calls and writer as `oilc frequency --output`.
#include <string>
#include <utility>
#include <vector>

#include "analysis/iteration_model.h"

namespace oilc {

/// The cases the figure draws, by file stem: k_f = 1 with k_l = 0.5 (TORO's lateral gain),
/// 1 (Section 4.1; H = 0 on the nominal plant), 1.4 (Figure 4.5's largest) and 1.8 (near the
/// upper edge), nominal, and k_l = 0.5 and 1 on the plant mass_error 0.3, actuation_lag 0.06 s;
/// n = 240, T_iter = 2.4 s.
std::vector<std::pair<std::string, IterationModel>> frequency_report_cases();

/// Angles per case (theta = pi j / (points - 1)).
constexpr int kFrequencyReportPoints = 1024;

/// Writes one CSV + sidecar per case (`oilc frequency --output` format) into `folder`; returns
/// the file names.
std::vector<std::string> write_frequency_report_data(const std::string& folder);

}  // namespace oilc

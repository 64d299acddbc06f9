#pragma once
// The noise part of the report (docs/noise.md): the predicted stationary RMS of the learned
// offsets and of the VRP errors over k_l, for both error signals, with Monte Carlo points of
// the closed-loop simulator (200 seeds) and their 95 % confidence intervals.
#include <string>
#include <vector>

namespace oilc {

/// Writes noise_vs_kl.csv and its sidecar into `folder`; returns the file names.
std::vector<std::string> write_noise_data(const std::string& folder);

}  // namespace oilc

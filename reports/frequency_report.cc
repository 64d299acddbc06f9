#include "reports/frequency_report.h"

#include "analysis/frequency.h"
#include "analysis/spectrum_routes.h"
#include "model/defaults.h"
#include "reports/frequency_output.h"

namespace oilc {

std::vector<std::pair<std::string, IterationModel>> frequency_report_cases() {
  std::vector<std::pair<std::string, IterationModel>> cases;
  const int n = defaults::kWaypointsPerIteration;
  const double t = defaults::kIterationDuration, kf = defaults::kForgettingFactor;
  for (const auto& [stem, kl] :
       {std::pair<const char*, double>{"frequency_kl0.5", defaults::kLearningGainLateral},
        {"frequency_kl1", defaults::kLearningGain},
        {"frequency_kl1.4", 1.4},
        {"frequency_kl1.8", 1.8}}) {
    cases.emplace_back(stem, constant_gain_model(n, t, kf, kl));
  }
  for (const auto& [stem, kl] :
       {std::pair<const char*, double>{"frequency_kl0.5_mismatch", defaults::kLearningGainLateral},
        {"frequency_kl1_mismatch", defaults::kLearningGain}}) {
    IterationModel m = constant_gain_model(n, t, kf, kl);
    m.plant.mass_error = 0.3;
    m.plant.actuation_lag = 0.06;
    cases.emplace_back(stem, m);
  }
  return cases;
}

std::vector<std::string> write_frequency_report_data(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& [stem, m] : frequency_report_cases()) {
    const FrequencyResponse r = frequency_response(m, kFrequencyReportPoints);
    write_frequency_csv(folder + "/" + stem + ".csv", m, r, spectral_radius_estimate(m));
    files.push_back(stem + ".csv");
    files.push_back(stem + ".csv.json");
  }
  return files;
}

}  // namespace oilc

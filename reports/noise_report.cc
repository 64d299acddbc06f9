#include "reports/noise_report.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/noise.h"
#include "io/atomic_file.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "model/simulator.h"
#include "oilc_version.h"

namespace oilc {
namespace {

// The report's walking: T_SS = 0.9 s, T_DS = 0.3 s (T_iter = 2.4 s), dt_ILC = 0.02 s (n = 120),
// a 4 ms loop, k_f = 1, the ideal VRP measurement and a 10 % mass error (without a plant error
// the two error signals coincide); sigma = 2 mm. rho <= 0.87 for these gains, so 20 iterations
// are stationary to rho^40 < 0.4 %. (A 10 ms lag instead would give measured-error learning
// rho = 0.94-0.98: far from stationary after any affordable number of iterations.)
constexpr int kSeeds = 200, kIterations = 20, kN = 120;
constexpr double kSigma = 2e-3, kKf = 1.0, kDtIlc = 0.02, kDtS = 0.004, kMassError = 0.1;

struct Interval {
  double mean = 0.0, lo = 0.0, hi = 0.0;  // of the RMS [m]
};

// Per seed: the last iteration's mean squared deviation from the across-seed mean, per waypoint;
// the mean over seeds with a 95 % interval (normal approximation), reported as RMS.
Interval monte_carlo(const std::vector<std::vector<double>>& x) {
  const size_t S = x.size(), n = x.front().size();
  std::vector<double> mean(n, 0.0), stat(S, 0.0);
  for (const auto& s : x) {
    for (size_t j = 0; j < n; ++j) mean[j] += s[j] / S;
  }
  for (size_t s = 0; s < S; ++s) {
    for (size_t j = 0; j < n; ++j) stat[s] += (x[s][j] - mean[j]) * (x[s][j] - mean[j]) / n * S / (S - 1.0);
  }
  double avg = 0.0, var = 0.0;
  for (double v : stat) avg += v / S;
  for (double v : stat) var += (v - avg) * (v - avg) / (S - 1.0);
  const double half = 1.96 * std::sqrt(var / S);
  return {std::sqrt(avg), std::sqrt(std::max(avg - half, 0.0)), std::sqrt(avg + half)};
}

}  // namespace

std::vector<std::string> write_noise_data(const std::string& folder) {
  const std::vector<double> kls = {0.25, 0.5, 0.75, 1.0, 1.25, 1.5};
  const ErrorSignal modes[] = {ErrorSignal::kMeasured, ErrorSignal::kCommanded};
  std::string csv =
      "mode,kl,predicted_rms_offset,predicted_rms_commanded,mc_rms_offset,mc_lo,mc_hi,"
      "mc_rms_commanded,mc_commanded_lo,mc_commanded_hi,asymptote_rms_offset\n";
  for (ErrorSignal mode : modes) {
    for (double kl : kls) {
      SimulationConfig cfg;
      cfg.walk.iterations = kIterations + 2;  // learning stops four phases before the plan ends
      cfg.dt_ilc = kDtIlc;
      cfg.dt_s = kDtS;
      cfg.signal = mode;
      cfg.gains = {kKf, kKf, kl, kl};
      cfg.disturbances.error_noise = kSigma;
      cfg.model_errors.mass_error = kMassError;
      SimulationOptions so;
      so.record_waypoints = true;
      so.stop_after_iterations = kIterations;
      std::vector<std::vector<double>> u(kSeeds), c(kSeeds);
      tbb::parallel_for(0, kSeeds, [&](int seed) {
        SimulationConfig mine = cfg;
        mine.seed = 5000u + static_cast<unsigned>(seed);
        const SimulationResult r = simulate(mine, so);
        for (const WaypointRow& w : r.waypoints) {
          if (w.index / kN != kIterations - 1) continue;
          u[static_cast<size_t>(seed)].push_back(w.learned.y());
          c[static_cast<size_t>(seed)].push_back(w.commanded_before.y());
        }
      });
      IterationModel m = constant_gain_model(kN, 2.4, kKf, kl);
      m.mode = mode;
      m.plant.sample_time = kDtS;
      m.plant.mass_error = kMassError;
      NoiseOptions o;
      o.sigma = kSigma;
      const NoiseStatistics p = noise_statistics(m, o);
      const Interval iu = monte_carlo(u), ic = monte_carlo(c);
      if (p.spectral_radius && std::pow(*p.spectral_radius, 2 * kIterations) > 0.01) {
        throw NumericalError("noise report: k_l = " + std::to_string(kl) +
                             " is not stationary after the simulated iterations");
      }
      char line[512];
      std::snprintf(line, sizeof line, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    error_signal_name(mode), kl, p.rms_offset, p.rms_commanded_error, iu.mean, iu.lo, iu.hi,
                    ic.mean, ic.lo, ic.hi, std::sqrt(offset_variance_asymptote(kKf, kl, kSigma)));
      csv += line;
    }
  }
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["what"] =
      "stationary RMS of u = v_l - v_d and of v_c - v_d (lateral, waypoint instants) under a white "
      "error-signal noise: the Lyapunov prediction of the sampled lifted model against a Monte "
      "Carlo of the closed-loop simulator (last of the iterations, 95 % normal intervals)";
  j["parameters"] = {{"sigma", kSigma},          {"kf", kKf},        {"t_iter", 2.4},
                     {"waypoints", kN},          {"dt_ilc", kDtIlc}, {"dt_s", kDtS},
                     {"mass_error", kMassError}, {"seeds", kSeeds},  {"iterations", kIterations}};
  j["units"] = {{"sigma", "m"},  {"rms", "m"},  {"t_iter", "s"},
                {"dt_ilc", "s"}, {"dt_s", "s"}, {"mass_error", "-"}};
  write_file_atomically(folder + "/noise_vs_kl.csv", [&](std::ostream& os) { os << csv; });
  write_file_atomically(folder + "/noise_vs_kl.csv.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  return {"noise_vs_kl.csv"};
}

}  // namespace oilc

#pragma once
// The Q-filter part of the report (docs/lifted-model.md, "The Q-filter"): what the filter buys
// (the worst-case spectral radius over a box of plant errors) and what it costs (the nominal
// spectral radius, the repetitive residual and the stochastic RMS of the noise analysis), over
// filter widths given as the physical smoothing time dt_ILC sqrt(w / 2).
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "analysis/plant_mismatch.h"

namespace oilc {

/// The settings of the section: the thesis's lateral TORO gains on one axis (k_f = 1 in SS,
/// 0.5 in DS, k_l = 0.5), T_iter = 2.4 s at n = 120 (dt_ILC = 0.02 s, twice the thesis's: the
/// figures are per smoothing time, which refining dt_ILC leaves unchanged), and
///  - robustness: the box mass_error [-0.1, 0.3], actuation_lag [0, 0.06] s (continuous time),
///    searched as `oilc robust` searches it (RobustOptions defaults);
///  - noise: sigma = 2 mm of white error-signal noise, a 10 N lateral push (the repetitive part)
///    on a robot 10 % heavier than the model, sampled at 1 ms, measured-error learning.
struct QFilterStudy {
  IterationModel base;      /**< nominal plant, q_filter 0 */
  IterationModel section41; /**< k_f = k_l = 1 (Section 4.1), for the nominal cost */
  UncertaintyBox box;
  double noise_sigma = 0.0;         /**< [m] */
  double push_force = 0.0;          /**< [N] */
  double noise_mass_error = 0.0;    /**< [-] */
  double noise_sample_time = 0.0;   /**< [s] */
  std::vector<double> smoothing_ms; /**< dt_ILC sqrt(w/2) [ms] */
};
QFilterStudy q_filter_study();

/// The half-width w whose window has standard deviation `smoothing` [s] at `dt_ilc` [s]:
/// w = 2 (smoothing / dt_ilc)^2. InputError unless that is a whole number (to 1e-9).
int q_filter_width_for(double smoothing, double dt_ilc);

struct QFilterRow {
  double smoothing_ms = 0.0;                      /**< dt_ILC sqrt(w/2) [ms] */
  int q_filter = 0;                               /**< w [waypoints] */
  double worst_spectral_radius = 0.0;             /**< over the box (buys) */
  PlantMismatch worst_plant;                      /**< where it is attained */
  double nominal_spectral_radius = 0.0;           /**< the TORO lateral gains, nominal plant (costs) */
  double nominal_spectral_radius_section41 = 0.0; /**< k_f = k_l = 1 */
  double repetitive_residual = 0.0;               /**< [m], noise analysis */
  double stochastic_rms = 0.0;                    /**< [m] */
  double rms_offset = 0.0;                        /**< [m] */
};

/// One row per smoothing time of `study`.
std::vector<QFilterRow> q_filter_rows(const QFilterStudy& study);

/// Writes q_filter.csv and its sidecar q_filter.csv.json into `folder`; returns the file names.
std::vector<std::string> write_q_filter_data(const std::string& folder);

}  // namespace oilc

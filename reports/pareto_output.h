#pragma once
// JSON, text and CSV of `oilc tune --objective pareto` (docs/gain-selection.md, "Choosing k_l by
// the trade-off"): the front of convergence against noise and every point evaluated.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "analysis/pareto.h"

namespace oilc {

/// One point: kl, kf_ds, converges, worst_spectral_radius, spectral_radius_per_t_iter,
/// iterations_to_10x (null when absent), stochastic_rms [m] (null when not converging),
/// stochastic_rms_per_t_iter, on_front, round.
nlohmann::json pareto_point_json(const ParetoPoint& p);

/// Keys objective ("pareto"), convergence, noise_sigma, t_iter, tune, points, refine, kl_range,
/// kf_ds_range, kl_spacing, kf_ds_spacing, over_uncertainty_box, evaluated, front (the front's
/// points by increasing convergence objective), units, model.
nlohmann::json pareto_json(const ParetoSpec& s, const ParetoResult& r);

/// The front as a table, and how many points were evaluated.
void print_pareto(std::ostream& out, const ParetoSpec& s, const ParetoResult& r);

/// CSV kl,kf_ds,converges,worst_spectral_radius,iterations_to_10x,stochastic_rms,on_front,round
/// (every point evaluated, by k_l then k_f in DS; an absent value is an empty field) and the
/// sidecar PATH.json (pareto_json plus "csv": rows, bytes, fnv1a64, and the keys of `extra`),
/// committed as one pair.
void write_pareto_csv(const ParetoSpec& s, const ParetoResult& r, const std::string& path,
                      const nlohmann::json& extra = nlohmann::json::object());

}  // namespace oilc

#pragma once
// JSON and text for `oilc eig`: the spectrum, the physical transient figures and the shift of rho.
// `oilc fixed-point`: reports/fixed_point_output.h.
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "analysis/spectrum_routes.h"
#include "analysis/transient_metrics.h"

namespace oilc {

nlohmann::json spectrum_json(const IterationModel& m, const SpectrumReport& r);

/// What `oilc eig` reports beside the spectrum, where it applies: the physical transient figures
/// (m per m, dt_ILC-invariant, lateral axis; docs/lifted-model.md) when the norms were computed,
/// rho < 1, no turning (with the Q-filter too) and n <= 2000 (each iteration
/// examined costs two n^3 products), from the
/// original and from the learned reference; and how far rho sits from |k_f - k_l| to first order
/// (constant gains, one axis, k_f != k_l).
struct EigenExtras {
  std::optional<TransientMetrics> transient, transient_on_learned;
  std::optional<double> first_order_rho, continuum_rho, shift_parameter;
};
/// `from_learned_reference` false leaves transient_on_learned out (the text prints only the other):
/// each costs up to 200 n^3 products.
EigenExtras eigen_extras(const IterationModel& m, const SpectrumReport& r,
                         bool from_learned_reference = true);
/// spectrum_json with the extras (keys transient_metrics, transient_metrics_on_learned_reference,
/// rho_shift; null where they do not apply).
nlohmann::json eig_json(const IterationModel& m, const SpectrumReport& r, const EigenExtras& x);
/// The text of `oilc eig`, the transient figures included where they apply.
void print_spectrum(std::ostream& out, const IterationModel& m, const SpectrumReport& r, int max_listed,
                    const EigenExtras& x = {});

}  // namespace oilc

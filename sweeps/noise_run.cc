#include "sweeps/noise_run.h"

#include "analysis/fixed_point.h"
#include "sweeps/work_cost.h"

namespace oilc {

NoiseStatistics run_noise(const NoiseRequest& q) {
  require_option_value(option_row(noise_option_table(), "force_lateral"), q.force_lateral);
  NoiseOptions o = q.options;
  validate(o);
  o.method = parse_noise_method(option_name(q.front_end, "route"), q.route);
  o.disturbance = disturbance_of_force(q.force_lateral, q.model.b, o.mass);
  static std::ostream nowhere(nullptr);  // a stream without a buffer writes nothing
  require_feasible(noise_cost(q.model, o), option_name(q.front_end, "waypoints"), q.force,
                   q.estimate != nullptr ? *q.estimate : nowhere, q.label);
  return noise_statistics(q.model, o);
}

}  // namespace oilc

#pragma once
// `oilc noise` and `oilc.noise` as one library call: the options beside the model as the user
// gave them (a NoiseRequest, its rows in noise_option_table()), checked in one order (the
// ranges, the route, the cost), then the stationary statistics. The front ends only parse their
// arguments into the request and print or convert the statistics.
#include <ostream>
#include <string>

#include "analysis/iteration_model.h"
#include "analysis/noise.h"
#include "model/option_table.h"

namespace oilc {

struct NoiseRequest {
  FrontEnd front_end = FrontEnd::kCommandLine; /**< how a refusal names the options */
  std::string label = "oilc noise";            /**< of the cost estimate's lines */
  IterationModel model;
  /// sigma, mass, the disturbances' stds (`disturbance` is set from force_lateral).
  NoiseOptions options;
  double force_lateral = kDefaultNoiseForce; /**< [N] */
  std::string route = kNoiseRouteChoices[0];
  bool force = false;               /**< run work beyond the cost limits */
  std::ostream* estimate = nullptr; /**< where the cost estimate is printed; nullptr: nowhere */
};

/// InputError naming the option (its range from noise_option_table()), ResourceLimitError naming
/// waypoints; NumericalError as noise_statistics.
NoiseStatistics run_noise(const NoiseRequest& request);

}  // namespace oilc

#include "analysis/plant_mismatch.h"

#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {

bool UncertaintyBox::is_point() const {
  return mass_error.first == mass_error.second && height_error.first == height_error.second &&
         actuation_lag.first == actuation_lag.second && delay_samples.first == delay_samples.second;
}

bool PlantMismatch::is_nominal() const {
  return mass_error == 0.0 && height_error == 0.0 && actuation_lag == 0.0 && delay_samples == 0 &&
         measurement == MeasurementKind::kIdeal && sample_time == 0.0;
}

double height_scale(const PlantMismatch& p, double b, double gravity) {
  const double dz = b * b * gravity;
  return (dz + p.height_error) / dz;
}

namespace {
// The ranges of the mismatch keys, looked up once (validate runs once per spectrum).
struct PlantRanges {
  const ParameterSpec &mass, &height, &lag, &delay, &cutoff, &dt;
};
const PlantRanges& plant_ranges() {
  static const PlantRanges r{
      simulation_parameter("model.mass_error"),           simulation_parameter("model.height_error"),
      simulation_parameter("model.actuation_lag"),        simulation_parameter("model.delay_samples"),
      simulation_parameter("measurement.lowpass_cutoff"), simulation_parameter("sim.dt")};
  return r;
}
void require_key_range(const std::string& flag, const ParameterSpec& s, double value) {
  require_in_range(flag, value, s.min, s.max, s.unit);
}
}  // namespace

void validate(const PlantMismatch& p, double waypoint_duration) {
  const PlantRanges& r = plant_ranges();
  require_key_range("mass-error", r.mass, p.mass_error);
  require_key_range("height-error", r.height, p.height_error);
  require_key_range("actuation-lag", r.lag, p.actuation_lag);
  if (p.sample_time == 0.0 && p.actuation_lag > 0.0 && p.actuation_lag < kShortestContinuousLag) {
    std::ostringstream os;
    os << "in continuous time a lag must be 0 or >= " << kShortestContinuousLag
       << " s (shorter ones are no lag to the learning), got " << p.actuation_lag;
    throw InputError("actuation-lag", os.str());
  }
  require_int_in_range("delay-samples", p.delay_samples, static_cast<long>(r.delay.min),
                       static_cast<long>(r.delay.max));
  require_key_range("lowpass-cutoff", r.cutoff, p.lowpass_cutoff);
  require_finite("sample-time", p.sample_time);
  if (p.sample_time < 0.0) throw InputError("sample-time", "must be >= 0 s (0: continuous time)");
  if (p.sample_time > 0.0) {
    require_in_range("sample-time", p.sample_time, r.dt.min, r.dt.max, r.dt.unit);
    require_whole_multiple("sample-time", waypoint_duration, p.sample_time,
                           "the waypoint duration T = T_iter / n must be a whole multiple of it");
  } else if (p.delay_samples > 0) {
    throw InputError("delay-samples", "a delay in control samples needs --sample-time > 0");
  }
}

}  // namespace oilc

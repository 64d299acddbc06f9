#pragma once
// The configuration keys of `oilc simulate --plant humanoid` (docs/configuration.md): every key of
// the point mass that applies to a robot (walking, learning, measurement, disturbances), with the
// humanoid's own default of model.b, and the `humanoid.` keys of the robot and its plant.
#include <string>
#include <vector>

#include "humanoid/humanoid_plant.h"
#include "model/parameters.h"

namespace oilc::humanoid {

/// Atlas's CoM height in its standing posture [m]: knees bent 0.48 rad. The thesis's
/// b = 0.3112 s (TORO) puts the CoM at b^2 g = 0.95 m, where Atlas's knees (220 N m in the URDF)
/// saturate in single support and the robot collapses (docs/humanoid.md).
inline constexpr double kAtlasComHeight = 1.10;

/// The humanoid's keys: the simulator's table (model.b defaulting to sqrt(kAtlasComHeight / g))
/// followed by the `humanoid.` keys, in documentation order.
const std::vector<ParameterSpec>& humanoid_parameters();

/// Keys of the point mass that have no meaning on the humanoid (its model errors are the mass
/// table, its mass the URDF's, its CoP offsets its own dynamics), with the reason.
struct PointMassOnlyKey {
  const char* key;
  const char* reason;
};
const std::vector<PointMassOnlyKey>& point_mass_only_keys();

/// The humanoid's settings from its keys. InputError naming the key for a point-mass-only key
/// that is not at its default, and for bad values.
HumanoidSettings to_humanoid_settings(const ParameterSet& p);

}  // namespace oilc::humanoid

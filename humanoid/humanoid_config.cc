#include "humanoid/humanoid_config.h"

#include <cmath>

#include "model/defaults.h"
#include "model/errors.h"

namespace oilc::humanoid {

using namespace parameter_specs;

const std::vector<ParameterSpec>& humanoid_parameters() {
  static const std::vector<ParameterSpec> specs = [] {
    std::vector<ParameterSpec> s = simulation_parameters();
    for (ParameterSpec& p : s) {
      if (p.key == "model.b") {
        p.default_value = default_text(std::sqrt(kAtlasComHeight / defaults::kGravity));
        p.description += "; the humanoid's default puts Atlas's CoM at 1.10 m (docs/humanoid.md)";
      }
    }
    s.push_back(
        path("humanoid.urdf",
             "URDF of the robot (not given: Atlas, atlas_v3_no_head.urdf where Debian's dart-doc installs "
             "DART's data); its folder's ground.urdf is the ground, if it has one"));
    s.push_back(text("humanoid.left_foot", "l_foot", "link of the left foot"));
    s.push_back(text("humanoid.right_foot", "r_foot", "link of the right foot"));
    s.push_back(choice("humanoid.sole", {"box", "points", "mesh"},
                       "contact geometry of each sole: a thin box under the foot's collision geometry, four "
                       "corner spheres, or the URDF's collision mesh (several times slower)"));
    s.push_back(real("humanoid.friction", 0.8, 0.05, 3.0, "", "Coulomb friction of soles and ground"));
    s.push_back(choice("humanoid.mass_errors", {"table", "none", "scaled"},
                       "link masses of the simulated robot: Table A.1's redistribution (constant total "
                       "mass), the URDF's, or the table's changes times humanoid.mass_scale"));
    s.push_back(
        path("humanoid.mass_table",
             "YAML map link: mass [kg] of the simulated robot (not given: Table A.1 mapped to Atlas's "
             "links, docs/humanoid.md); it must keep the total mass"));
    s.push_back(real("humanoid.mass_scale", 1.0, 0.0, 10.0, "",
                     "humanoid.mass_errors = scaled: each link gets original + scale (table - original)"));
    s.push_back(real("humanoid.step_height", 0.05, 0.005, 0.3, "m", "swing-foot height at mid-swing"));
    s.push_back(real("humanoid.contact_cfm", 1e-3, 1e-9, 1.0, "",
                     "DART's constraint force mixing of the contacts; its default 1e-5 gives one-sample "
                     "contact-force spikes (docs/humanoid.md)"));
    s.push_back(real("humanoid.fall_drop", 0.25, 0.01, 2.0, "m",
                     "a fall: the pelvis this far below its standing height (ends the run)"));
    s.push_back(real("humanoid.fall_tilt", 45.0, 1.0, 90.0, "deg",
                     "a fall: the pelvis tilted this far from upright (ends the run)"));
    return s;
  }();
  return specs;
}

const std::vector<PointMassOnlyKey>& point_mass_only_keys() {
  static const std::vector<PointMassOnlyKey> keys = {
      {"robot.mass", "the humanoid's mass is its URDF's"},
      {"model.mass_error", "the humanoid's model errors are its mass table (humanoid.mass_errors)"},
      {"model.height_error", "the humanoid's model errors are its mass table (humanoid.mass_errors)"},
      {"model.actuation_lag", "the humanoid realises the force through its own dynamics"},
      {"model.delay_samples", "the humanoid realises the force through its own dynamics"},
      {"disturbance.cop_offset_lateral", "the humanoid's CoP moves by its own dynamics"},
      {"disturbance.cop_offset_sagittal", "the humanoid's CoP moves by its own dynamics"},
      {"disturbance.cop_offset_std", "the humanoid's CoP moves by its own dynamics"},
  };
  return keys;
}

HumanoidSettings to_humanoid_settings(const ParameterSet& p) {
  for (const PointMassOnlyKey& k : point_mass_only_keys()) {
    if (!p.is_default(k.key)) {
      throw InputError(k.key,
                       std::string("applies to the point mass (--plant point-mass) only: ") + k.reason);
    }
  }
  HumanoidSettings h;
  h.robot.urdf = p.text("humanoid.urdf").empty() ? default_urdf() : p.text("humanoid.urdf");
  h.robot.left_foot = p.text("humanoid.left_foot");
  h.robot.right_foot = p.text("humanoid.right_foot");
  const std::string& sole = p.text("humanoid.sole");
  h.robot.sole = sole == "box" ? SoleShape::kBox : sole == "points" ? SoleShape::kPoints : SoleShape::kMesh;
  h.robot.friction = p.real("humanoid.friction");
  const std::string& errors = p.text("humanoid.mass_errors");
  h.mass_errors = errors == "table"  ? MassErrors::kTable
                  : errors == "none" ? MassErrors::kNone
                                     : MassErrors::kScaled;
  h.mass_table = p.text("humanoid.mass_table");
  h.mass_scale = p.real("humanoid.mass_scale");
  if (h.mass_errors != MassErrors::kScaled && !p.is_default("humanoid.mass_scale")) {
    throw InputError("humanoid.mass_scale", "needs humanoid.mass_errors = scaled");
  }
  if (h.mass_errors == MassErrors::kNone && !h.mass_table.empty()) {
    throw InputError("humanoid.mass_table", "is not used with humanoid.mass_errors = none");
  }
  h.step_height = p.real("humanoid.step_height");
  h.fall_drop = p.real("humanoid.fall_drop");
  h.fall_tilt = p.real("humanoid.fall_tilt");
  h.contact_cfm = p.real("humanoid.contact_cfm");
  return h;
}

}  // namespace oilc::humanoid

#pragma once
// The humanoid plant (docs/humanoid.md): a floating-base multi-body robot in DART, on the
// ground, under gravity, DART's contacts with Coulomb friction and the configured external
// forces (the push, the touchdown pulses), and nothing else: no welded feet, no forces or
// torques on its base but those. The whole-body controller (humanoid/whole_body_controller.h),
// with the URDF's masses as its model, turns the DCM controller's commanded force into joint
// torques; the simulated robot has its link masses redistributed by the mass table.
#include <dart/simulation/World.hpp>

#include <memory>
#include <optional>
#include <string>

#include "humanoid/foot_schedule.h"
#include "humanoid/robot.h"
#include "humanoid/whole_body_controller.h"
#include "model/walking_plant.h"

namespace oilc::humanoid {

enum class MassErrors { kNone, kTable, kScaled };

/// The humanoid's own settings (the `humanoid.` configuration keys, humanoid/humanoid_config.h).
struct HumanoidSettings {
  RobotDescription robot;
  MassErrors mass_errors = MassErrors::kTable; /**< the thesis's whole-body simulation used Table A.1 */
  std::string mass_table;                      /**< a YAML file link: mass [kg]; "" = Table A.1 on Atlas */
  double mass_scale = 1.0;                     /**< kScaled: original + scale (table - original) [-] */
  double step_height = 0.05;                   /**< swing-foot apex above the ground [m] */
  double fall_drop = 0.25; /**< a fall: the pelvis this far below its standing height [m] */
  double fall_tilt = 45.0; /**< a fall: the pelvis tilted this far from upright [deg] */
  /// DART's constraint force mixing of contacts (a relative softening of the contact LCP) [-].
  /// DART's default 1e-5 gives single-sample contact-force spikes when the set of contact points
  /// changes, which the force-sensor VRP passes to the learner (docs/humanoid.md).
  double contact_cfm = 1e-3;
  WholeBodyGains gains;
};

/// A link whose mass the table changed.
struct LinkMass {
  std::string link;
  double model = 0.0;     /**< the URDF's (the controller's) [kg] */
  double simulated = 0.0; /**< the simulated robot's [kg] */
};

/// The contact state after a sample.
struct FootContact {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(); /**< total contact force on the foot [N] */
  Eigen::Vector3d cop = Eigen::Vector3d::Zero();   /**< centre of pressure (valid when force.z() > 0) [m] */
  int points = 0;                                  /**< contact points DART found */
};

class HumanoidPlant final : public WalkingPlant {
 public:
  /// Builds the world and puts the robot standing at the plan's start: soles flat on their
  /// footholds, the controller's CoM at the plan's initial CoM, at rest. `dt`: DART's time step,
  /// the control sample [s]; `gravity` [m/s^2].
  HumanoidPlant(const HumanoidSettings& settings, const StepPlan& plan, double dt, double gravity,
                const Disturbances& disturbances, unsigned seed);
  ~HumanoidPlant() override;

  PointMassState estimate() const override;
  Eigen::Vector3d true_com() const override;
  double true_mass() const override;
  ForceBreakdown advance(double t, double dt, const Eigen::Vector3d& commanded, const Phase& phase) override;
  std::optional<Fall> fall() const override { return fall_; }

  double model_mass() const;                   /**< the controller's model [kg] (the URDF's) */
  double mass_moved() const { return moved_; } /**< mass the table moved between links [kg] */
  /// The links whose masses differ between the controller's model and the simulated robot.
  std::vector<LinkMass> changed_masses() const;
  const FootContact& contact(int foot) const { return contact_[foot]; }
  /// What the whole-body controller asked for at the last sample (its torques were applied).
  const WholeBodyCommand& last_command() const { return controller_->command(); }
  /// Samples in which a joint torque was clipped to the URDF's limit.
  long torque_limited_samples() const { return torque_limited_; }
  const Robot& robot() const { return robot_; }
  /// Wall-clock time spent in the whole-body controller and in DART's world step, per sample [s].
  double controller_time_per_sample() const { return samples_ ? controller_seconds_ / samples_ : 0.0; }
  double world_time_per_sample() const { return samples_ ? world_seconds_ / samples_ : 0.0; }
  const Eigen::VectorXd& standing() const { return q0_; }

 private:
  void read_contacts();
  void check_fall(double t);

  HumanoidSettings settings_;
  Robot robot_;  // the simulated robot
  std::unique_ptr<WholeBodyController> controller_;
  FootSchedule schedule_;
  ExternalForces external_;
  dart::simulation::WorldPtr world_;
  Eigen::VectorXd q0_;
  double standing_pelvis_height_ = 0.0;
  double moved_ = 0.0;
  FootContact contact_[2];
  long torque_limited_ = 0;
  long samples_ = 0;
  double controller_seconds_ = 0.0, world_seconds_ = 0.0;
  std::optional<Fall> fall_;
};

}  // namespace oilc::humanoid

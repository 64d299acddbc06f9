#pragma once
// Whole-body torque controller of the humanoid plant (docs/humanoid.md), in the spirit of the
// passivity-based balancer that turns the DCM controller's commanded force (2.5) into joint
// torques on TORO ([HRO16], [MEG+19]). Each control sample it solves one quadratic programme on
// its model, the robot as the URDF describes it:
//   variables: the joint accelerations qdd (base included) and the contact forces, each corner of
//     each sole in contact carrying f_k = sum_e lambda_{k,e} g_e, g_e the four edges of a
//     friction pyramid inscribed in the friction cone, lambda >= 0 (so every force lies in its
//     cone and every CoP inside its sole);
//   equality constraints: the floating-base rows of M(q) qdd + h(q, qd) = S^T tau + J_c^T f (the
//     robot's momentum changes only by the contact forces) and still stance soles;
//   objective, weighted least squares: the total contact force F_c - m g (the DCM controller's
//     force, the heaviest task), the swing foot's acceleration (an impedance about the foot
//     schedule), the pelvis orientation, a joint posture impedance and a small regularisation.
// The moment about the CoM is not asked for (the thesis uses no angular momentum strategy): the
// CoP under each foot goes where the motion needs it, within the sole. The equality constraints
// are eliminated (null spaces), the free accelerations minimised in closed form, and the
// remaining problem in lambda alone is a non-negative least-squares problem (humanoid/nnls.h).
// The torques of the actuated joints follow from the model's dynamics and are clipped to the
// URDF's limits. The controller reads the state (q, qd) of the simulated robot and computes the
// CoM and the DCM the DCM controller uses.
#include <Eigen/Core>
#include <memory>

#include "humanoid/foot_schedule.h"
#include "humanoid/robot.h"

namespace oilc::humanoid {

/// Gains of the whole-body controller; the defaults are for a robot of Atlas's size.
struct WholeBodyGains {
  double friction = 0.5;                /**< friction coefficient it assumes (inside the ground's) [-] */
  double swing_stiffness = 900.0;       /**< swing-foot task: acceleration per position error [1/s^2] */
  double swing_damping = 60.0;          /**< swing-foot task: acceleration per velocity error [1/s] */
  double orientation_stiffness = 100.0; /**< pelvis task: angular acceleration per error [1/s^2] */
  double orientation_damping = 20.0;    /**< [1/s] */
  double posture_stiffness = 50.0;      /**< joint posture task [1/s^2] */
  double posture_damping = 14.0;        /**< [1/s] */
  double stance_damping = 20.0;         /**< stance soles: acceleration per sole velocity [1/s] */
  /// Task weights of the least squares, on accelerations [m/s^2, rad/s^2]; the force task is
  /// weighed as the CoM acceleration it means, (F - F_d) / m.
  double force_weight = 30.0;
  double swing_weight = 10.0;
  double orientation_weight = 3.0;
  double posture_weight = 1.0;
  double regularisation = 1e-2;       /**< on every joint acceleration [-] */
  double force_regularisation = 1e-3; /**< on every lambda, per m/s^2 of CoM acceleration [-] */
};

/// What the controller is asked for at one control sample.
struct WholeBodyTargets {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(); /**< commanded total force on the CoM, F_c (2.5) [N] */
  FootMotion feet[2];                              /**< the foot schedule at this sample */
  double heading = 0.0;                            /**< desired yaw of the pelvis [rad] */
};

struct WholeBodyCommand {
  Eigen::VectorXd torque;       /**< generalised forces, zero on the floating base [N m] */
  Eigen::VectorXd acceleration; /**< the generalised accelerations it planned, base included */
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero(); /**< total contact force it planned for [N] */
  /// Each foot's planned contact force and its centre of pressure, from the corner forces (zero
  /// for a swing foot) [N], [m]: what the torques ask the ground for.
  Eigen::Vector3d foot_force[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d cop[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  bool torque_limited = false; /**< some joint torque was clipped to its limit */
};

class WholeBodyController {
 public:
  /// Takes the controller's model (the nominal robot) and the standing configuration q0 whose
  /// joint angles the posture task holds.
  WholeBodyController(Robot model, const Eigen::VectorXd& q0, const WholeBodyGains& gains = {});
  ~WholeBodyController();

  /// The measured state of the simulated robot, in the model's generalised coordinates.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  /// The model's CoM and its velocity at the state set (what the DCM controller uses) [m], [m/s].
  Eigen::Vector3d com() const;
  Eigen::Vector3d com_velocity() const;
  double mass() const { return model_.mass; }
  const Robot& model() const { return model_; }

  /// Torques for the targets, at the state set last.
  const WholeBodyCommand& compute(const WholeBodyTargets& targets);
  const WholeBodyCommand& command() const { return command_; } /**< the last computed */

 private:
  struct Work;
  Robot model_;
  Eigen::VectorXd q0_;
  WholeBodyGains gains_;
  Eigen::VectorXd lower_, upper_;  // torque limits [N m]
  WholeBodyCommand command_;
  std::unique_ptr<Work> work_;
};

/// The standing configuration: both soles flat on the ground at the schedule's initial footholds,
/// the model's CoM at `com`, the pelvis upright and the other joints at `posture` (a
/// configuration of the same size; its base part is ignored). Damped Gauss-Newton on the model;
/// NumericalError if it does not reach the footholds and the CoM to 0.1 mm.
Eigen::VectorXd standing_configuration(Robot& model, const Eigen::Vector3d& com,
                                       const Eigen::Vector3d feet[2], const Eigen::VectorXd& posture);

}  // namespace oilc::humanoid

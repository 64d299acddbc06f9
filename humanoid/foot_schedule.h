#pragma once
// Where each foot is, and when it is on the ground, for a step plan (docs/humanoid.md). The
// plan's SS VRP waypoints are the footholds (the VRP of an SS phase sits on the centre of the
// stance sole); a foot is in contact except over the SS phases in which the other foot stands,
// when it swings from its foothold to the next one: horizontally by a quintic (rest to rest) and
// vertically by h 64 s^3 (1 - s)^3 (height h at mid-swing), s = (t - t_start) / T_SS, so that
// lift-off and touchdown are at rest.
#include <Eigen/Core>
#include <vector>

#include "model/step_plan.h"

namespace oilc::humanoid {

/// The desired motion of one foot's sole centre at one instant, in the world.
struct FootMotion {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     /**< sole centre [m] (z = 0 on the ground) */
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();     /**< [m/s] */
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero(); /**< [m/s^2] */
  double yaw = 0.0;                                       /**< heading of the foot [rad] */
  double yaw_rate = 0.0;                                  /**< [rad/s] */
  double yaw_acceleration = 0.0;                          /**< [rad/s^2] */
  bool contact = true;                                    /**< planned on the ground */
};

class FootSchedule {
 public:
  /// `step_height`: h above [m], > 0.
  FootSchedule(const StepPlan& plan, double step_height);
  /// Foot 0 (left) or 1 (right) at time t [s].
  FootMotion at(int foot, double t) const;
  /// The foothold of the foot at t = 0 (both feet stand at the plan's start) [m].
  Eigen::Vector3d initial(int foot) const { return steps_[static_cast<size_t>(foot)].front().to; }

 private:
  struct Step {
    double t_start = 0.0, t_end = 0.0;   /**< the swing [s]; t_end = t_start: standing */
    Eigen::Vector3d from, to;            /**< footholds [m] */
    double yaw_from = 0.0, yaw_to = 0.0; /**< [rad] */
  };
  std::vector<Step> steps_[2];  // per foot, in time order; the first one is the initial stand
  double height_;
};

}  // namespace oilc::humanoid

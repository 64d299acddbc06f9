#include "humanoid/foot_schedule.h"

#include <algorithm>
#include <cmath>

#include "model/errors.h"

namespace oilc::humanoid {
namespace {

Eigen::Vector3d on_ground(const Eigen::Vector3d& v) { return {v.x(), v.y(), 0.0}; }

// Quintic rest-to-rest blend s(u), u in [0, 1], and its first two derivatives in u.
void quintic(double u, double& s, double& ds, double& dds) {
  s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  ds = 30.0 * u * u * (1.0 - u) * (1.0 - u);
  dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

// Lift profile 64 u^3 (1 - u)^3 (1 at u = 1/2) and its first two derivatives in u.
void lift(double u, double& z, double& dz, double& ddz) {
  const double a = u * (1.0 - u), da = 1.0 - 2.0 * u;
  z = 64.0 * a * a * a;
  dz = 192.0 * a * a * da;
  ddz = 192.0 * (2.0 * a * da * da - 2.0 * a * a);
}

}  // namespace

FootSchedule::FootSchedule(const StepPlan& plan, double step_height) : height_(step_height) {
  require_positive("humanoid.step_height", step_height, "m");
  const std::vector<Phase>& ph = plan.phases();
  const Eigen::Vector3d start = on_ground(ph.front().v_start);
  const Eigen::Vector3d final_stand = on_ground(ph.back().v_start);
  // The first SS stands on the left foot (StepPlan): the right one starts mirrored about the start.
  Eigen::Vector3d where[2];
  double yaw[2] = {0.0, 0.0};
  bool placed_left = false;
  for (const Phase& p : ph) {
    if (p.kind == PhaseKind::kSingleSupport && p.side == +1) {
      where[0] = on_ground(p.v_start);
      placed_left = true;
      break;
    }
  }
  if (!placed_left)
    throw InputError("walking.iterations", "the plan has no single support phase to stand on");
  where[1] = 2.0 * start - where[0];
  for (int f = 0; f < 2; ++f) steps_[f].push_back({0.0, 0.0, where[f], where[f], 0.0, 0.0});

  for (size_t k = 0; k < ph.size(); ++k) {
    const Phase& p = ph[k];
    if (p.kind != PhaseKind::kSingleSupport) continue;
    const int stance = p.side > 0 ? 0 : 1, swing = 1 - stance;
    const int swing_side = swing == 0 ? +1 : -1;
    Eigen::Vector3d target = 2.0 * final_stand - on_ground(p.v_start);  // set beside the stance foot
    double target_yaw = p.heading;
    for (size_t j = k + 1; j < ph.size(); ++j) {
      if (ph[j].kind == PhaseKind::kSingleSupport && ph[j].side == swing_side) {
        target = on_ground(ph[j].v_start);
        target_yaw = ph[j].heading;
        break;
      }
    }
    steps_[swing].push_back(
        {p.t_start, p.t_start + p.duration, where[swing], target, yaw[swing], target_yaw});
    where[swing] = target;
    yaw[swing] = target_yaw;
  }
}

FootMotion FootSchedule::at(int foot, double t) const {
  const std::vector<Step>& steps = steps_[static_cast<size_t>(foot)];
  FootMotion m;
  // The last step that has begun by t.
  size_t i = 0;
  while (i + 1 < steps.size() && steps[i + 1].t_start <= t + kPhaseTimeTolerance) ++i;
  const Step& s = steps[i];
  if (t >= s.t_end - kPhaseTimeTolerance || s.t_end <= s.t_start) {
    m.position = s.to;
    m.yaw = s.yaw_to;
    return m;
  }
  const double duration = s.t_end - s.t_start;
  const double u = std::clamp((t - s.t_start) / duration, 0.0, 1.0);
  double b, db, ddb, z, dz, ddz;
  quintic(u, b, db, ddb);
  lift(u, z, dz, ddz);
  const Eigen::Vector3d d = s.to - s.from;
  m.position = s.from + b * d + Eigen::Vector3d(0, 0, height_ * z);
  m.velocity = (db * d + Eigen::Vector3d(0, 0, height_ * dz)) / duration;
  m.acceleration = (ddb * d + Eigen::Vector3d(0, 0, height_ * ddz)) / (duration * duration);
  m.yaw = s.yaw_from + b * (s.yaw_to - s.yaw_from);
  m.yaw_rate = db * (s.yaw_to - s.yaw_from) / duration;
  m.yaw_acceleration = ddb * (s.yaw_to - s.yaw_from) / (duration * duration);
  m.contact = false;
  return m;
}

}  // namespace oilc::humanoid

#include "model/step_plan.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "model/errors.h"
#include "model/geometry.h"
#include "model/limits.h"

namespace oilc {
namespace {

Eigen::Vector3d planar(const Eigen::Vector2d& p, double z) { return {p.x(), p.y(), z}; }

void validate(const WalkParameters& p) {
  require_positive("walking.t_ss", p.single_support, "s");
  require_positive("walking.t_ds", p.double_support, "s");
  require_positive("walking.start_transfer", p.start_transfer, "s");
  require_finite("walking.stand_hold", p.stand_hold);
  if (p.stand_hold < 0) throw InputError("walking.stand_hold", "must be >= 0 s");
  require_positive("model.b", p.b, "s");
  require_positive("model.gravity", p.gravity, "m/s^2");
  require_int_in_range("walking.iterations", p.iterations, 1, limits::kMaxWalkIterations);
  require_finite("walking.step_length", p.step_length);
  require_finite("walking.step_lateral", p.step_lateral);
  require_finite("walking.foot_separation", p.foot_separation);
  require_finite("walking.turn_angle", p.turn_angle);
}

}  // namespace

StepPlan::StepPlan(const WalkParameters& p) : params_(p) {
  validate(p);
  vrp_height_ = p.b * p.b * p.gravity;
  lay_out_phases();
  place_dcm_waypoints();
  place_continuity_waypoint();
  place_com();
}

void StepPlan::add_phase(PhaseKind kind, double duration, const Eigen::Vector3d& v0,
                         const Eigen::Vector3d& v1, int iteration, double heading, bool transition,
                         int side) {
  Phase ph{};
  ph.side = side;
  ph.kind = kind;
  ph.t_start = phases_.empty() ? 0.0 : phases_.back().t_start + phases_.back().duration;
  ph.duration = duration;
  ph.v_start = v0;
  ph.v_end = v1;
  ph.iteration = iteration;
  ph.heading = heading;
  ph.transition_index = transition ? ++transition_count_ : 0;
  phases_.push_back(ph);
}

void StepPlan::lay_out_phases() {
  const WalkParameters& p = params_;
  const double half = 0.5 * p.foot_separation;

  // Walker frames of the steps: frame j has heading psi_j = j * dalpha / 2 and origin p_j.
  // Step j >= 1 moves the swing foot (right for odd j, left for even j) to p_j +- half.
  const int steps = 2 * p.iterations;
  std::vector<Eigen::Vector2d> origin(steps + 1);
  std::vector<double> heading(steps + 1);
  origin[0] = Eigen::Vector2d::Zero();
  heading[0] = 0.0;
  for (int j = 1; j <= steps; ++j) {
    heading[j] = heading[j - 1] + 0.5 * p.turn_angle;
    origin[j] = origin[j - 1] + rotate_planar(heading[j], {p.step_length, p.step_lateral});
  }
  auto foot = [&](int j) {  // stance foot placed by step j (j = 0: initial left foot)
    const double side = (j % 2 == 0) ? half : -half;
    return planar(origin[j] + rotate_planar(heading[j], {0.0, side}), vrp_height_);
  };
  const Eigen::Vector3d start = planar(origin[0], vrp_height_);  // standing: VRP = DCM = CoM at the midpoint

  const Eigen::Vector3d left0 = foot(0);
  add_phase(PhaseKind::kStartTransfer, p.start_transfer, start, start, -1, 0.0, true,
            0);  // v_end: continuity
  add_phase(PhaseKind::kDoubleSupport, p.double_support, start, left0, -1, 0.0, true, +1);
  for (int i = 0; i < p.iterations; ++i) {
    const Eigen::Vector3d left = foot(2 * i), right = foot(2 * i + 1), next = foot(2 * i + 2);
    const double h = heading[2 * i];
    add_phase(PhaseKind::kSingleSupport, p.single_support, left, left, i, h, true, +1);
    add_phase(PhaseKind::kDoubleSupport, p.double_support, left, right, i, h, true, -1);
    add_phase(PhaseKind::kSingleSupport, p.single_support, right, right, i, h, true, -1);
    add_phase(PhaseKind::kDoubleSupport, p.double_support, right, next, i, h, true, +1);
  }
  // Closing step: the right foot is set beside the left one, then the VRP moves to their middle.
  const Eigen::Vector3d last_left = foot(steps);
  const Eigen::Vector3d middle = planar(origin[steps], vrp_height_);
  add_phase(PhaseKind::kSingleSupport, p.single_support, last_left, last_left, p.iterations, heading[steps],
            true, +1);
  add_phase(PhaseKind::kDoubleSupport, p.double_support, last_left, middle, p.iterations, heading[steps],
            true, 0);
  walk_end_ = phases_.back().t_start + phases_.back().duration;
  // The stand phase needs a positive duration even without a hold.
  constexpr double kShortestStand = 1e-9;  // [s]
  add_phase(PhaseKind::kStand, std::max(p.stand_hold, kShortestStand), middle, middle, p.iterations,
            heading[steps], false, 0);
  end_time_ = walk_end_ + p.stand_hold;
  oilc_start_ = phases_[2].t_start;
}

void StepPlan::place_dcm_waypoints() {
  // Backward from the terminal standing DCM (2.8): the stand phase ends at the feet's middle.
  Eigen::Vector3d xi = phases_.back().v_end;
  for (int k = static_cast<int>(phases_.size()) - 1; k >= 2; --k) {
    Phase& ph = phases_[k];
    ph.xi_end = xi;
    const DcmCoefficients c = dcm_coefficients(params_.order, 0.0, ph.duration, params_.b);
    xi = c.alpha * ph.v_start + c.beta * ph.v_end + c.gamma * xi;
    ph.xi_start = xi;
  }
}

void StepPlan::place_continuity_waypoint() {
  // Continuity waypoint of [EMO17]: choose v_e of phase 1 (= v_s of phase 2) so that the DCM of
  // phase 1 starts at the standing point:
  //   xi_2(0) = a2 v_e + b2 v_L + g2 xi_L,   xi_1(0) = a1 v_s + b1 v_e + g1 xi_2(0) = v_s.
  Phase& p1 = phases_[0];
  Phase& p2 = phases_[1];
  const Eigen::Vector3d start = p1.v_start, left0 = p2.v_end;
  const DcmCoefficients c1 = dcm_coefficients(params_.order, 0.0, p1.duration, params_.b);
  const DcmCoefficients c2 = dcm_coefficients(params_.order, 0.0, p2.duration, params_.b);
  const Eigen::Vector3d& xi_l = phases_[2].xi_start;
  continuity_waypoint_ = ((1.0 - c1.alpha) * start - c1.gamma * (c2.beta * left0 + c2.gamma * xi_l)) /
                         (c1.beta + c1.gamma * c2.alpha);
  p1.v_end = continuity_waypoint_;
  p2.v_start = continuity_waypoint_;
  p2.xi_end = xi_l;
  p2.xi_start = c2.alpha * p2.v_start + c2.beta * p2.v_end + c2.gamma * xi_l;
  p1.xi_end = p2.xi_start;
  p1.xi_start = c1.alpha * p1.v_start + c1.beta * p1.v_end + c1.gamma * p1.xi_end;
}

void StepPlan::place_com() {
  // Forward from standing (2.10): the CoM starts at the standing point, the start VRP.
  Eigen::Vector3d x = phases_.front().v_start;
  for (Phase& ph : phases_) {
    ph.x_start = x;
    const ComCoefficients c = com_coefficients(params_.order, ph.duration, ph.duration, params_.b);
    x = c.alpha * ph.v_start + c.beta * ph.v_end + c.gamma * ph.xi_end + c.delta * ph.x_start;
  }
}

double StepPlan::iteration_duration() const {
  return 2.0 * (params_.single_support + params_.double_support);
}

const Phase& StepPlan::phase_at(double t) const {
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t + kPhaseTimeTolerance,
                             [](double value, const Phase& ph) { return value < ph.t_start; });
  if (it == phases_.begin()) return phases_.front();
  return *(it - 1);
}

const Phase& StepPlan::phase_at(double t, size_t index) const {
  (void)t;
  assert(&phase_at(t) == &phases_[index]);
  return phases_[index];
}

PlanSample StepPlan::evaluate(double t, bool with_com) const { return evaluate(t, phase_at(t), with_com); }

PlanSample StepPlan::evaluate(double t, const Phase& ph, bool with_com, bool with_dcm) const {
  if (t <= 0.0) {
    const Eigen::Vector3d s = phases_.front().v_start;
    return {s, s, s};
  }
  if (ph.kind == PhaseKind::kStand) {
    // Standing: VRP = DCM = target; the CoM converges to it with time constant b (2.2).
    const double tau = t - ph.t_start;
    const Eigen::Vector3d& s = ph.v_start;
    return {s, s, s + (ph.x_start - s) * std::exp(-tau / params_.b)};
  }
  const double tau = std::min(t - ph.t_start, ph.duration);
  const double f = vrp_weight(params_.order, tau, ph.duration);
  PlanSample s;
  s.vrp = (1.0 - f) * ph.v_start + f * ph.v_end;
  s.dcm.setZero();
  if (with_dcm || with_com) {
    const DcmCoefficients d = dcm_coefficients(params_.order, tau, ph.duration, params_.b);
    s.dcm = d.alpha * ph.v_start + d.beta * ph.v_end + d.gamma * ph.xi_end;
  }
  s.com.setZero();
  if (with_com) {
    const ComCoefficients c = com_coefficients(params_.order, tau, ph.duration, params_.b);
    s.com = c.alpha * ph.v_start + c.beta * ph.v_end + c.gamma * ph.xi_end + c.delta * ph.x_start;
  }
  return s;
}

std::vector<WaypointSample> StepPlan::waypoint_samples(double dt_ilc, long count) const {
  require_positive("walking.dt_ilc", dt_ilc, "s");
  std::vector<WaypointSample> out(static_cast<size_t>(count));
  for (long j = 0; j < count; ++j) {
    const double t = oilc_start_ + static_cast<double>(j) * dt_ilc;
    const Phase& ph = phase_at(t);
    WaypointSample& w = out[static_cast<size_t>(j)];
    w.vrp = evaluate(t).vrp;
    w.single_support = ph.kind == PhaseKind::kSingleSupport;
    w.can_learn = ph.transition_index > 0 && ph.transition_index + 4 <= transition_count_;
    w.heading = ph.heading;
  }
  // DCM through the sampled waypoints, first-order interpolation over dt_ILC, anchored at the
  // plan's DCM at the last sample (standing after the walk when count reaches past the end).
  const DcmCoefficients c = dcm_coefficients(PolynomialOrder::kLinear, 0.0, dt_ilc, params_.b);
  if (count > 0) {
    out.back().dcm = evaluate(oilc_start_ + static_cast<double>(count - 1) * dt_ilc).dcm;
    for (long j = count - 2; j >= 0; --j) {
      const auto u = static_cast<size_t>(j);
      out[u].dcm = c.alpha * out[u].vrp + c.beta * out[u + 1].vrp + c.gamma * out[u + 1].dcm;
    }
  }
  return out;
}

}  // namespace oilc

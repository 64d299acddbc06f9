#include "model/learner.h"

#include <cmath>

#include "model/errors.h"
#include "model/limits.h"
#include "model/trajectory.h"

namespace oilc {

Eigen::Matrix2d learning_gain_matrix(const LearnerGains& gains, double heading) {
  const Eigen::Matrix2d r = rotation(heading);
  return r * Eigen::Vector2d(gains.kl_sagittal, gains.kl_lateral).asDiagonal() * r.transpose();
}

std::vector<double> q_filter_weights(int w) {
  require_int_in_range("learning.q_filter", w, 0, limits::kMaxQFilter);
  // Row 2w of Pascal's triangle over 4^w: the w-fold convolution of (1/4, 1/2, 1/4).
  std::vector<double> q(static_cast<size_t>(2 * w + 1), 0.0);
  q[0] = 1.0;
  for (int r = 1; r <= 2 * w; ++r) {
    for (int i = r; i >= 1; --i) {
      q[static_cast<size_t>(i)] = 0.5 * (q[static_cast<size_t>(i)] + q[static_cast<size_t>(i - 1)]);
    }
    q[0] *= 0.5;
  }
  return q;
}

// ---------------------------------------------------------------------------------------------
// VRP-OILC, Algorithm 1.

VrpOilcLearner::VrpOilcLearner(const LearnerSettings& settings, std::vector<WaypointSample> samples)
    : s_(settings), samples_(std::move(samples)), n_(settings.waypoints) {
  require_int_in_range("waypoints", n_, 1, limits::kMaxLearnerWaypoints);
  require_int_in_range("ticks per waypoint", s_.ticks_per_waypoint, 1, limits::kMaxTicksPerWaypoint);
  if (s_.terminal == TerminalAnchor::kPrinted && n_ < 2) {
    throw InputError("learning.terminal", "the printed terminal of Algorithm 1 needs n >= 2 waypoints");
  }
  if (static_cast<long>(samples_.size()) < n_ + 2) {
    throw InputError("waypoint samples", "need at least n + 2 samples");
  }
  w_ = s_.q_filter;
  q_ = q_filter_weights(w_);
  if (w_ >= n_) {
    throw InputError("learning.q_filter", "the Q-filter half-width must be below n = " + std::to_string(n_) +
                                              " waypoints per iteration, got " + std::to_string(w_));
  }
  hist_.assign(static_cast<size_t>(w_), Eigen::Vector2d::Zero());
  capacity_ = n_ + 1;
  list_.assign(static_cast<size_t>(2 * capacity_), Eigen::Vector3d::Zero());
  for (auto& seg : segment_) seg.assign(static_cast<size_t>(2 * capacity_), 0.0);

  const int tpw = s_.ticks_per_waypoint;
  f_.resize(tpw);
  a_.resize(tpw);
  b_.resize(tpw);
  g_.resize(tpw);
  for (int q = 0; q < tpw; ++q) {
    const double t_in = s_.dt_s * q;
    f_[q] = vrp_weight(PolynomialOrder::kLinear, t_in, s_.dt_ilc);
    const DcmCoefficients c = dcm_coefficients(PolynomialOrder::kLinear, t_in, s_.dt_ilc, s_.b);
    a_[q] = c.alpha;
    b_[q] = c.beta;
    g_[q] = c.gamma;
  }
  alpha_ = a_[0];
  beta_ = b_[0];
  gamma_ = g_[0];
  gamma_powers_.resize(static_cast<size_t>(n_) + 2);
  gamma_powers_[0] = 1.0;
  for (size_t i = 1; i < gamma_powers_.size(); ++i) gamma_powers_[i] = gamma_powers_[i - 1] * gamma_;
  // Line 4: the list starts as the original reference of iteration 0.
  for (long m = 0; m <= n_; ++m) store(m, samples_[static_cast<size_t>(m)].vrp);
  height_ = samples_.front().vrp.z();
  constant_height_ = true;
  for (const WaypointSample& s : samples_) {
    constant_height_ = constant_height_ && s.vrp.z() == height_ && s.dcm.z() == height_;
  }
}

void VrpOilcLearner::store(long index, const Eigen::Vector3d& v) {
  const long i = index % capacity_;
  list_[static_cast<size_t>(i)] = v;
  list_[static_cast<size_t>(i + capacity_)] = v;
  if (index >= 1) {
    // Segment term of line 25 for the interval (index-1, index): alpha V_j + beta V_{j+1}.
    const long s = (index - 1) % capacity_;
    const Eigen::Vector3d& prev = list_[static_cast<size_t>(s)];
    for (int axis = 0; axis < 3; ++axis) {
      const double c = alpha_ * prev[axis] + beta_ * v[axis];
      segment_[axis][static_cast<size_t>(s)] = c;
      segment_[axis][static_cast<size_t>(s + capacity_)] = c;
    }
  }
}

void VrpOilcLearner::set_initial_deviation(int m, const Eigen::Vector2d& u) {
  if (processed_ >= 0) throw std::logic_error("set_initial_deviation after the first update");
  require_int_in_range("waypoint", m, -w_, n_ - 1);
  if (m < 0) {
    hist_[static_cast<size_t>(m + w_)] = u;  // (m mod w) for -w <= m < 0
    return;
  }
  Eigen::Vector3d v = samples_[static_cast<size_t>(m)].vrp;
  v.head<2>() += u;
  store(m, v);
  store(m + 1, Eigen::Vector3d(slot(m + 1)));  // refresh the segment term (m, m+1) as well
}

Eigen::Vector2d VrpOilcLearner::deviation(long index) const {
  return (slot(index) - samples_[static_cast<size_t>(index)].vrp).head<2>();
}

Eigen::Vector2d VrpOilcLearner::history_deviation(long index) const {
  if (!(index <= processed_ && index > processed_ - w_)) {
    throw std::out_of_range("VrpOilcLearner: waypoint not in the Q-filter's history");
  }
  return hist_[static_cast<size_t>((index % w_ + w_) % w_)];
}

Eigen::Vector3d VrpOilcLearner::learned_dcm(long first, long last) const {
  // Learned DCM at waypoint `first`, backward through the list entries V(first)..V(last)
  // (Algorithm 1, lines 23-25). Beyond V(last) the original reference continues (analysis
  // semantics), or, as printed in line 20, the DCM at V(last) is the original one; once the
  // robot stops, the DCM comes to rest on the last waypoint (line 22).
  Eigen::Vector3d xi;
  const WaypointSample& after = samples_[static_cast<size_t>(last + 1)];
  if (stopped_) {
    xi = slot(last);
  } else if (s_.terminal == TerminalAnchor::kPrinted) {
    xi = samples_[static_cast<size_t>(last)].dcm;
  } else {
    xi = alpha_ * slot(last) + beta_ * after.vrp + gamma_ * after.dcm;
  }
  // Lines 24-25 step xi_j = c_j + gamma xi_{j+1} back from `last`, with the segment term
  // c_j = alpha V_j + beta V_{j+1}. Unrolled, xi_first = sum_i gamma^i c_{first+i} +
  // gamma^L xi_last: each c_j is kept from when V_{j+1} was stored (list entries never change),
  // and the sum is a dot product with the powers of gamma over contiguous storage.
  const long L = last - first;
  const size_t s = static_cast<size_t>(first % capacity_);
  const double* cx = &segment_[0][s];
  const double* cy = &segment_[1][s];
  const double* gp = gamma_powers_.data();
  double x = 0.0, y = 0.0;
  for (long i = 0; i < L; ++i) {
    x += gp[i] * cx[i];
    y += gp[i] * cy[i];
  }
  x += gp[L] * xi[0];
  y += gp[L] * xi[1];
  double z = height_;  // alpha + beta + gamma = 1: on a constant VRP height the DCM stays there
  if (!constant_height_) {
    const double* cz = &segment_[2][s];
    z = gp[L] * xi[2];
    for (long i = 0; i < L; ++i) z += gp[i] * cz[i];
  }
  xi = {x, y, z};
  return xi;
}

void VrpOilcLearner::process_waypoint(long k, const ErrorSample& last) {
  const long next = k + n_;  // same local time, next iteration
  if (next + 1 >= static_cast<long>(samples_.size())) {
    throw std::out_of_range("VrpOilcLearner: waypoint samples exhausted");
  }
  const WaypointSample& now = samples_[static_cast<size_t>(k)];
  const bool learn = now.can_learn && (k > 0 || learn_first_);
  const Eigen::Vector2d offset = (slot(k) - now.vrp).head<2>();
  if (learn) {
    // (3.2) / (3.13): v_l,i+1 = v_d,i+1 + R_Delta [k_f (v_l,i - v_d,i) + K_l (v_d,i - v_x,i)],
    // with the Q-filter k_f (Q u)[k] = k_f sum_j q_j u[k+j] in place of k_f u[k] (docs/model.md).
    const double kf = now.single_support ? s_.gains.kf_single_support : s_.gains.kf_double_support;
    Eigen::Vector2d filtered = offset;
    if (w_ > 0) {
      filtered.setZero();
      for (int j = -w_; j < 0; ++j)
        filtered += q_[static_cast<size_t>(j + w_)] * hist_[static_cast<size_t>((k + j + w_) % w_)];
      filtered += q_[static_cast<size_t>(w_)] * offset;
      for (int j = 1; j <= w_; ++j) {
        filtered += q_[static_cast<size_t>(j + w_)] *
                    (slot(k + j) - samples_[static_cast<size_t>(k + j)].vrp).head<2>();
      }
    }
    const Eigen::Vector2d& error = s_.signal == ErrorSignal::kMeasured ? last.measured : last.commanded;
    const Eigen::Vector2d step = kf * filtered + learning_gain_matrix(s_.gains, now.heading) * error;
    Eigen::Vector3d v = samples_[static_cast<size_t>(next)].vrp;
    v.head<2>() += rotate_planar(s_.turn_angle, step);
    store(next, v);
  } else if (!now.can_learn) {
    // Line 16: the robot stops within four phases, so the list repeats its last waypoint.
    if (k > 0 || learn_first_) store(next, slot(next - 1));
    stopped_ = true;
  }
  // k == 0 without learning keeps the original waypoint n stored at construction.
  if (w_ > 0) hist_[static_cast<size_t>(k % w_)] = offset;  // u[k] replaces u[k-w]
  xi_next_ = learned_dcm(k + 1, k + n_);
}

LearnedReference VrpOilcLearner::interpolate(long k, int q, const Eigen::Vector3d& xi_next) const {
  const Eigen::Vector3d& v0 = slot(k);
  const Eigen::Vector3d& v1 = slot(k + 1);
  return {(1.0 - f_[q]) * v0 + f_[q] * v1, a_[q] * v0 + b_[q] * v1 + g_[q] * xi_next};
}

LearnedReference VrpOilcLearner::update(long tick, const PlanSample& /*desired*/, const ErrorSample& last) {
  const long k = tick / s_.ticks_per_waypoint;
  const int q = static_cast<int>(tick % s_.ticks_per_waypoint);
  while (processed_ < k) {  // normally exactly one waypoint per dt_ILC
    ++processed_;
    process_waypoint(processed_, last);
  }
  return interpolate(k, q, xi_next_);
}

LearnedReference VrpOilcLearner::preview(long tick) const {
  const long k = tick / s_.ticks_per_waypoint;
  if (tick % s_.ticks_per_waypoint != 0 || k != processed_ + 1) {
    throw std::logic_error("preview is defined at the next waypoint instant only");
  }
  // Before waypoint k is learned the list holds V(k)..V(k+n-1).
  return {slot(k), learned_dcm(k, k + n_ - 1)};
}

// ---------------------------------------------------------------------------------------------
// Learning from the previous iteration, (3.16)-(3.19).

PreviousIterationLearner::PreviousIterationLearner(const LearnerSettings& settings, const StepPlan& plan)
    : s_(settings), plan_(plan) {
  ticks_per_iteration_ = require_whole_multiple("sim.dt", plan.iteration_duration(), s_.dt_s,
                                                "T_iter must be an integer multiple of the sampling time");
  previous_offset_.assign(static_cast<size_t>(ticks_per_iteration_), Eigen::Vector2d::Zero());
  previous_error_.assign(static_cast<size_t>(ticks_per_iteration_), Eigen::Vector2d::Zero());
}

LearnedReference PreviousIterationLearner::update(long tick, const PlanSample& desired,
                                                  const ErrorSample& last) {
  const long local = tick % ticks_per_iteration_;
  const long iteration = tick / ticks_per_iteration_;
  // The error of tick-1 belongs to slot tick-1 of this iteration; it is read one iteration on.
  if (tick > 0) {
    const long prev = (tick - 1) % ticks_per_iteration_;
    previous_error_[static_cast<size_t>(prev)] =
        s_.signal == ErrorSignal::kMeasured ? last.measured : last.commanded;
  }
  const double t = plan_.oilc_start() + static_cast<double>(tick) * s_.dt_s;
  const Phase& ph = plan_.phase_at(t);
  Eigen::Vector2d dv = Eigen::Vector2d::Zero();
  const bool walking = ph.kind == PhaseKind::kSingleSupport || ph.kind == PhaseKind::kDoubleSupport;
  if (iteration >= 1 && walking) {
    // (3.17): dv = k_f R (v_l,i-1 - v_d,i-1) + k_l R (v_d,i-1 - v_m,i-1).
    const double kf =
        ph.kind == PhaseKind::kSingleSupport ? s_.gains.kf_single_support : s_.gains.kf_double_support;
    const Eigen::Vector2d step =
        kf * previous_offset_[static_cast<size_t>(local)] +
        learning_gain_matrix(s_.gains, ph.heading) * previous_error_[static_cast<size_t>(local)];
    dv = rotate_planar(s_.turn_angle, step);
  }
  previous_offset_[static_cast<size_t>(local)] = dv;
  // (3.18)-(3.19): both waypoints of the current phase move by dv(t); the DCM of the phase
  // follows through (2.8) with its original end waypoint: xi_l = xi_d + (alpha + beta) dv.
  const double tau = std::min(std::max(t - ph.t_start, 0.0), ph.duration);
  const DcmCoefficients c =
      dcm_coefficients(plan_.parameters().order, tau, ph.duration, plan_.parameters().b);
  LearnedReference ref{desired.vrp, desired.dcm};
  ref.vrp.head<2>() += dv;
  ref.dcm.head<2>() += (c.alpha + c.beta) * dv;
  return ref;
}

}  // namespace oilc

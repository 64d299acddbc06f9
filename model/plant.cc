#include "model/plant.h"

#include <cmath>

#include "model/errors.h"
#include "model/geometry.h"

namespace oilc {
namespace {
// The random CoP offsets (disturbance.cop_offset_std) draw from their own stream, so that adding
// them leaves the touchdown impulses' sequence unchanged.
constexpr unsigned kCopOffsetSeedOffset = 15485863u;
}  // namespace

PointMassPlant::PointMassPlant(double model_mass, double b, double gravity, double vrp_height,
                               const ModelErrors& errors, const Disturbances& disturbances, unsigned seed)
    : model_mass_(model_mass),
      true_mass_(model_mass * (1.0 + errors.mass_error)),
      b_(b),
      gravity_(gravity),
      vrp_height_(vrp_height),
      errors_(errors),
      dist_(disturbances),
      external_(disturbances, seed),
      cop_rng_(seed + kCopOffsetSeedOffset) {
  require_positive("robot.mass", model_mass, "kg");
  require_in_range("model.mass_error", errors.mass_error, -0.5, 1.0);
  require_in_range("model.height_error", errors.height_error, -0.5 * vrp_height, vrp_height, "m");
  require_in_range("model.actuation_lag", errors.actuation_lag, 0.0, 1.0, "s");
  require_int_in_range("model.delay_samples", errors.delay_samples, 0, 1000);
  require_in_range("disturbance.cop_offset_std", dist_.cop_offset_std, 0.0, 0.1, "m");
}

ExternalForces::ExternalForces(const Disturbances& disturbances, unsigned seed)
    : dist_(disturbances), rng_(seed) {
  require_positive("disturbance.impulse_duration", dist_.impulse_duration, "s");
}

Eigen::Vector2d ExternalForces::at(double t, const Phase& phase) {
  Eigen::Vector2d external = Eigen::Vector2d::Zero();
  if (t >= dist_.force_start) external = dist_.force;
  if (phase.kind == PhaseKind::kDoubleSupport && phase.iteration >= 0 && phase.side != 0 &&
      phase.transition_index != last_touchdown_phase_ && t + kPhaseTimeTolerance >= phase.t_start) {
    last_touchdown_phase_ = phase.transition_index;
    const double impulse = dist_.touchdown_impulse + dist_.touchdown_impulse_std * normal_(rng_);
    impulse_force_ = impulse / dist_.impulse_duration;
    impulse_until_ = phase.t_start + dist_.impulse_duration;
    impulse_direction_ = rotate_planar(phase.heading, {0.0, static_cast<double>(phase.side)});
  }
  if (t < impulse_until_) external += impulse_force_ * impulse_direction_;
  return external;
}

ForceBreakdown PointMassPlant::forces(double t, double dt, const Eigen::Vector3d& commanded,
                                      const Phase& phase) {
  const Eigen::Vector3d g(0.0, 0.0, -gravity_);
  // The whole-body controller asks the contacts for the commanded total force minus gravity
  // on the model mass (F_c includes gravity through the VRP height, (2.5)).
  Eigen::Vector3d target = commanded - model_mass_ * g;
  if (phase.kind == PhaseKind::kSingleSupport && phase.iteration >= 0 && dist_.cop_offset_std > 0.0 &&
      phase.transition_index != last_stance_phase_) {
    // A new footstep: a fresh random lateral CoP offset, held over this SS phase.
    last_stance_phase_ = phase.transition_index;
    cop_sample_ = dist_.cop_offset_std * cop_normal_(cop_rng_);
  }
  if (phase.kind == PhaseKind::kSingleSupport && phase.iteration >= 0 &&
      (dist_.cop_offset_sagittal != 0.0 || dist_.cop_offset_lateral != 0.0 || dist_.cop_offset_std > 0.0)) {
    // CoP shift under the stance foot (swing-leg compensating torque; repetitive, plus the
    // random part of this footstep): the realised VRP moves by the offset, so the force changes
    // by -m/b^2 offset.
    const Eigen::Vector2d offset = rotate_planar(
        phase.heading, {dist_.cop_offset_sagittal, phase.side * (dist_.cop_offset_lateral + cop_sample_)});
    target.head<2>() -= model_mass_ / (b_ * b_) * offset;
  }
  // A CoM height estimate that is off by err makes the CoP placement realise (dz+err)/dz of the
  // commanded horizontal force.
  target.head<2>() *= (vrp_height_ + errors_.height_error) / vrp_height_;
  if (!lag_started_) {
    // Without a history the lag and the delay line start at the first force (no start-up
    // transient), or at rest on request.
    lagged_contact_ = target;
    if (actuation_at_rest_) lagged_contact_.head<2>().setZero();
    delay_line_.assign(static_cast<size_t>(errors_.delay_samples), lagged_contact_);
    lag_started_ = true;
  }
  Eigen::Vector3d contact = target;
  if (errors_.actuation_lag > 0.0) {
    lagged_contact_ += (target - lagged_contact_) * (1.0 - std::exp(-dt / errors_.actuation_lag));
    contact = lagged_contact_;
  }
  if (!delay_line_.empty()) {
    // Pure delay of K samples: the contacts realise the force of K samples ago.
    std::swap(contact, delay_line_[delay_head_]);
    delay_head_ = (delay_head_ + 1) % delay_line_.size();
  }
  Eigen::Vector3d external = Eigen::Vector3d::Zero();
  external.head<2>() = external_.at(t, phase);
  return {contact, external, contact + external + true_mass_ * g};
}

void PointMassPlant::integrate(const Eigen::Vector3d& total_force, double dt) {
  const Eigen::Vector3d a = total_force / true_mass_;
  state_.com += state_.velocity * dt + 0.5 * a * dt * dt;
  state_.velocity += a * dt;
}

VrpSensor::VrpSensor(const MeasurementSettings& settings, double model_mass, double b, double gravity,
                     double dt, unsigned seed)
    : s_(settings), model_mass_(model_mass), b_(b), gravity_(gravity), dt_(dt), rng_(seed) {
  require_in_range("measurement.noise_position", s_.noise_position, 0.0, 1.0, "m");
  require_in_range("measurement.noise_velocity", s_.noise_velocity, 0.0, 10.0, "m/s");
  require_positive("measurement.lowpass_cutoff", s_.lowpass_cutoff, "Hz");
  filter_gain_ = 1.0 - std::exp(-2.0 * M_PI * s_.lowpass_cutoff * dt_);
}

void VrpSensor::reset(const PointMassState& state) {
  velocity_f_ = state.velocity;
  dcm_prev_ = state.com + b_ * state.velocity;
  dcm_rate_f_.setZero();
  primed_ = true;
}

Eigen::Vector3d VrpSensor::measure(const PointMassState& state, const ForceBreakdown& forces,
                                   double true_mass) {
  switch (s_.kind) {
    case MeasurementKind::kIdeal:
      return state.com - b_ * b_ * forces.total / true_mass;
    case MeasurementKind::kForceSensor: {
      const Eigen::Vector3d g(0.0, 0.0, -gravity_);
      return state.com - b_ * b_ / model_mass_ * (forces.contact + model_mass_ * g);  // (2.16)
    }
    case MeasurementKind::kDcmModel: {
      if (!primed_) reset(state);
      Eigen::Vector3d x, v;
      for (int i = 0; i < 3; ++i) {
        x[i] = state.com[i] + s_.noise_position * normal_(rng_);
        v[i] = state.velocity[i] + s_.noise_velocity * normal_(rng_);
      }
      velocity_f_ += filter_gain_ * (v - velocity_f_);
      const Eigen::Vector3d xi = x + b_ * velocity_f_;  // (2.1) from filtered velocity
      dcm_rate_f_ += filter_gain_ * ((xi - dcm_prev_) / dt_ - dcm_rate_f_);
      dcm_prev_ = xi;
      return xi - b_ * dcm_rate_f_;  // (2.17)
    }
  }
  return state.com;
}

}  // namespace oilc

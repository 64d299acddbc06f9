#pragma once
// Point-mass plant of the closed-loop simulation (docs/model.md): the CoM x with
// m x_dd = F_contact + m g + F_ext, the realisation of the commanded force F_c (2.5) by the
// contacts with model errors, the disturbances, and the three VRP measurements of Section 2.1.4.
#include <Eigen/Core>
#include <random>
#include <vector>

#include "model/defaults.h"
#include "model/step_plan.h"

namespace oilc {

struct ModelErrors {
  double mass_error = 0.0;    /**< (m_true - m_model) / m_model [-] */
  double height_error = 0.0;  /**< CoM height estimate minus true height [m]; scales the
                                   realised horizontal force by (dz + err) / dz */
  double actuation_lag = 0.0; /**< first-order lag of the contact force [s]; 0 = none */
  int delay_samples = 0;      /**< pure delay of the realised contact force [control samples] */
};

struct Disturbances {
  Eigen::Vector2d force = Eigen::Vector2d::Zero(); /**< constant external force, world x/y [N] */
  double force_start = 0.0;                        /**< time the constant force starts [s] */
  double cop_offset_sagittal = 0.0;                /**< repetitive CoP shift in SS, stance-foot frame [m] */
  double cop_offset_lateral = 0.0;                 /**< outward (+) CoP shift in SS, stance-foot frame [m] */
  /// std of a random lateral CoP shift drawn anew for every footstep (each SS phase), held over
  /// that SS phase and added to cop_offset_lateral (non-repetitive part) [m]
  double cop_offset_std = 0.0;
  double touchdown_impulse = 0.0;     /**< mean lateral impulse at each touchdown [N s] */
  double touchdown_impulse_std = 0.0; /**< its standard deviation (non-repetitive part) [N s] */
  double impulse_duration = 0.01;     /**< the impulse is a force pulse this long [s] */
  double error_noise =
      0.0; /**< std of a white noise on the learner's error signal, per axis and waypoint update [m] */
};

enum class MeasurementKind { kIdeal, kForceSensor, kDcmModel };

struct MeasurementSettings {
  MeasurementKind kind = MeasurementKind::kIdeal;
  double noise_position = 1e-4;                     /**< std of the CoM position noise [m] (dcm-model) */
  double noise_velocity = 1e-2;                     /**< std of the CoM velocity noise [m/s] (dcm-model) */
  double lowpass_cutoff = defaults::kLowpassCutoff; /**< cutoff of each first-order low-pass filter [Hz] */
};

struct PointMassState {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      /**< x [m] */
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero(); /**< x_dot [m/s] */
};

/// Forces acting on the CoM during one control sample.
struct ForceBreakdown {
  Eigen::Vector3d contact;  /**< realised contact (support) force [N] */
  Eigen::Vector3d external; /**< external force [N] */
  Eigen::Vector3d total;    /**< contact + external + gravity on the true mass [N] */
};

/// The external forces of Disturbances on any plant: the constant push from force_start on, and
/// a lateral force pulse at each touchdown (the start of a DS phase onto a foot), outward of the
/// landing foot, of impulse touchdown_impulse + touchdown_impulse_std N(0, 1) over
/// impulse_duration. The pulses draw from the stream seeded with `seed`.
class ExternalForces {
 public:
  ExternalForces(const Disturbances& disturbances, unsigned seed);
  /// The horizontal external force over the sample starting at t, in the plan phase at t [N].
  Eigen::Vector2d at(double t, const Phase& phase);

 private:
  Disturbances dist_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int last_touchdown_phase_ = -1;
  double impulse_force_ = 0.0;   // lateral pulse force of the current touchdown [N]
  double impulse_until_ = -1.0;  // [s]
  Eigen::Vector2d impulse_direction_ = Eigen::Vector2d::Zero();
};

class PointMassPlant {
 public:
  PointMassPlant(double model_mass, double b, double gravity, double vrp_height, const ModelErrors& errors,
                 const Disturbances& disturbances, unsigned seed);

  /// Forces for a commanded total force F_c held over the coming sample at time t, given the
  /// plan phase at t (for the per-step CoP offset and touchdown impulses).
  ForceBreakdown forces(double t, double dt, const Eigen::Vector3d& commanded, const Phase& phase);
  /// Exact integration of the point mass over dt for a constant total force.
  void integrate(const Eigen::Vector3d& total_force, double dt);

  /// Starts the lag and the delay line at rest (no horizontal contact force) instead of at the
  /// first commanded force: the initial state the lifted model's deviation coordinates assume.
  void start_actuation_at_rest() { actuation_at_rest_ = true; }

  const PointMassState& state() const { return state_; }
  void set_state(const PointMassState& s) { state_ = s; }
  double true_mass() const { return true_mass_; }
  double model_mass() const { return model_mass_; }

 private:
  double model_mass_, true_mass_, b_, gravity_, vrp_height_;
  ModelErrors errors_;
  Disturbances dist_;
  ExternalForces external_;
  PointMassState state_;
  Eigen::Vector3d lagged_contact_ = Eigen::Vector3d::Zero();
  bool lag_started_ = false;
  bool actuation_at_rest_ = false;
  std::vector<Eigen::Vector3d> delay_line_;                // realised contact forces of the last K samples
  size_t delay_head_ = 0;                                  // index of the oldest entry
  std::mt19937_64 cop_rng_;                                // the random CoP offsets' own stream
  std::normal_distribution<double> cop_normal_{0.0, 1.0};  // its own: a distribution caches draws
  int last_stance_phase_ = -1;  // transition index of the SS phase cop_sample_ was drawn for
  double cop_sample_ = 0.0;     // its random lateral CoP offset [m]
};

/// VRP measurement of Section 2.1.4.
class VrpSensor {
 public:
  VrpSensor(const MeasurementSettings& settings, double model_mass, double b, double gravity, double dt,
            unsigned seed);
  /// Measured VRP after the sample's forces are applied.
  ///  ideal:        x - b^2 x_dd, the VRP of the total force (what the analysis assumes);
  ///  force-sensor: (2.16), contact forces only: blind to external pushes;
  ///  dcm-model:    (2.17), xi - b xi_dot from noisy, low-pass filtered CoM measurements.
  Eigen::Vector3d measure(const PointMassState& state, const ForceBreakdown& forces, double true_mass);
  /// Re-initialises the filters at a state at rest.
  void reset(const PointMassState& state);

 private:
  MeasurementSettings s_;
  double model_mass_, b_, gravity_, dt_, filter_gain_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool primed_ = false;
  Eigen::Vector3d velocity_f_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dcm_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dcm_rate_f_ = Eigen::Vector3d::Zero();
};

}  // namespace oilc

#pragma once
// The one place where the thesis's numbers live. Every other file refers to these names.
// Source: S. Wang, "Online Virtual Repellent Point Adaptation for Biped Walking Using
// Iterative Learning Control", master's thesis, TUM/DLR 2021; docs/configuration.md
// lists these values beside the toolkit's own choices.

namespace oilc::defaults {

// DCM dynamics and control (Section 3.2.1: "b ~ 0.3112 and k_xi = 4 are used ... for the
// eigenvalue analysis, the simulation and experiment").
inline constexpr double kTimeConstant = 0.3112; /**< b = sqrt(dz_vrp/g) [s] */
inline constexpr double kDcmGain = 4.0;         /**< k_xi, DCM controller gain [1/s] */
inline constexpr double kGravity = 9.81;        /**< g [m/s^2] */

// Robot (Section 4.1: total mass of TORO kept at 77.5 kg).
inline constexpr double kMass = 77.5; /**< m [kg] */
/// Cutoff of each first-order low-pass filter of the DCM-model VRP measurement (2.17) [Hz].
inline constexpr double kLowpassCutoff = 5.0;

// Walking (Section 4.1.1: T_SS = 0.9 s, T_DS = 0.3 s, 0.15 m sagittal steps).
inline constexpr double kSingleSupport = 0.9;     /**< T_SS [s] */
inline constexpr double kDoubleSupport = 0.3;     /**< T_DS [s] */
inline constexpr double kStepLength = 0.15;       /**< sagittal step length [m] */
inline constexpr double kFastSingleSupport = 0.7; /**< fast walking T_SS [s] (Section 4.2.2) */
inline constexpr double kFastDoubleSupport = 0.2; /**< fast walking T_DS [s] (Section 4.2.2) */
// Not given in the thesis: lateral distance between the feet centres of TORO. A typical
// value for a 1.2 m humanoid; documented as a toolkit choice in docs/configuration.md.
inline constexpr double kFootSeparation = 0.2; /**< [m] */
// Not given in the thesis: duration of the [EMO17] start-of-walk transfer that carries the
// continuity waypoint (Figure 2.2b), and of the standing hold after the last step.
inline constexpr double kStartTransfer = 0.6; /**< [s] */
inline constexpr double kStandHold = 1.0;     /**< [s] */

// Learning (Section 4: dt_ILC = 0.01 s by default; Section 4.1.1: k_f = k_l = 1, varying
// forgetting factor 1 in SS / 0.5 in DS; Section 4.1.2: k_l,sa = 1, k_l,la = 0.5).
inline constexpr double kIlcInterval = 0.01;       /**< dt_ILC [s] */
inline constexpr double kSampleTime = 0.001;       /**< dt_s, control sampling time [s] */
inline constexpr double kForgettingFactor = 1.0;   /**< k_f [-] */
inline constexpr double kLearningGain = 1.0;       /**< k_l [-] */
inline constexpr double kForgettingFactorDs = 0.5; /**< varying k_f in DS [-] (Section 4.1.1) */

inline constexpr double kLearningGainSagittal = 1.0; /**< k_l,sa, TORO experiments [-] (Section 4.1.2) */
inline constexpr double kLearningGainLateral = 0.5;  /**< k_l,la, TORO experiments [-] (Section 4.1.2) */

// The iteration of Section 3.1.1: two SS and two DS phases.
inline constexpr int kPhasesPerIteration = 4;
inline constexpr double kIterationDuration = 2.4;  /**< T_iter = 2 (T_SS + T_DS) [s] */
inline constexpr int kWaypointsPerIteration = 240; /**< n = T_iter / dt_ILC */
inline constexpr double kDsShare = 0.25;           /**< T_DS / (T_SS + T_DS) [-] */
static_assert(kIterationDuration == 2.0 * (kSingleSupport + kDoubleSupport), "T_iter = 2 (T_SS + T_DS)");
static_assert(kWaypointsPerIteration * kIlcInterval > kIterationDuration - 1e-12 &&
                  kWaypointsPerIteration * kIlcInterval < kIterationDuration + 1e-12,
              "n = T_iter / dt_ILC");
static_assert(kDsShare * (kSingleSupport + kDoubleSupport) > kDoubleSupport - 1e-12 &&
                  kDsShare * (kSingleSupport + kDoubleSupport) < kDoubleSupport + 1e-12,
              "T_DS / (T_SS + T_DS)");

// Disturbance of Figure 3.2: a constant 30 N lateral force on the CoM.
inline constexpr double kLateralForce = 30.0; /**< [N] */

}  // namespace oilc::defaults

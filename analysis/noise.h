#pragma once
// Stationary statistics of the learning loop under non-repetitive disturbances (docs/noise.md).
//
// A white noise eta_k of standard deviation sigma, added to the error signal the learner reads
// at every waypoint update (u_{k+n} = k_f u_k - k_l (e_k + eta_k), (3.23) / (3.41)), drives the
// lifted step map of the lateral axis
//   s_{k+1} = M_k s_k + b_k eta_k + f_k d,
// s = (Y, u_k .. u_{k+n-1}) the mismatch model's state (plant states Y; for the nominal plant the
// CoM and its velocity), b_k the response of one step to a unit error-signal offset and f_k to
// the constant VRP disturbance d. The covariance P_k of s_k is cyclo-stationary with period n:
// P_{k+1} = M_k P_k M_k^T + sigma^2 b_k b_k^T. At the iteration start it solves the discrete
// Lyapunov equation of the iteration map
//   P_0 = A P_0 A^T + sigma^2 Z Z^T,   Z = [Phi(n, 1) b_0, ..., Phi(n, n) b_{n-1}],
// by two routes: Smith's doubling on the dense A ("dense"), or the step recursion itself run
// iteration after iteration until it repeats ("iterative": never forms A; every step applies the
// shift-register structure of M_k, two dense rows blocks, in O(P n^2)).
//
// Disturbances held over several intervals (a touchdown pulse, a random CoP offset per footstep)
// are extra states of the step map, drawn anew where they start (their row of the map zeroed plus
// an input column); the dcm-model sensor noise before the low-pass filters adds a covariance on
// the filter states every step. docs/noise.md gives each model.
#include <optional>
#include <string>
#include <vector>

#include "analysis/iteration_model.h"
#include "model/parameter_spec.h"

namespace oilc {

enum class NoiseMethod { kAuto, kDense, kIterative };
/// The routes by name (`oilc noise --route`, the Python keyword `route`), kAuto first.
inline const std::vector<std::string> kNoiseRouteChoices = {"auto", "dense", "iterative"};
/// The route of a name of kNoiseRouteChoices; InputError naming `name` otherwise.
NoiseMethod parse_noise_method(const std::string& name, const std::string& text);
/// The constant lateral force of `oilc noise --force-lateral` by default (no push) [N].
inline constexpr double kDefaultNoiseForce = 0.0;
/// The largest constant lateral force `oilc noise --force-lateral` takes, either sign [N].
inline constexpr double kMaxNoiseForce = 2000.0;
/// The largest state dimension for which auto takes the dense route (eigenvalues and Smith's
/// doubling); beyond it the step recursion.
inline constexpr long kNoiseDenseMaxDimension = 1200;

struct NoiseOptions {
  double sigma = 1e-3;      /**< std of the white noise on the learner's error signal [m] */
  double disturbance = 0.0; /**< constant lateral VRP disturbance d (-b^2 F / m) [m] */
  /// Random lateral touchdown impulses: std [N s] of the impulse at the first waypoint of every
  /// DS phase, modelled as a force pulse held over that waypoint interval (J / T) on the mass
  /// `mass`: a VRP disturbance of std b^2 J / (m T) for one interval. Exact for the simulator's
  /// `disturbance.impulse_duration` = dt_ILC; the repetitive mean impulse is not included.
  double touchdown_impulse_std = 0.0;
  double mass = defaults::kMass; /**< [kg], for the impulses */
  /// A random lateral CoP offset per footstep [m] (the simulator's disturbance.cop_offset_std):
  /// a fresh Gaussian sample at the first waypoint of every SS phase, held over that SS phase.
  /// It is an extra state c of the step map (c_{k+1} = c_k within a step, resampled at a step
  /// boundary) that drives the plant as a VRP disturbance h c during SS. Needs a plant whose
  /// realised contact force passes a CoP shift as it passes an external push: no actuation lag,
  /// no delay, not the force-sensor measurement (InputError otherwise).
  double cop_offset_std = 0.0;
  /// White noise on the dcm-model measurement's CoM position [m] and velocity [m/s], drawn at
  /// every control sample before its low-pass filters (the simulator's measurement.noise_position
  /// and measurement.noise_velocity). The learner reads it coloured by the filters. Needs the
  /// dcm-model measurement and a sampled plant (InputError otherwise).
  double sensor_position_std = 0.0;
  double sensor_velocity_std = 0.0;
  NoiseMethod method = NoiseMethod::kAuto;
  double tolerance = 1e-12;    /**< relative change at which the routes stop */
  int max_iterations = 100000; /**< iterative route: learning iterations at most */
};

struct NoiseStatistics {
  int n = 0;
  double sigma = 0.0;                    /**< [m] */
  double disturbance = 0.0;              /**< [m] */
  double touchdown_impulse_std = 0.0;    /**< [N s] */
  double cop_offset_std = 0.0;           /**< [m] */
  double sensor_position_std = 0.0;      /**< [m] */
  double sensor_velocity_std = 0.0;      /**< [m/s] */
  std::string method;                    /**< "dense (Smith doubling)" or "iterative (step recursion)" */
  int route_iterations = 0;              /**< doublings, or learning iterations of the recursion */
  std::optional<double> spectral_radius; /**< of the lateral iteration map (dense route) */
  /// Per waypoint j of the iteration, at its instant before the update there [m]:
  std::vector<double> rms_offset_per_waypoint;     /**< std of u_j = v_l - v_d */
  std::vector<double> rms_commanded_per_waypoint;  /**< std of v_c - v_d */
  std::vector<double> rms_measured_per_waypoint;   /**< std of v_m - v_d (the physical VRP) */
  std::vector<double> mean_offset_per_waypoint;    /**< the fixed point's u_j under d */
  std::vector<double> mean_commanded_per_waypoint; /**< the fixed point's v_c - v_d */
  std::vector<double> mean_measured_per_waypoint;  /**< the fixed point's v_m - v_d */
  double rms_offset = 0.0;                         /**< sqrt(mean_j Var u_j) [m] */
  double rms_commanded_error = 0.0;                /**< sqrt(mean_j Var(v_c - v_d)) [m] */
  double rms_measured_error = 0.0;                 /**< sqrt(mean_j Var(v_m - v_d)) [m] */
  /// mean_j |E(v_m - v_d)|: the fixed point's part of e_m [m] (rms_measured_error is the
  /// noise's part, written as stochastic_rms by oilc noise, sweep and the report).
  double repetitive_residual = 0.0;
  /// mean_j E|v_m - v_d| with v_m - v_d Gaussian: the lateral e_m (3.14) at the waypoint
  /// instants, repetitive and stochastic parts together [m].
  double expected_e_m_lateral = 0.0;
  /// max |P_n - P_0| / max |P_0|: how well the returned covariance repeats over one iteration.
  double periodicity_residual = 0.0;
};

/// The options of `oilc noise` beside the model, the keywords of `oilc.noise` alike (the CLI's
/// flag is --KEY with '-' for '_'): sigma, force_lateral, mass, touchdown_impulse_std,
/// cop_offset_std, noise_position, noise_velocity (each with its range and unit) and route. The
/// defaults are NoiseOptions', kDefaultNoiseForce and the first route.
const std::vector<ParameterSpec>& noise_option_table();

/// InputError naming the option (as noise_option_table names it) of a value of `options`
/// outside its row's range.
void validate(const NoiseOptions& options);

/// The stationary statistics of the lateral learning loop of `m` (its plant errors included).
/// InputError naming the option for sigma < 0 or non-finite values; NumericalError when the
/// learning does not converge (rho >= 1: no stationary statistics).
NoiseStatistics noise_statistics(const IterationModel& m, const NoiseOptions& options);

/// The limit of Var(u) as e^{-T_iter/b} -> 0: each waypoint becomes the AR(1) process
/// u^{i+1} = (k_f - k_l) u^i - k_l eta, Var = k_l^2 sigma^2 / (1 - (k_f - k_l)^2) [m^2].
/// InputError for |k_f - k_l| >= 1.
double offset_variance_asymptote(double kf, double kl, double sigma);

/// Mean of |X| for X ~ N(mean, std^2) (the folded normal).
double folded_normal_mean(double mean, double std);

}  // namespace oilc

#pragma once
// Fitting the DCM model to a log (Ceres): the time constant b and a constant VRP disturbance
// d = v_m - v_c that best explain a recorded DCM under the recorded commanded VRP, by
//   xi(t + dt) = v + e^{dt/b} (xi(t) - v),   v = v_c(t) + d        ((2.6), v held over dt).
// With d known, `oilc fixed-point --force-lateral` (F = -d m / b^2) predicts where learning
// converges.
//
// A fit is returned only if it can be trusted: the log must be uniformly sampled with strictly
// increasing finite times, its one-step residuals finite, Ceres must report CONVERGENCE, the
// Jacobian must have full rank (Ceres' covariance) and every parameter must be pinned down by
// the data (standard deviation below the limits below). Otherwise an InputError naming `--log`
// and the file (the log cannot identify the model: exit 2) or a NumericalError with Ceres'
// reason (exit 3).
#include <Eigen/Core>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "analysis/plant_mismatch.h"
#include "model/defaults.h"

namespace oilc {

struct LogSample {
  double t;                                      /**< [s] */
  Eigen::Vector2d v_c;                           /**< commanded VRP, x and y [m] */
  Eigen::Vector2d xi;                            /**< measured DCM, x and y [m] */
  Eigen::Vector2d x = Eigen::Vector2d::Zero();   /**< CoM, x and y [m] (if the log has it) */
  Eigen::Vector2d v_m = Eigen::Vector2d::Zero(); /**< measured VRP, x and y [m] (if the log has it) */
  long row = 0; /**< line of the file (the header is line 1); 0 if not from a file */
};

struct DcmLog {
  std::string source; /**< the file, for messages */
  std::vector<LogSample> samples;
  bool has_com = false; /**< columns x_x and x_y present */
  bool has_vrp = false; /**< the measured VRP v_m present */
};

/// Reads the columns t, v_c_x, v_c_y, xi_x, xi_y and, if present, x_x, x_y of a CSV with a header
/// (as written by `oilc simulate --trajectory-csv`). InputError naming `--log`, the file and the
/// missing or repeated column, or the row that is short or not a number. `in` holds the file
/// `path` (io/input_file.h: read_dcm_log opens it).
DcmLog parse_dcm_log(std::istream& in, const std::string& path);

/// A parameter whose standard deviation exceeds these is not identified by the log.
inline constexpr double kMaxRelativeStd = 0.1;     /**< of b and of kappa [-] */
inline constexpr double kMaxDisturbanceStd = 0.05; /**< of d [m] */
inline constexpr double kMaxLagStd = 0.05;         /**< of the actuation lag [s] */
/// Bounds of the fitted force scale kappa (a fit on a bound is refused) [-].
inline constexpr double kKappaRange[2] = {0.2, 5.0};
/// Smallest reciprocal condition number of the Jacobian with unit-length columns.
inline constexpr double kMinJacobianConditioning = 1e-8;

struct DcmFit {
  double b = 0.0;                                  /**< fitted time constant [s] */
  double b_std = 0.0;                              /**< its standard deviation [s] */
  Eigen::Vector2d d = Eigen::Vector2d::Zero();     /**< fitted VRP disturbance, x and y [m] */
  Eigen::Vector2d d_std = Eigen::Vector2d::Zero(); /**< standard deviations [m] */
  double rms = 0.0;                                /**< residual RMS of the one-step prediction [m] */
  int samples = 0;
  int iterations = 0;
  std::string summary; /**< Ceres' brief report */
};

/// Fits b and d on the samples with from <= t <= to, starting at b_initial (which, like the
/// fitted b, must lie in the range of the simulator key model.b; `--b-initial` is named).
/// InputError for fewer than 10 samples in the window (`--from/--to`) and for a log that cannot
/// identify b and d; NumericalError if Ceres does not converge.
DcmFit fit_dcm_model(const DcmLog& log, double b_initial, double from, double to);

// The plant stage: with the model's b (the controller's), the log's CoM x, its velocity from the
// DCM x_dot = (xi - x) / b (2.1) and the commanded VRP v_c, the sampled plant of
// analysis/plant_mismatch.h,
//   f_k = x_k - v_c,k,   l_k = a l_{k-1} + (1 - a) f_k,  l_0 = f_0,  a = e^{-dt/tau}  (lag tau),
//   x_dd = (kappa l_{k-K} - d) / b^2 held over [t_k, t_k + dt]   (delay K samples, l_j = l_0 for j < 0),
// predicts x and xi one sample ahead from the logged x_k, x_dot_k. The lag and the delay line run
// over the whole log from its first sample (as the simulator starts them at the first force);
// the residuals (x and xi, both axes) cover the window. kappa, tau and d are fitted by Ceres for
// each delay K = 0..max_delay; the delay with the smallest cost is kept, and refused (InputError
// naming `--max-delay`) when it is max_delay itself: a minimum on the bound of the search may lie
// beyond it. d is the constant VRP
// disturbance: a constant external force F on the true mass gives d = -b^2 F / m_true.

struct PlantFitOptions {
  double b = defaults::kTimeConstant;                     /**< the model's b [s] (`--b`, range of model.b) */
  double from = -std::numeric_limits<double>::infinity(); /**< window [s] */
  double to = std::numeric_limits<double>::infinity();
  int max_delay = 10; /**< delays tried 0..max_delay (`--max-delay`, at least 1) [samples] */
};

struct PlantFit {
  double model_b = 0.0;                /**< b used for the velocity and the model [s] */
  double dt = 0.0;                     /**< sample time of the log [s] */
  double kappa = 1.0, kappa_std = 0.0; /**< force scale x_dd = kappa f / b^2 [-] */
  double actuation_lag = 0.0;          /**< tau [s] */
  /// Half the width of the image of a +- sigma_a under tau(a) = -dt / ln a (the delta method
  /// where that is linear; finite at tau = 0, where a lag far below dt is invisible) [s].
  double actuation_lag_std = 0.0;
  /// The lag as fitted: a = e^{-dt/tau} in [0, 1) and its standard deviation [-]. Intervals of
  /// tau are the images of intervals of a (tau(a) is steep near a = 0).
  double lag_coefficient = 0.0, lag_coefficient_std = 0.0;
  int delay_samples = 0;             /**< the best K [control samples] */
  std::vector<double> rms_per_delay; /**< one-step RMS for K = 0..max_delay; inf if that fit failed [m] */
  Eigen::Vector2d d = Eigen::Vector2d::Zero();     /**< constant VRP disturbance [m] */
  Eigen::Vector2d d_std = Eigen::Vector2d::Zero(); /**< [m] */
  double rms = 0.0;                                /**< one-step residual RMS of x and xi at the best K [m] */
  int samples = 0;                                 /**< samples in the window */
  int iterations = 0;                              /**< Ceres iterations at the best K */
  std::string summary;                             /**< Ceres' brief report at the best K */

  /// The mass error that gives kappa with height_error 0: 1 / kappa - 1, and its std.
  double mass_error_equivalent() const { return 1.0 / kappa - 1.0; }
  double mass_error_equivalent_std() const { return kappa_std / (kappa * kappa); }
};

/// The plant stage. InputError (`--b`, `--max-delay`, `--from/--to`, or `--log` with the file)
/// for bad options, a log without the CoM columns x_x, x_y, and a log that cannot identify the
/// plant; NumericalError if Ceres does not converge at any delay.
PlantFit fit_plant_model(const DcmLog& log, const PlantFitOptions& options);

/// The uncertainty box of a gains file from a plant fit: each estimate +- `sigmas` standard
/// deviations (the lag: the image of a +- sigmas std), clipped to the range of its simulator key. kappa
/// becomes a mass_error range (1 / kappa - 1 over kappa +- sigmas std) with height_error [0, 0]: the two are
/// one force scale to the learning. The delay is the fitted integer, [K, K].
inline constexpr double kDefaultUncertaintySigmas = 3.0;
UncertaintyBox uncertainty_from_fit(const PlantFit& fit, double sigmas = kDefaultUncertaintySigmas);
/// The stages of `oilc fit --stage` (and the Python keyword `stage`), the default first.
inline const std::vector<std::string> kFitStageChoices = {"both", "dcm", "plant"};
inline constexpr const char* kDefaultFitStage = "both";
/// The widest box uncertainty_from_fit makes [standard deviations].
inline constexpr double kMaxUncertaintySigmas = 10.0;

/// The force scale the learner's VRP measurement sees (docs/validation.md): with the plant fit's
/// lag and delay, the realised force per unit model mass l_k (as in fit_plant_model), the scale s
/// of the least-squares fit x - v_m = s l + const (both axes, the samples of the fit's window).
/// kappa scales the CoM's acceleration, x_dd = kappa l / b^2; s is what the measurement reports:
/// the VRP of the total force (ideal) and of the CoM's motion (dcm-model) see s = kappa, a
/// force sensor (2.16) sees the contact force the robot realises, s = h, the force scale
/// (1 + height_error / dz) of the mismatch model, while a mass error changes kappa alone. So
/// with a force-sensor log, kappa = h / (1 + mass_error) splits into both. InputError naming
/// `--log` if the log has no measured VRP.
struct MeasuredForceScale {
  double scale = 1.0;     /**< s [-] */
  double scale_std = 0.0; /**< its standard error [-] */
};
MeasuredForceScale measured_force_scale(const DcmLog& log, const PlantFit& fit, double from, double to);

}  // namespace oilc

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
#include <string>
#include <vector>

namespace oilc {

struct LogSample {
  double t;             /**< [s] */
  Eigen::Vector2d v_c;  /**< commanded VRP, x and y [m] */
  Eigen::Vector2d xi;   /**< measured DCM, x and y [m] */
  Eigen::Vector2d x = Eigen::Vector2d::Zero();  /**< CoM, x and y [m] (if the log has it) */
  long row = 0;         /**< line of the file (the header is line 1); 0 if not from a file */
};

struct DcmLog {
  std::string source;              /**< the file, for messages */
  std::vector<LogSample> samples;
  bool has_com = false;            /**< columns x_x and x_y present */
};

/// Reads the columns t, v_c_x, v_c_y, xi_x, xi_y and, if present, x_x, x_y of a CSV with a header
/// (as written by `oilc simulate --trajectory-csv`). InputError naming `--log`, the file and the
/// missing or repeated column, or the row that is short or not a number.
DcmLog read_dcm_log(const std::string& path);

/// A parameter whose standard deviation exceeds these is not identified by the log.
inline constexpr double kMaxRelativeStd = 0.1;       /**< of b and of kappa [-] */
inline constexpr double kMaxDisturbanceStd = 0.05;   /**< of d [m] */
inline constexpr double kMaxLagStd = 0.05;           /**< of the actuation lag [s] */
/// Smallest reciprocal condition number of the Jacobian with unit-length columns.
inline constexpr double kMinJacobianConditioning = 1e-8;

struct DcmFit {
  double b = 0.0;                               /**< fitted time constant [s] */
  double b_std = 0.0;                           /**< its standard deviation [s] */
  Eigen::Vector2d d = Eigen::Vector2d::Zero();  /**< fitted VRP disturbance, x and y [m] */
  Eigen::Vector2d d_std = Eigen::Vector2d::Zero();  /**< standard deviations [m] */
  double rms = 0.0;                             /**< residual RMS of the one-step prediction [m] */
  int samples = 0;
  int iterations = 0;
  std::string summary;                          /**< Ceres' brief report */
};

/// Fits b and d on the samples with from <= t <= to, starting at b_initial (which, like the
/// fitted b, must lie in the range of the simulator key model.b; `--b-initial` is named).
/// InputError for fewer than 10 samples in the window (`--from/--to`) and for a log that cannot
/// identify b and d; NumericalError if Ceres does not converge.
DcmFit fit_dcm_model(const DcmLog& log, double b_initial, double from, double to);

}  // namespace oilc

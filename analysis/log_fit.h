#pragma once
// Fitting the DCM model to a log (Ceres): the time constant b and a constant VRP disturbance
// d = v_m - v_c that best explain a recorded DCM under the recorded commanded VRP, by
//   xi(t + dt) = v + e^{dt/b} (xi(t) - v),   v = v_c(t) + d        ((2.6), v held over dt).
// With d known, `oilc fixed-point --force-lateral` (F = -d m / b^2) predicts where learning
// converges on that robot.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace oilc {

struct LogSample {
  double t;             /**< [s] */
  Eigen::Vector2d v_c;  /**< commanded VRP, x and y [m] */
  Eigen::Vector2d xi;   /**< measured DCM, x and y [m] */
};

/// Reads the columns t, v_c_x, v_c_y, xi_x, xi_y of a CSV with a header (as written by
/// `oilc simulate --trajectory-csv`). InputError naming the file and the missing column.
std::vector<LogSample> read_dcm_log(const std::string& path);

struct DcmFit {
  double b = 0.0;                               /**< fitted time constant [s] */
  Eigen::Vector2d d = Eigen::Vector2d::Zero();  /**< fitted VRP disturbance, x and y [m] */
  double rms = 0.0;                             /**< residual RMS of the one-step prediction [m] */
  int samples = 0;
  int iterations = 0;
  std::string summary;                          /**< Ceres' brief report */
};

/// Fits b and d on the samples with from <= t <= to. InputError for fewer than 10 samples,
/// non-increasing times or a non-positive initial b.
DcmFit fit_dcm_model(const std::vector<LogSample>& log, double b_initial, double from, double to);

}  // namespace oilc

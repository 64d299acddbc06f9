#include "analysis/log_fit.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {
namespace {

[[noreturn]] void refuse(const DcmLog& log, const std::string& message) {
  throw InputError("--log", "'" + log.source + "': " + message);
}

std::string row_text(const LogSample& s) {
  return s.row > 0 ? "row " + std::to_string(s.row) : "sample at t = " + std::to_string(s.t) + " s";
}

}  // namespace

DcmLog read_dcm_log(const std::string& path) {
  DcmLog out;
  out.source = path;
  std::ifstream f(path);
  if (!f) refuse(out, "cannot read the file");
  std::string line;
  if (!std::getline(f, line)) refuse(out, "the file is empty");
  std::map<std::string, int> column;
  {
    std::stringstream ss(line);
    std::string name;
    int i = 0;
    while (std::getline(ss, name, ',')) {
      if (!column.emplace(name, i++).second) refuse(out, "the header has the column " + name + " twice");
    }
  }
  out.has_com = column.count("x_x") > 0 && column.count("x_y") > 0;
  const std::vector<std::string> names = out.has_com
      ? std::vector<std::string>{"t", "v_c_x", "v_c_y", "xi_x", "xi_y", "x_x", "x_y"}
      : std::vector<std::string>{"t", "v_c_x", "v_c_y", "xi_x", "xi_y"};
  std::vector<int> idx;
  for (const std::string& name : names) {
    auto it = column.find(name);
    if (it == column.end()) refuse(out, "has no column " + name);
    idx.push_back(it->second);
  }
  long row = 1;
  std::vector<double> v(names.size());
  while (std::getline(f, line)) {
    ++row;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    for (size_t k = 0; k < names.size(); ++k) {
      if (idx[k] >= static_cast<int>(cells.size())) refuse(out, "row " + std::to_string(row) + " is short");
      v[k] = parse_real("--log '" + path + "' row " + std::to_string(row) + " column " + names[k],
                        cells[static_cast<size_t>(idx[k])]);
    }
    LogSample s{v[0], {v[1], v[2]}, {v[3], v[4]}};
    if (out.has_com) s.x = {v[5], v[6]};
    s.row = row;
    out.samples.push_back(s);
  }
  return out;
}

namespace {

/// Times finite, strictly increasing and uniform to 0.1 % of the step (a log printed with a few
/// significant digits stays uniform); the mean step.
double check_sampling(const DcmLog& log) {
  const auto& s = log.samples;
  if (s.size() < 2) refuse(log, "needs at least two samples");
  for (size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i].t)) refuse(log, row_text(s[i]) + ": the time is not finite");
    if (i > 0 && !(s[i].t > s[i - 1].t)) {
      refuse(log, row_text(s[i]) + ": times must increase strictly (t = " + std::to_string(s[i].t) +
                      " s after " + std::to_string(s[i - 1].t) + " s)");
    }
  }
  const double dt = (s.back().t - s.front().t) / static_cast<double>(s.size() - 1);
  if (!(dt > 0.0) || !std::isfinite(dt)) refuse(log, "the time step must be positive and finite");
  for (size_t i = 1; i < s.size(); ++i) {
    if (std::abs(s[i].t - s[i - 1].t - dt) > 1e-3 * dt) {
      refuse(log, row_text(s[i]) + ": the log is not uniformly sampled (step " +
                      std::to_string(s[i].t - s[i - 1].t) + " s, mean " + std::to_string(dt) + " s)");
    }
  }
  return dt;
}

/// Indices [first, last] of the samples with from <= t <= to (times increase).
std::pair<size_t, size_t> window(const DcmLog& log, double from, double to) {
  size_t first = 0, last = 0, count = 0;
  for (size_t i = 0; i < log.samples.size(); ++i) {
    const double t = log.samples[i].t;
    if (t >= from && t <= to) {
      if (count++ == 0) first = i;
      last = i;
    }
  }
  if (count < 10) throw InputError("--from/--to", "need at least 10 log samples in the window");
  return {first, last};
}

struct Fitted {
  Eigen::MatrixXd covariance;  // scaled by the residual variance
  double cost = 0.0;
  int residuals = 0;
  int iterations = 0;
  std::string summary;
};

/// Solves and checks the fit: finite residuals at the start (else the log is unusable), Ceres'
/// CONVERGENCE (else a numerical failure with its reason), a full-rank Jacobian (else the log
/// does not excite the model). `sample_of(i)` is the log sample residual i predicts.
Fitted solve_checked(ceres::Problem& problem, double* parameters, int size, const DcmLog& log,
                     const std::function<const LogSample&(int)>& sample_of, const std::string& what,
                     const std::vector<std::string>& names, int residuals_per_sample) {
  {
    double cost = 0.0;
    std::vector<double> r;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &r, nullptr, nullptr);
    for (size_t i = 0; i < r.size(); ++i) {
      if (!std::isfinite(r[i] * r[i])) {
        refuse(log, row_text(sample_of(static_cast<int>(i) / residuals_per_sample)) +
                        ": the one-step prediction overflows (values out of any physical range?)");
      }
    }
    if (!std::isfinite(cost)) refuse(log, "the sum of squared residuals overflows (values out of any physical range?)");
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.termination_type != ceres::CONVERGENCE) {
    throw NumericalError(what + ": Ceres did not converge (" +
                         ceres::TerminationTypeToString(summary.termination_type) + ": " + summary.message + ")");
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(parameters[i])) throw NumericalError(what + ": Ceres returned a non-finite parameter");
  }
  if (!std::isfinite(summary.final_cost)) throw NumericalError(what + ": the final cost is not finite");
  Fitted out;
  out.cost = summary.final_cost;
  out.residuals = summary.num_residuals;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.summary = summary.BriefReport();
  {
    // The rank and the conditioning of the Jacobian with its columns scaled to unit length (free
    // of the parameters' units), before Ceres' covariance (which would only log its refusal).
    ceres::CRSMatrix crs;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs);
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int k = crs.rows[static_cast<size_t>(r)]; k < crs.rows[static_cast<size_t>(r) + 1]; ++k) {
        j(r, crs.cols[static_cast<size_t>(k)]) = crs.values[static_cast<size_t>(k)];
      }
    }
    for (int c = 0; c < j.cols(); ++c) {
      const double norm = j.col(c).norm();
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        refuse(log, "does not excite the model enough to identify " + what + " (" + names[static_cast<size_t>(c)] +
                        " has no effect on the prediction: its regressor is zero)");
      }
      j.col(c) /= norm;
    }
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
    if (!(sv.minCoeff() > kMinJacobianConditioning * sv.maxCoeff())) {
      refuse(log, "does not excite the model enough to identify " + what +
                      " (the regressors are collinear: reciprocal condition number of the scaled Jacobian " +
                      std::to_string(sv.minCoeff() / sv.maxCoeff()) + ")");
    }
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-12;
  co.null_space_rank = 0;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{parameters, parameters}};
  if (!covariance.Compute(blocks, &problem)) {
    refuse(log, "does not excite the model enough to identify " + what +
                    " (the Jacobian is rank-deficient: the regressors are constant or collinear)");
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(size, size);
  covariance.GetCovarianceBlock(parameters, parameters, c.data());
  const double dof = std::max(1, out.residuals - size);
  out.covariance = c * (2.0 * out.cost / dof);
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(out.covariance(i, i)) || out.covariance(i, i) < 0.0) {
      refuse(log, "does not identify " + what + " (the covariance is not finite)");
    }
  }
  return out;
}

// One-step prediction error of the DCM under the held commanded VRP plus d.
struct DcmStep {
  DcmStep(const LogSample& a, const LogSample& b) : a_(a), b_(b) {}
  template <typename T>
  bool operator()(const T* const p, T* residual) const {
    const T dt = T(b_.t - a_.t);
    const T grow = ceres::exp(dt / p[0]);
    for (int i = 0; i < 2; ++i) {
      const T v = T(a_.v_c[i]) + p[1 + i];
      residual[i] = T(b_.xi[i]) - (v + grow * (T(a_.xi[i]) - v));
    }
    return true;
  }
  LogSample a_, b_;
};

}  // namespace

DcmFit fit_dcm_model(const DcmLog& log, double b_initial, double from, double to) {
  const ParameterSpec& range = simulation_parameter("model.b");
  require_in_range("--b-initial", b_initial, range.min, range.max, "s");
  check_sampling(log);
  const auto [first, last] = window(log, from, to);
  const auto& s = log.samples;
  double p[3] = {b_initial, 0.0, 0.0};  // b, d_x, d_y
  ceres::Problem problem;
  for (size_t i = first; i < last; ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DcmStep, 2, 3>(new DcmStep(s[i], s[i + 1])), nullptr, p);
  }
  problem.SetParameterLowerBound(p, 0, range.min);
  problem.SetParameterUpperBound(p, 0, range.max);
  const Fitted f = solve_checked(
      problem, p, 3, log, [&](int i) -> const LogSample& { return s[first + 1 + static_cast<size_t>(i)]; },
      "b and d", {"b", "d_x", "d_y"}, 2);
  if (p[0] <= range.min * (1.0 + 1e-9) || p[0] >= range.max * (1.0 - 1e-9)) {
    refuse(log, "the fitted b ran into the bound " + std::to_string(p[0]) +
                    " s of model.b: the log does not follow the DCM model");
  }
  DcmFit out;
  out.b = p[0];
  out.d = {p[1], p[2]};
  out.b_std = std::sqrt(f.covariance(0, 0));
  out.d_std = {std::sqrt(f.covariance(1, 1)), std::sqrt(f.covariance(2, 2))};
  if (!(out.b_std <= kMaxRelativeStd * out.b) || !(out.d_std.maxCoeff() <= kMaxDisturbanceStd)) {
    refuse(log, "does not excite the model enough to identify b and d (standard deviations b " +
                    std::to_string(out.b_std) + " s, d " + std::to_string(out.d_std.maxCoeff()) + " m)");
  }
  out.samples = static_cast<int>(last - first + 1);
  out.iterations = f.iterations;
  out.rms = std::sqrt(2.0 * f.cost / static_cast<double>(f.residuals));
  out.summary = f.summary;
  return out;
}

}  // namespace oilc

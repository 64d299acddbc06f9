#include "analysis/log_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {
namespace {

// Ceres logs through glog on stderr ("Covariance matrix is near rank deficient ...", before a
// refusal that says it in the fit's own words): only fatal errors are let through, once.
void quiet_ceres_logging() {
  static const bool quiet = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)quiet;
}

[[noreturn]] void refuse(const DcmLog& log, const std::string& message) {
  throw InputError("--log", "'" + log.source + "': " + message);
}

std::string row_text(const LogSample& s) {
  return s.row > 0 ? "row " + std::to_string(s.row) : "sample at t = " + std::to_string(s.t) + " s";
}

}  // namespace

DcmLog parse_dcm_log(std::istream& f, const std::string& path) {
  DcmLog out;
  out.source = path;
  std::string line;
  // A log written on Windows ends its lines with CR LF: the CR is not part of the last column.
  const auto next_line = [&]() {
    if (!std::getline(f, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line()) refuse(out, "the file is empty");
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
  const std::vector<std::string> names =
      out.has_com ? std::vector<std::string>{"t", "v_c_x", "v_c_y", "xi_x", "xi_y", "x_x", "x_y"}
                  : std::vector<std::string>{"t", "v_c_x", "v_c_y", "xi_x", "xi_y"};
  std::vector<int> idx;
  for (const std::string& name : names) {
    auto it = column.find(name);
    if (it == column.end()) refuse(out, "has no column " + name);
    idx.push_back(it->second);
  }
  long row = 1;
  std::vector<double> v(names.size());
  while (next_line()) {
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

/// Refuses a log whose one-step residuals at the initial guess overflow; `sample_of(i)` is the
/// log sample residual i predicts.
void check_finite_start(ceres::Problem& problem, const DcmLog& log,
                        const std::function<const LogSample&(int)>& sample_of, int residuals_per_sample) {
  double cost = 0.0;
  std::vector<double> r;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &r, nullptr, nullptr);
  for (size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r[i] * r[i])) {
      refuse(log, row_text(sample_of(static_cast<int>(i) / residuals_per_sample)) +
                      ": the one-step prediction overflows (values out of any physical range?)");
    }
  }
  if (!std::isfinite(cost))
    refuse(log, "the sum of squared residuals overflows (values out of any physical range?)");
}

ceres::Solver::Summary solve(ceres::Problem& problem) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  // Ceres' gradient tolerance is absolute: with residuals of 1e-11 m it would stop far from the
  // minimum (a lag of 80 us fitted to a plant without one). Stop on the cost and the step.
  options.gradient_tolerance = 1e-30;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary;
}

/// Ceres' CONVERGENCE (else a numerical failure with its reason) and finite parameters.
void check_converged(const ceres::Solver::Summary& summary, const double* parameters, int size,
                     const std::string& what) {
  if (summary.termination_type != ceres::CONVERGENCE) {
    throw NumericalError(what + ": Ceres did not converge (" +
                         ceres::TerminationTypeToString(summary.termination_type) + ": " + summary.message +
                         ")");
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(parameters[i])) throw NumericalError(what + ": Ceres returned a non-finite parameter");
  }
  if (!std::isfinite(summary.final_cost)) throw NumericalError(what + ": the final cost is not finite");
}

/// The covariance of the parameters at the solution, scaled by the residual variance, after a
/// full-rank, well-conditioned Jacobian (else the log does not excite the model).
Eigen::MatrixXd checked_covariance(ceres::Problem& problem, double* parameters, int size, double cost,
                                   int residuals, const DcmLog& log, const std::string& what,
                                   const std::vector<std::string>& names) {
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
        refuse(log, "does not excite the model enough to identify " + what + " (" +
                        names[static_cast<size_t>(c)] +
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
  co.min_reciprocal_condition_number = 1e-14;
  co.null_space_rank = 0;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{parameters, parameters}};
  if (!covariance.Compute(blocks, &problem)) {
    refuse(log,
           "does not excite the model enough to identify " + what + " (Ceres' covariance is rank-deficient)");
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(size, size);
  covariance.GetCovarianceBlock(parameters, parameters, c.data());
  const double dof = std::max(1, residuals - size);
  Eigen::MatrixXd out = c * (2.0 * cost / dof);
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(out(i, i)) || out(i, i) < 0.0) {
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
  quiet_ceres_logging();
  const ParameterSpec& range = simulation_parameter("model.b");
  require_in_range("--b-initial", b_initial, range.min, range.max, "s");
  check_sampling(log);
  const auto [first, last] = window(log, from, to);
  const auto& s = log.samples;
  double p[3] = {b_initial, 0.0, 0.0};  // b, d_x, d_y
  ceres::Problem problem;
  for (size_t i = first; i < last; ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DcmStep, 2, 3>(new DcmStep(s[i], s[i + 1])),
                             nullptr, p);
  }
  problem.SetParameterLowerBound(p, 0, range.min);
  problem.SetParameterUpperBound(p, 0, range.max);
  check_finite_start(
      problem, log, [&](int i) -> const LogSample& { return s[first + 1 + static_cast<size_t>(i)]; }, 2);
  const ceres::Solver::Summary summary = solve(problem);
  check_converged(summary, p, 3, "b and d");
  if (p[0] <= range.min * (1.0 + 1e-9) || p[0] >= range.max * (1.0 - 1e-9)) {
    refuse(log, "the fitted b ran into the bound " + std::to_string(p[0]) +
                    " s of model.b: the log does not follow the DCM model");
  }
  const Eigen::MatrixXd cov = checked_covariance(problem, p, 3, summary.final_cost, summary.num_residuals,
                                                 log, "b and d", {"b", "d_x", "d_y"});
  DcmFit out;
  out.b = p[0];
  out.d = {p[1], p[2]};
  out.b_std = std::sqrt(cov(0, 0));
  out.d_std = {std::sqrt(cov(1, 1)), std::sqrt(cov(2, 2))};
  if (!(out.b_std <= kMaxRelativeStd * out.b) || !(out.d_std.maxCoeff() <= kMaxDisturbanceStd)) {
    refuse(log, "does not excite the model enough to identify b and d (standard deviations b " +
                    std::to_string(out.b_std) + " s, d " + std::to_string(out.d_std.maxCoeff()) + " m)");
  }
  out.samples = static_cast<int>(last - first + 1);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.rms = std::sqrt(2.0 * summary.final_cost / static_cast<double>(summary.num_residuals));
  out.summary = summary.BriefReport();
  return out;
}

namespace {

// One-step prediction of x and xi by the sampled plant (see log_fit.h); parameters kappa, a,
// d_x, d_y. The lag runs over the whole log up to the window's end.
struct PlantPrediction {
  const std::vector<LogSample>* log;
  std::vector<Eigen::Vector2d> f;  // x - v_c of every sample up to the window's last
  size_t first, last;
  double dt, b;
  size_t delay;

  template <typename T>
  bool operator()(T const* const* parameters, T* residual) const {
    const T* p = parameters[0];
    const T kappa = p[0], a = p[1];
    std::vector<T> lag_x(last), lag_y(last);
    T lx = T(f[0].x()), ly = T(f[0].y());
    for (size_t k = 0; k < last; ++k) {
      lx = a * lx + (T(1.0) - a) * T(f[k].x());
      ly = a * ly + (T(1.0) - a) * T(f[k].y());
      lag_x[k] = lx;
      lag_y[k] = ly;
    }
    const auto& s = *log;
    for (size_t k = first; k < last; ++k) {
      const size_t source = k >= delay ? k - delay : 0;
      for (int i = 0; i < 2; ++i) {
        const T acc = (kappa * (i == 0 ? lag_x[source] : lag_y[source]) - p[2 + i]) / (b * b);
        const double x = s[k].x[i];
        const double v = (s[k].xi[i] - x) / b;  // (2.1)
        const T x_next = x + v * dt + 0.5 * dt * dt * acc;
        const T v_next = v + dt * acc;
        residual[4 * (k - first) + static_cast<size_t>(i)] = T(s[k + 1].x[i]) - x_next;
        residual[4 * (k - first) + 2 + static_cast<size_t>(i)] = T(s[k + 1].xi[i]) - (x_next + b * v_next);
      }
    }
    return true;
  }
};

struct PlantProblem {
  ceres::Problem problem;
  double p[4];
};

void build_plant_problem(PlantProblem& out, const DcmLog& log, size_t first, size_t last, double dt, double b,
                         int delay, const double* start) {
  auto* functor = new PlantPrediction{&log.samples, {}, first, last, dt, b, static_cast<size_t>(delay)};
  for (size_t k = 0; k <= last; ++k) functor->f.push_back(log.samples[k].x - log.samples[k].v_c);
  auto* cost = new ceres::DynamicAutoDiffCostFunction<PlantPrediction, 4>(functor);
  cost->AddParameterBlock(4);
  cost->SetNumResiduals(static_cast<int>(4 * (last - first)));
  std::copy(start, start + 4, out.p);
  out.problem.AddResidualBlock(cost, nullptr, out.p);
  const ParameterSpec& lag = simulation_parameter("model.actuation_lag");
  out.problem.SetParameterLowerBound(out.p, 0, kKappaRange[0]);
  out.problem.SetParameterUpperBound(out.p, 0, kKappaRange[1]);
  out.problem.SetParameterLowerBound(out.p, 1, 0.0);
  out.problem.SetParameterUpperBound(out.p, 1, std::exp(-dt / lag.max));
}

double lag_of(double a, double dt) { return a <= 0.0 ? 0.0 : a >= 1.0 ? HUGE_VAL : -dt / std::log(a); }

}  // namespace

PlantFit fit_plant_model(const DcmLog& log, const PlantFitOptions& o) {
  quiet_ceres_logging();
  const ParameterSpec& b_range = simulation_parameter("model.b");
  require_in_range("--b", o.b, b_range.min, b_range.max, "s");
  const ParameterSpec& delay_range = simulation_parameter("model.delay_samples");
  // The best delay must lie below the largest one tried (the cost is seen to rise beyond it), so
  // at least the delays 0 and 1 are tried.
  require_int_in_range("--max-delay", o.max_delay, std::max(1L, static_cast<long>(delay_range.min)),
                       static_cast<long>(delay_range.max));
  if (!log.has_com) {
    refuse(
        log,
        "has no columns x_x, x_y: the plant stage needs the CoM (--stage dcm fits b and d from t, v_c, xi)");
  }
  const double dt = check_sampling(log);
  const auto [first, last] = window(log, o.from, o.to);
  const double start[4] = {1.0, std::exp(-dt / 0.005), 0.0, 0.0};  // kappa, a, d_x, d_y
  {
    PlantProblem probe;
    build_plant_problem(probe, log, first, last, dt, o.b, 0, start);
    check_finite_start(
        probe.problem, log,
        [&](int i) -> const LogSample& { return log.samples[first + 1 + static_cast<size_t>(i)]; }, 4);
  }
  PlantFit out;
  out.model_b = o.b;
  out.dt = dt;
  out.samples = static_cast<int>(last - first + 1);
  double best_cost = HUGE_VAL;
  double best[4] = {};
  ceres::Solver::Summary best_summary;
  for (int k = 0; k <= o.max_delay; ++k) {
    PlantProblem fit;
    build_plant_problem(fit, log, first, last, dt, o.b, k, start);
    const ceres::Solver::Summary summary = solve(fit.problem);
    const bool ok = summary.termination_type == ceres::CONVERGENCE && std::isfinite(summary.final_cost);
    out.rms_per_delay.push_back(ok ? std::sqrt(2.0 * summary.final_cost / summary.num_residuals) : HUGE_VAL);
    if (ok && summary.final_cost < best_cost) {
      best_cost = summary.final_cost;
      std::copy(fit.p, fit.p + 4, best);
      best_summary = summary;
      out.delay_samples = k;
    }
  }
  if (!std::isfinite(best_cost)) {
    // Report Ceres' reason for the delay 0.
    PlantProblem fit;
    build_plant_problem(fit, log, first, last, dt, o.b, 0, start);
    const ceres::Solver::Summary summary = solve(fit.problem);
    check_converged(summary, fit.p, 4, "the plant (kappa, lag, d)");
    throw NumericalError("the plant (kappa, lag, d): Ceres converged at no delay 0.." +
                         std::to_string(o.max_delay));
  }
  if (out.delay_samples == o.max_delay) {
    // A minimum on the bound of the search is no minimum: the cost may fall further beyond it
    // (a delay of 20 samples searched up to 10 gives a wrong kappa and lag that fit well).
    const bool top = o.max_delay >= static_cast<long>(delay_range.max);
    char rms[64];
    std::snprintf(rms, sizeof rms, "%.3g m there, %.3g m at delay 0", out.rms_per_delay.back(),
                  out.rms_per_delay.front());
    throw InputError("--max-delay",
                     "'" + log.source + "': the best delay is " + std::to_string(out.delay_samples) +
                         " samples, the largest tried; the residual may fall further beyond it (RMS " + rms +
                         ")" +
                         (top ? ", and that is the largest delay model.delay_samples takes: the log's delay "
                                "cannot be identified"
                              : ": widen --max-delay"));
  }
  PlantProblem fit;
  build_plant_problem(fit, log, first, last, dt, o.b, out.delay_samples, best);
  const Eigen::MatrixXd cov =
      checked_covariance(fit.problem, fit.p, 4, best_summary.final_cost, best_summary.num_residuals, log,
                         "the plant (kappa, lag, d)", {"kappa", "the lag", "d_x", "d_y"});
  const double a = best[1], a_std = std::sqrt(cov(1, 1));
  out.kappa = best[0];
  out.kappa_std = std::sqrt(cov(0, 0));
  out.lag_coefficient = a;
  out.lag_coefficient_std = a_std;
  out.actuation_lag = lag_of(a, dt);
  out.actuation_lag_std = 0.5 * (lag_of(a + a_std, dt) - lag_of(std::max(0.0, a - a_std), dt));
  out.d = {best[2], best[3]};
  out.d_std = {std::sqrt(cov(2, 2)), std::sqrt(cov(3, 3))};
  out.rms = std::sqrt(2.0 * best_summary.final_cost / best_summary.num_residuals);
  out.iterations = static_cast<int>(best_summary.iterations.size());
  out.summary = best_summary.BriefReport();
  const double lag_max = simulation_parameter("model.actuation_lag").max;
  if (out.kappa <= kKappaRange[0] * (1.0 + 1e-9) || out.kappa >= kKappaRange[1] * (1.0 - 1e-9) ||
      out.actuation_lag >= lag_max * (1.0 - 1e-6)) {
    refuse(log, "the plant fit ran into a bound (kappa " + std::to_string(out.kappa) + ", lag " +
                    std::to_string(out.actuation_lag) + " s): the log does not follow the plant model");
  }
  if (!(out.kappa_std <= kMaxRelativeStd * out.kappa) || !(out.actuation_lag_std <= kMaxLagStd) ||
      !(out.d_std.maxCoeff() <= kMaxDisturbanceStd)) {
    refuse(log, "does not excite the model enough to identify the plant (standard deviations kappa " +
                    std::to_string(out.kappa_std) + ", lag " + std::to_string(out.actuation_lag_std) +
                    " s, d " + std::to_string(out.d_std.maxCoeff()) + " m)");
  }
  return out;
}

UncertaintyBox uncertainty_from_fit(const PlantFit& f, double sigmas) {
  require_in_range("--sigmas", sigmas, 0.0, kMaxUncertaintySigmas);
  auto clip = [](const std::string& key, double lo, double hi) {
    const ParameterSpec& s = simulation_parameter(key);
    lo = std::min(std::max(lo, s.min), s.max);
    hi = std::min(std::max(hi, s.min), s.max);
    return std::pair<double, double>{lo, std::max(lo, hi)};
  };
  const double k_hi = f.kappa + sigmas * f.kappa_std, k_lo = f.kappa - sigmas * f.kappa_std;
  UncertaintyBox box;
  box.mass_error = clip("model.mass_error", 1.0 / k_hi - 1.0, k_lo > 0.0 ? 1.0 / k_lo - 1.0 : HUGE_VAL);
  box.height_error = {0.0, 0.0};
  const double a = f.lag_coefficient, a_std = f.lag_coefficient_std;
  box.actuation_lag = clip("model.actuation_lag", lag_of(std::max(0.0, a - sigmas * a_std), f.dt),
                           lag_of(a + sigmas * a_std, f.dt));
  box.delay_samples = {f.delay_samples, f.delay_samples};
  return box;
}

MeasuredForceScale measured_force_scale(const DcmLog& log, const PlantFit& fit, double from, double to) {
  if (!log.has_vrp)
    throw InputError("--log", "'" + log.source + "' has no measured VRP (v_m) to read the force scale from");
  const size_t count = log.samples.size();
  // The realised force per unit model mass of every sample, times b^2, with the fit's lag and delay.
  std::vector<Eigen::Vector2d> lagged(count);
  const double a = fit.lag_coefficient;
  for (size_t k = 0; k < count; ++k) {
    const Eigen::Vector2d f = log.samples[k].x - log.samples[k].v_c;
    lagged[k] = k == 0 ? f : Eigen::Vector2d(a * lagged[k - 1] + (1.0 - a) * f);
  }
  // Least squares of y = s l + c_axis over the window (an offset per axis: the disturbance).
  double sll = 0, sly = 0, sl[2] = {0, 0}, sy[2] = {0, 0}, m = 0, syy = 0;
  for (size_t k = 0; k < count; ++k) {
    const LogSample& q = log.samples[k];
    if (q.t < from || q.t > to) continue;
    const long j = static_cast<long>(k) - fit.delay_samples;
    const Eigen::Vector2d l = lagged[static_cast<size_t>(std::max(0L, j))];
    const Eigen::Vector2d y = q.x - q.v_m;
    for (int i = 0; i < 2; ++i) {
      sll += l[i] * l[i];
      sly += l[i] * y[i];
      syy += y[i] * y[i];
      sl[i] += l[i];
      sy[i] += y[i];
    }
    m += 1.0;
  }
  if (m < 10) throw InputError("--from/--to", "fewer than 10 samples of the log in the window");
  // With an offset per axis: centre each axis.
  const double lc = sll - (sl[0] * sl[0] + sl[1] * sl[1]) / m;
  const double yc = sly - (sl[0] * sy[0] + sl[1] * sy[1]) / m;
  const double ycc = syy - (sy[0] * sy[0] + sy[1] * sy[1]) / m;
  if (!(lc > 0.0))
    throw InputError("--log", "'" + log.source + "' has no horizontal force to read a scale from");
  MeasuredForceScale out;
  out.scale = yc / lc;
  const double residual = std::max(0.0, ycc - out.scale * yc);
  out.scale_std = std::sqrt(residual / std::max(1.0, 2.0 * m - 3.0) / lc);
  return out;
}

}  // namespace oilc

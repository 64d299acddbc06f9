#include "analysis/log_fit.h"

#include <ceres/ceres.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {

std::vector<LogSample> read_dcm_log(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError("--log", "cannot read '" + path + "'");
  std::string line;
  if (!std::getline(f, line)) throw InputError("--log", "'" + path + "' is empty");
  std::map<std::string, int> column;
  {
    std::stringstream ss(line);
    std::string name;
    int i = 0;
    while (std::getline(ss, name, ',')) column[name] = i++;
  }
  int idx[5];
  const char* names[5] = {"t", "v_c_x", "v_c_y", "xi_x", "xi_y"};
  for (int k = 0; k < 5; ++k) {
    auto it = column.find(names[k]);
    if (it == column.end()) throw InputError("--log", "'" + path + "' has no column " + names[k]);
    idx[k] = it->second;
  }
  std::vector<LogSample> out;
  long row = 1;
  while (std::getline(f, line)) {
    ++row;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    double v[5];
    for (int k = 0; k < 5; ++k) {
      if (idx[k] >= static_cast<int>(cells.size())) {
        throw InputError("--log", "'" + path + "' row " + std::to_string(row) + " is short");
      }
      v[k] = parse_real(std::string("--log row ") + std::to_string(row), cells[static_cast<size_t>(idx[k])]);
    }
    out.push_back({v[0], {v[1], v[2]}, {v[3], v[4]}});
  }
  return out;
}

namespace {

// One-step prediction error of the DCM under the held commanded VRP plus d.
struct DcmStep {
  DcmStep(const LogSample& a, const LogSample& b) : a_(a), b_(b) {}
  template <typename T>
  bool operator()(const T* const b, const T* const d, T* residual) const {
    const T dt = T(b_.t - a_.t);
    const T grow = ceres::exp(dt / b[0]);
    for (int i = 0; i < 2; ++i) {
      const T v = T(a_.v_c[i]) + d[i];
      residual[i] = T(b_.xi[i]) - (v + grow * (T(a_.xi[i]) - v));
    }
    return true;
  }
  LogSample a_, b_;
};

}  // namespace

DcmFit fit_dcm_model(const std::vector<LogSample>& log, double b_initial, double from, double to) {
  require_positive("--b-initial", b_initial, "s");
  std::vector<const LogSample*> use;
  for (const auto& s : log) {
    if (s.t >= from && s.t <= to) use.push_back(&s);
  }
  if (use.size() < 10) throw InputError("--from/--to", "need at least 10 log samples in the window");
  double b = b_initial;
  double d[2] = {0.0, 0.0};
  ceres::Problem problem;
  for (size_t i = 0; i + 1 < use.size(); ++i) {
    if (!(use[i + 1]->t > use[i]->t)) throw InputError("--log", "times must increase");
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<DcmStep, 2, 1, 2>(new DcmStep(*use[i], *use[i + 1])),
                             nullptr, &b, d);
  }
  problem.SetParameterLowerBound(&b, 0, 1e-3);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable() || !std::isfinite(b) || !std::isfinite(d[0]) || !std::isfinite(d[1])) {
    throw NumericalError("Ceres did not find a usable fit: " + summary.BriefReport());
  }
  DcmFit out;
  out.b = b;
  out.d = {d[0], d[1]};
  out.samples = static_cast<int>(use.size());
  out.iterations = static_cast<int>(summary.iterations.size());
  out.rms = std::sqrt(2.0 * summary.final_cost / (2.0 * static_cast<double>(use.size() - 1)));
  out.summary = summary.BriefReport();
  return out;
}

}  // namespace oilc

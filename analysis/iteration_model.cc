#include "analysis/iteration_model.h"

#include <cmath>

#include "analysis/mismatch_model.h"
#include "model/errors.h"
#include "model/limits.h"
#include "model/step_plan.h"

namespace oilc {

IterationModel constant_gain_model(int n, double t_iter, double kf, double kl) {
  IterationModel m;
  m.n = n;
  m.t_iter = t_iter;
  m.kf_ss = m.kf_ds = kf;
  m.kl_lateral = m.kl_sagittal = kl;
  return m;
}

void validate(const IterationModel& m) {
  require_int_in_range("waypoints", m.n, 1, limits::kMaxAnalysisWaypoints);
  require_positive("t-iter", m.t_iter, "s");
  require_in_range("ds-share", m.ds_share, 0.01, 0.99);
  require_positive("b", m.b, "s");
  require_positive("kxi", m.kxi, "1/s");
  require_in_range("kf", m.kf_ss, -limits::kAnalysisGain, limits::kAnalysisGain);
  require_in_range("kf-ds", m.kf_ds, -limits::kAnalysisGain, limits::kAnalysisGain);
  require_in_range("kl", m.kl_lateral, -limits::kAnalysisGain, limits::kAnalysisGain);
  require_in_range("kl-sagittal", m.kl_sagittal, -limits::kAnalysisGain, limits::kAnalysisGain);
  require_in_range("turn-angle", m.turn_angle, -M_PI, M_PI, "rad");
  if (m.terminal == TerminalAnchor::kPrinted && m.n < 2) {
    throw InputError("terminal", "the printed terminal needs waypoints >= 2");
  }
  require_int_in_range("q-filter", m.q_filter, 0, limits::kMaxQFilter);
  if (m.q_filter >= m.n) {
    throw InputError("q-filter", "the Q-filter half-width must be below the waypoints per iteration (" +
                                     std::to_string(m.n) + "), got " + std::to_string(m.q_filter));
  }
  validate(m.plant, m.waypoint_duration());
}

std::vector<bool> single_support_pattern(int n, double t_iter, double ds_share) {
  WalkParameters w;
  w.double_support = ds_share * t_iter / 2.0;
  w.single_support = t_iter / 2.0 - w.double_support;
  w.iterations = 2;
  w.start_transfer = w.double_support;
  const StepPlan plan(w);
  const auto samples = plan.waypoint_samples(t_iter / n, n + 2);
  std::vector<bool> ss(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) ss[static_cast<size_t>(j)] = samples[static_cast<size_t>(j)].single_support;
  return ss;
}

namespace {
std::vector<double> forgetting_factors(const IterationModel& m) {
  if (m.constant_gains()) return {m.kf_ss};
  const std::vector<bool> ss = single_support_pattern(m.n, m.t_iter, m.ds_share);
  std::vector<double> kf(ss.size());
  for (size_t j = 0; j < ss.size(); ++j) kf[j] = ss[j] ? m.kf_ss : m.kf_ds;
  return kf;
}
}  // namespace

LiftedSpec lifted_spec(const IterationModel& m, bool sagittal) {
  validate(m);
  LiftedSpec s;
  s.n = m.n;
  s.T = m.waypoint_duration();
  s.b = m.b;
  s.kxi = m.kxi;
  s.mode = m.mode;
  s.terminal = m.terminal;
  s.q_filter = m.q_filter;
  const double kl = sagittal ? m.kl_sagittal : m.kl_lateral;
  s.gains.clear();
  for (double kf : forgetting_factors(m)) s.gains.push_back({kf, kl});
  return s;
}

PlanarLiftedSpec planar_spec(const IterationModel& m) {
  validate(m);
  PlanarLiftedSpec p;
  p.n = m.n;
  p.T = m.waypoint_duration();
  p.b = m.b;
  p.kxi = m.kxi;
  p.turn_angle = m.turn_angle;
  p.mode = m.mode;
  p.terminal = m.terminal;
  p.q_filter = m.q_filter;
  p.kf = forgetting_factors(m);
  p.kl_sagittal = {m.kl_sagittal};
  p.kl_lateral = {m.kl_lateral};
  return p;
}

Eigen::MatrixXd build_iteration_matrix(const IterationModel& m) {
  if (!m.plant.is_nominal()) {
    return m.needs_plane() ? mismatch_planar_iteration_matrix(planar_spec(m), m.plant)
                           : mismatch_iteration_matrix(lifted_spec(m), m.plant);
  }
  return m.needs_plane() ? planar_iteration_matrix(planar_spec(m)) : iteration_matrix(lifted_spec(m));
}

long iteration_matrix_dimension(const IterationModel& m) {
  validate(m);
  const int axes = m.needs_plane() ? 2 : 1;
  if (m.plant.is_nominal()) return static_cast<long>(axes) * (m.n + 1 + m.q_filter);
  return mismatch_dimension(m.plant, waypoint_interval(m.waypoint_duration(), m.b, m.kxi), m.n, axes,
                            m.q_filter);
}

}  // namespace oilc

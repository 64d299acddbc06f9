#include "analysis/lifted_model.h"

#include <unistd.h>

#include <cmath>
#include <sstream>

#include "model/errors.h"
#include "model/geometry.h"
#include "model/limits.h"
#include "model/trajectory.h"

namespace oilc {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Applies step maps to many states at once. Rows hold x (a rows) and u_0..u_{n-1}
/// (a rows each, stored circularly so that the shift register never copies); columns are
/// states. With `affine`, the last column carries the response to the disturbance.
class StepPropagator {
 public:
  StepPropagator(int n, int axes, const WaypointInterval& w, const ReferenceWeights& rw, ErrorSignal mode,
                 bool affine, const Eigen::VectorXd& disturbance, int q_filter = 0)
      : n_(n),
        a_(axes),
        q_(q_filter),
        ring_(n + q_filter),
        w_(w),
        rw_(rw),
        mode_(mode),
        affine_(affine),
        d_(disturbance),
        taps_(q_filter_weights(q_filter)) {
    const int dim = a_ * (n_ + 1 + q_);
    S_ = RowMatrix::Zero(dim, dim + (affine_ ? 1 : 0));
    for (int l = 0; l < dim; ++l) S_(physical_row(l), l) = 1.0;  // the identity, for q = 0
  }

  /// Starts from one state in logical order (x, u_0, ..., u_{n-1}, u_{-w}, ..., u_{-1}) instead
  /// of the identity: column 0 carries it, the affine column (if any) the response to the
  /// disturbance from zero.
  void start_from(const Eigen::VectorXd& state) {
    offset_ = 0;
    S_ = RowMatrix::Zero(S_.rows(), affine_ ? 2 : 1);
    for (Eigen::Index l = 0; l < state.size(); ++l) S_(physical_row(static_cast<int>(l)), 0) = state[l];
  }

  /// One waypoint step; `commanded` (if given) receives c_k of every column (3.22).
  void step(const StepGains& g, RowMatrix* commanded = nullptr) {
    const Eigen::Index cols = S_.cols();
    RowMatrix r = RowMatrix::Zero(a_, cols), r_after = r, r_next = r;
    for (int m = 0; m < n_; ++m) {
      const auto u = block(m);
      r.noalias() += rw_.before[m] * u;
      r_after.noalias() += rw_.after[m] * u;
      if (m >= 1) r_next.noalias() += rw_.before[m - 1] * u;
    }
    const auto x = S_.topRows(a_);
    const auto u0 = block(0);
    const RowMatrix c = u0 + w_.zeta * (x - r);  // (3.22)
    if (commanded) *commanded = c;
    RowMatrix u_new;
    if (q_ == 0) {
      u_new = g.R * (g.kf * u0 - g.K * c);  // (3.23) / (3.41)
    } else {
      RowMatrix qu = RowMatrix::Zero(a_, cols);  // (Q u)_k, docs/lifted-model.md
      for (int j = -q_; j <= q_; ++j) qu.noalias() += taps_[static_cast<size_t>(j + q_)] * block(j);
      u_new = g.R * (g.kf * qu - g.K * c);
    }
    if (affine_ && mode_ == ErrorSignal::kMeasured) {
      u_new.col(cols - 1) -= g.R * g.K * d_;  // m = c + d (3.25)
    }
    r_after.noalias() += rw_.after[n_] * u_new;  // (3.29)
    r_next.noalias() += rw_.before[n_ - 1] * u_new;
    RowMatrix x_next = r_next + w_.E * (x - r_after);  // (3.32)
    if (affine_) {
      for (int i = 0; i < a_; ++i) x_next(i, cols - 1) -= w_.disturbance_drift(d_[i]);
    }
    block(-q_) = u_new;  // the oldest slot (u_{k-w}; u_k without the filter) takes the newest
    offset_ = (offset_ + 1) % ring_;
    S_.topRows(a_) = x_next;
  }

  /// The propagated states in logical order (x, u_0, ..., u_{n-1}, u_{-w}, ..., u_{-1}).
  RowMatrix states() const {
    RowMatrix out(S_.rows(), S_.cols());
    for (int l = 0; l < static_cast<int>(S_.rows()); ++l) out.row(l) = S_.row(physical_row(l));
    return out;
  }

 private:
  // Offset u_{k+m}, -w <= m < n, lives in ring slot (offset + m + w) mod (n + w).
  Eigen::Index slot_row(int m) const { return a_ * (1 + (offset_ + m + q_) % ring_); }
  RowMatrix::RowsBlockXpr block(int m) { return S_.middleRows(slot_row(m), a_); }
  RowMatrix::ConstRowsBlockXpr block(int m) const { return S_.middleRows(slot_row(m), a_); }
  // The physical row of logical row l (order of states()).
  int physical_row(int l) const {
    if (l < a_) return l;
    const int blk = l / a_ - 1, i = l % a_;
    const int m = blk < n_ ? blk : blk - n_ - q_;  // u_0..u_{n-1}, then u_{-w}..u_{-1}
    return static_cast<int>(slot_row(m)) + i;
  }

  int n_, a_, q_, ring_;
  WaypointInterval w_;
  ReferenceWeights rw_;
  ErrorSignal mode_;
  bool affine_;
  Eigen::VectorXd d_;
  std::vector<double> taps_;
  RowMatrix S_;
  int offset_ = 0;
};

void validate(int n, double T, double b, double kxi) {
  require_int_in_range("waypoints", n, 1, limits::kMaxAnalysisWaypoints);
  require_positive("waypoint duration T", T, "s");
  require_positive("b", b, "s");
  require_positive("kxi", kxi, "1/s");
}

template <typename V>
const typename V::value_type& per_waypoint(const V& v, int j, const char* name, int n) {
  if (v.size() == 1) return v.front();
  if (static_cast<int>(v.size()) != n) {
    throw InputError(name,
                     "needs 1 or n = " + std::to_string(n) + " entries, got " + std::to_string(v.size()));
  }
  return v[static_cast<size_t>(j)];
}

void require_gain(const std::string& name, double g) {
  require_finite(name, g);
  require_in_range(name, g, -limits::kAnalysisGain, limits::kAnalysisGain);
}

}  // namespace

double WaypointInterval::weight(int m) const {
  if (m == 0) return alpha;
  return (beta + gamma * alpha) * std::pow(gamma, m - 1);
}

double WaypointInterval::disturbance_drift(double d) const {
  // D(T) = E int_0^T e^{k_xi tau} d dtau = d (1 - E) / k_xi (3.32), divided by b.
  return d * (1.0 - E) / (kxi * b);
}

WaypointInterval waypoint_interval(double T, double b, double kxi) {
  validate(1, T, b, kxi);
  const DcmCoefficients c = dcm_coefficients(PolynomialOrder::kLinear, 0.0, T, b);  // (3.21)
  return {T, b, kxi, c.alpha, c.beta, c.gamma, std::exp(-kxi * T), 1.0 + kxi * b};
}

ReferenceWeights reference_weights(const WaypointInterval& w, int n, TerminalAnchor terminal) {
  ReferenceWeights rw;
  rw.before.resize(static_cast<size_t>(n));
  rw.after.resize(static_cast<size_t>(n) + 1);
  double tail = w.beta + w.gamma * w.alpha;  // w_m for m >= 1, updated by gamma each step
  for (int m = 0; m <= n; ++m) {
    const double wm = m == 0 ? w.alpha : tail;
    if (m >= 1) tail *= w.gamma;
    if (m < n) rw.before[static_cast<size_t>(m)] = wm;
    rw.after[static_cast<size_t>(m)] = wm;
  }
  if (terminal == TerminalAnchor::kPrinted) {
    if (n < 2) throw InputError("terminal", "the printed terminal needs n >= 2 waypoints");
    // Anchored at the original DCM of the newest waypoint: it enters only through beta.
    rw.before[static_cast<size_t>(n - 1)] = w.beta * std::pow(w.gamma, n - 2);
    rw.after[static_cast<size_t>(n)] = w.beta * std::pow(w.gamma, n - 1);
  }
  return rw;
}

Eigen::Matrix2d one_waypoint_matrix_closed_form(double T, double b, double kxi, double kf, double kl) {
  validate(1, T, b, kxi);
  const double r = b / T, g = std::exp(-T / b);
  const double alpha = 1 - r + r * g, beta = r - (1 + r) * g, gamma = g;  // (3.21)
  const double zeta = 1 + kxi * b;
  const double E = std::exp(-kxi * T);
  const double a4 = kf + kl * (zeta * alpha - 1);  // (3.27)
  const double a3 = -kl * zeta;
  const double a2 = alpha * a4 - E * (alpha + a4 * (beta + gamma * alpha));  // (3.33)
  const double a1 = E + alpha * a3 + E * kl * zeta * (beta + gamma * alpha);
  Eigen::Matrix2d A;
  A << a1, a2, a3, a4;  // (3.34), state (xi_i, v_l,i)
  return A;
}

namespace {
AffineIterationMap propagate(const LiftedSpec& s, bool affine, double d, int steps_from, int steps) {
  validate(s.n, s.T, s.b, s.kxi);
  validate_q_filter(s.q_filter, s.n);
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  const ReferenceWeights rw = reference_weights(w, s.n, s.terminal);
  Eigen::VectorXd dv(1);
  dv << d;
  StepPropagator prop(s.n, 1, w, rw, s.mode, affine, dv, s.q_filter);
  for (int k = steps_from; k < steps_from + steps; ++k) prop.step(step_gains(s, k));
  const RowMatrix S = prop.states();
  const Eigen::Index dim = lifted_dimension(s);
  AffineIterationMap out;
  out.A = S.leftCols(dim);
  out.c = affine ? Eigen::VectorXd(S.col(dim)) : Eigen::VectorXd::Zero(dim);
  return out;
}
}  // namespace

Eigen::MatrixXd step_map(const LiftedSpec& spec, int waypoint) {
  // One step, with the state re-ordered so that (x, u_{k+1}, ..., u_{k+n}) is the result.
  return propagate(spec, false, 0.0, waypoint, 1).A;
}

long lifted_dimension(const LiftedSpec& spec) { return 1L + spec.n + spec.q_filter; }

void validate_q_filter(int q_filter, int n) {
  q_filter_weights(q_filter);  // the key's own range
  if (q_filter >= n) {
    throw InputError("learning.q_filter", "the Q-filter half-width must be below the " + std::to_string(n) +
                                              " waypoints per iteration, got " + std::to_string(q_filter));
  }
}

Eigen::MatrixXd iteration_matrix(const LiftedSpec& spec) {
  require_dense_route_fits(lifted_dimension(spec));
  return propagate(spec, false, 0.0, 0, spec.n).A;
}

AffineIterationMap iteration_affine_map(const LiftedSpec& spec, double d) {
  require_finite("disturbance", d);
  require_dense_route_fits(lifted_dimension(spec));
  return propagate(spec, true, d, 0, spec.n);
}

std::vector<double> commanded_offsets_along(const LiftedSpec& s, const Eigen::VectorXd& state, double d) {
  validate(s.n, s.T, s.b, s.kxi);
  validate_q_filter(s.q_filter, s.n);
  require_finite("disturbance", d);
  if (state.size() != lifted_dimension(s)) {
    throw InputError("state", "needs 1 + n + q_filter = " + std::to_string(lifted_dimension(s)) +
                                  " entries, got " + std::to_string(state.size()));
  }
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  const ReferenceWeights rw = reference_weights(w, s.n, s.terminal);
  Eigen::VectorXd dv(1);
  dv << d;
  StepPropagator prop(s.n, 1, w, rw, s.mode, true, dv, s.q_filter);
  prop.start_from(state);
  std::vector<double> out(static_cast<size_t>(s.n));
  RowMatrix c;
  for (int k = 0; k < s.n; ++k) {
    prop.step(step_gains(s, k), &c);
    out[static_cast<size_t>(k)] = c(0, 0) + c(0, 1);  // from the state, plus the disturbance's share
  }
  return out;
}

Eigen::MatrixXd planar_iteration_matrix(const PlanarLiftedSpec& s) {
  validate(s.n, s.T, s.b, s.kxi);
  require_finite("turn angle", s.turn_angle);
  validate_q_filter(s.q_filter, s.n);
  const long dim = 2L * (s.n + 1 + s.q_filter);
  require_dense_route_fits(dim);
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  const ReferenceWeights rw = reference_weights(w, s.n, s.terminal);
  StepPropagator prop(s.n, 2, w, rw, s.mode, false, Eigen::VectorXd::Zero(2), s.q_filter);
  for (int k = 0; k < s.n; ++k) prop.step(step_gains(s, k));
  return in_next_iteration_frame(prop.states().leftCols(dim), s.turn_angle);
}

StepGains step_gains(const LiftedSpec& s, int k) {
  const WaypointGains& g = per_waypoint(s.gains, k % s.n, "gains", s.n);
  require_gain("k_f", g.kf);
  require_gain("k_l", g.kl);
  return {g.kf, Eigen::MatrixXd::Constant(1, 1, g.kl), Eigen::MatrixXd::Identity(1, 1)};
}

StepGains step_gains(const PlanarLiftedSpec& s, int k) {
  require_finite("turn angle", s.turn_angle);
  const int j = k % s.n;
  const double kf = per_waypoint(s.kf, j, "k_f", s.n);
  const double ks = per_waypoint(s.kl_sagittal, j, "k_l,sa", s.n);
  const double kl = per_waypoint(s.kl_lateral, j, "k_l,la", s.n);
  require_gain("k_f", kf);
  require_gain("k_l,sa", ks);
  require_gain("k_l,la", kl);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2, 2);
  K(0, 0) = ks;  // iteration 0's frame is the world frame: sagittal = x, lateral = y
  K(1, 1) = kl;
  return {kf, K, rotation(s.turn_angle)};
}

Eigen::MatrixXd in_next_iteration_frame(Eigen::MatrixXd A, double turn_angle) {
  const Eigen::Matrix2d Rt = rotation(turn_angle).transpose();
  for (Eigen::Index blk = 0; blk + 1 < A.rows(); blk += 2) A.middleRows(blk, 2) = Rt * A.middleRows(blk, 2);
  return A;
}

double dense_route_memory_bytes(long dimension) {
  // The matrix, the Hessenberg/Schur workspace and the complex eigenvectors of the solver.
  const double d = static_cast<double>(dimension);
  return 8.0 * d * d * 6.0;
}

void require_dense_route_fits(long dimension) {
  double limit = 4.0 * 1024 * 1024 * 1024;  // 4 GiB, or half the machine's memory if less
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) limit = std::min(limit, 0.5 * static_cast<double>(pages) * page);
  const double need = dense_route_memory_bytes(dimension);
  if (need > limit) {
    std::ostringstream os;
    os.precision(3);
    os << "the dense route for a " << dimension << " x " << dimension << " iteration matrix needs about "
       << need / (1024.0 * 1024 * 1024) << " GiB, more than the " << limit / (1024.0 * 1024 * 1024)
       << " GiB it may use (the polynomial route, for constant gains, and the matrix-free Arnoldi "
          "route, --method arnoldi, need no matrix)";
    throw ResourceLimitError("waypoints", os.str());
  }
}

}  // namespace oilc

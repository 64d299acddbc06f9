#include "analysis/transient_metrics.h"

#include <cmath>
#include <complex>

#include "analysis/mismatch_model.h"
#include "model/errors.h"

namespace oilc {
namespace {

using C = std::complex<double>;

int index_of(const PlantBlock& b, const char* name) {
  for (int i = 0; i < b.size(); ++i) {
    if (b.states[static_cast<size_t>(i)] == name) return i;
  }
  throw std::logic_error(std::string("plant block without state ") + name);
}

// The n-th roots of q (q != 0): |q|^{1/n} e^{i theta_j / n}, theta_j = arg q + 2 pi j.
template <typename F>
double max_over_roots(double q, int n, F mu_of) {
  double rho = 0.0;
  for (int j = 0; j < n; ++j) {
    const double theta = std::arg(C(q, 0.0)) + 2.0 * M_PI * j;
    rho = std::max(rho, std::abs(mu_of(theta)));
  }
  return rho;
}

}  // namespace

TransientMetrics transient_metrics(const IterationModel& m, const TransientMetricOptions& o) {
  require_int_in_range("max iterations", o.max_iterations, 1, 100000);
  require_in_range("settle", o.settle, 1e-12, 0.1);
  if (m.turn_angle != 0.0) {
    throw InputError("turn-angle", "the transient metrics are per axis; turning couples the axes");
  }
  const LiftedSpec spec = lifted_spec(m);
  const int n = spec.n, wq = spec.q_filter;
  const WaypointInterval w = waypoint_interval(spec.T, spec.b, spec.kxi);
  validate(m.plant, w.T);
  const PlantBlock block = plant_block(m.plant, w, spec.mode);
  // With the Q-filter the state ends with the history u_{-w}..u_{-1} (docs/lifted-model.md).
  const int P = block.size(), dim = P + n + wq;
  require_dense_route_fits(dim);
  const int com = index_of(block, "com"), vel = index_of(block, "com_velocity");

  // One iteration, recording the DCM error row xi - xi_d = com + b com_velocity of Phi_k.
  MismatchPropagator prop(n, 1, block, reference_weights(w, n, spec.terminal), Eigen::VectorXd(), wq);
  Eigen::MatrixXd R(n, dim);  // row k: DCM error at waypoint k as a function of s_0
  R.row(0).setZero();
  R(0, com) = 1.0;
  R(0, vel) = spec.b;
  for (int k = 0; k < n; ++k) {
    prop.step(step_gains(spec, k));
    if (k + 1 < n) {
      const Eigen::MatrixXd S = prop.states();
      R.row(k + 1) = S.row(com) + spec.b * S.row(vel);
    }
  }
  const Eigen::MatrixXd A = prop.states();

  // Inputs: the offsets only (the plant starts on its reference). The filter's history rows start
  // at zero, as the learner's history does before its first update: the profile u^0 is the list
  // the learner starts from, not the tail of an earlier pass.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(dim, n);  // A^i restricted to the offset columns
  B.middleRows(P, n).setIdentity();
  if (o.start_on_learned_reference) {
    // The DCM on the learned reference: xi - xi_d = r_0 = sum_m w_m u_m, carried by the CoM
    // velocity (xi = x + b x_dot) with the CoM on its reference.
    const ReferenceWeights rw = reference_weights(w, n, spec.terminal);
    for (int m = 0; m < n; ++m) B(vel, m) = rw.before[static_cast<size_t>(m)] / spec.b;
  }
  // The identity part of A_uu: what multiplies u^i_j itself in u^{i+1}_j, as a function of time,
  // not of the waypoint grid. Unfiltered, the pure learning recursion u^{i+1}_j = (k_f,j - k_l) u^i_j.
  // With the filter the forgetting term k_f (Q u)_j is a smoothing kernel of fixed physical width
  // (the smoothing time dt_ILC sqrt(w/2)): as dt_ILC is refined at that width its weight on u_j
  // itself, q_0 ~ 1 / sqrt(pi w), vanishes, so it belongs to the coupling and only the error's
  // direct term -k_l u^i_j is left. (Counting k_f q_0 on the diagonal instead would make the
  // figure depend on dt_ILC: the discrete row sum |k_f q_0 - k_l| + k_f (1 - q_0) changes with w.)
  Eigen::ArrayXd q(n), qi = Eigen::ArrayXd::Ones(n);
  for (int j = 0; j < n; ++j) {
    const StepGains g = step_gains(spec, j);
    q(j) = (wq == 0 ? g.kf : 0.0) - g.K(0, 0);
  }
  TransientMetrics out;
  double last_below = 0.0;  // iteration from which every a_j <= 0.1 so far
  bool below = false;
  for (int i = 0; i <= o.max_iterations; ++i) {
    // DCM error at every waypoint of iteration i: R A^i on the offset columns.
    const Eigen::MatrixXd D = R * B;
    const double dcm = D.cwiseAbs().rowwise().sum().maxCoeff();
    out.dcm_response = std::max(out.dcm_response, dcm);
    // ||A^i_uu||_inf with the identity part q_j^i apart from the coupling: |q_j^i| + sum |coupling|,
    // the norm of the operator a VRP profile (a function of time, not of the waypoint grid) sees.
    Eigen::MatrixXd coupling = B.middleRows(P, n);
    coupling.diagonal() -= qi.matrix();
    const double a = (qi.abs() + coupling.cwiseAbs().rowwise().sum().array()).maxCoeff();
    qi *= q;
    if (!std::isfinite(a) || !std::isfinite(dcm))
      throw NumericalError("the transient metrics are not finite");
    if (i >= 1 && a > out.offset_amplification) {
      out.offset_amplification = a;
      out.offset_peak_iteration = i;
    }
    if (a <= 0.1) {
      if (!below) last_below = i;
      below = true;
    } else {
      below = false;
    }
    out.iterations_examined = i;
    if (i >= 1 && a < o.settle && dcm < o.settle) break;
    if (i < o.max_iterations) B = A * B;
  }
  if (below) out.iterations_to_10x = static_cast<int>(last_below);
  return out;
}

double first_order_spectral_radius(int n, double t_iter, double b, double kxi, double kf, double kl) {
  require_int_in_range("waypoints", n, 1, 100000000);
  const double q = kf - kl;
  if (q == 0.0) throw InputError("k_f - k_l", "the first-order shift needs k_f != k_l");
  const WaypointInterval w = waypoint_interval(t_iter / n, b, kxi);
  const double K = kl * w.zeta * w.E * w.weight(n);  // docs/lifted-model.md, the polynomial
  return max_over_roots(q, n, [&](double theta) {
    const C lambda0 = std::pow(std::abs(q), 1.0 / n) * std::exp(C(0.0, theta / n));
    return q * (1.0 + K / (lambda0 - w.E));
  });
}

double continuum_spectral_radius(double t_iter, double b, double kxi, double kf, double kl) {
  require_positive("T_iter", t_iter, "s");
  const double q = kf - kl;
  if (q == 0.0) throw InputError("k_f - k_l", "the first-order shift needs k_f != k_l");
  const double eps = kl * (1.0 + kxi * b) * std::exp(-t_iter / b);
  // Only the roots next to the positive real axis matter; j beyond a few turns adds i 2 pi j.
  return max_over_roots(q, 64, [&](double theta) {
    return q * (1.0 + eps / (b * kxi + (b / t_iter) * C(std::log(std::abs(q)), theta)));
  });
}

double rho_shift_parameter(double t_iter, double b, double kxi, double kf, double kl) {
  const double q = kf - kl;
  if (q == 0.0) throw InputError("k_f - k_l", "the first-order shift needs k_f != k_l");
  const double eps = kl * (1.0 + kxi * b) * std::exp(-t_iter / b);
  double worst = 0.0;
  for (int j = -4; j <= 4; ++j) {
    const double theta = std::arg(C(q, 0.0)) + 2.0 * M_PI * j;
    worst = std::max(worst, std::abs(eps / (b * kxi + (b / t_iter) * C(std::log(std::abs(q)), theta))));
  }
  return worst;
}

}  // namespace oilc

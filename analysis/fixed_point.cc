#include "analysis/fixed_point.h"

#include <Eigen/LU>
#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <cmath>

#include "model/errors.h"

namespace oilc {

double disturbance_of_force(double force, double b, double mass) {
  require_finite("force", force);
  require_positive("mass", mass, "kg");
  return -b * b * force / mass;
}

VrpOffsets closed_form_fixed_point(double T, double b, double kxi, double kf, double kl, ErrorSignal mode,
                                   double d) {
  const WaypointInterval w = waypoint_interval(T, b, kxi);
  require_finite("d", d);
  if (kl == 0.0) throw InputError("k_l", "(3.72) divides by k_l: must be non-zero");
  const double alpha = w.alpha, gamma = w.gamma, zeta = w.zeta, E = w.E;
  const double D = d * (1.0 - E) / kxi;  // D(T) of (3.32) for constant d
  // (3.70); its kappa and psi enter only the e and F of (3.71), which multiply the desired VRP
  // and DCM: both are zero for the offsets from the reference, so neither is needed here.
  const double phi = (alpha - E * (1 - gamma + alpha * gamma)) / (1 - E);
  const double varpi = D / (b * (1 - E));
  // (3.71)
  const double eta = kf - kl + alpha * kl * zeta - kl * phi * zeta;
  if (std::abs(1.0 - eta) < 1e-14) throw InputError("gains", "eta = 1 in (3.71): no fixed point");
  VrpOffsets out;
  if (mode == ErrorSignal::kMeasured) {
    out.measured = (d - varpi * zeta) * (kf - 1) / (eta - 1);  // (3.72)
    out.commanded = out.measured - d;
  } else {
    out.commanded = varpi * zeta * (kf - 1) / (1 - eta);  // (3.73)
    out.measured = out.commanded + d;
  }
  return out;
}

// Offsets at each waypoint of one pass through the iteration from state s (the lifted model's
// step maps; the sparse route below is the independent one).
std::vector<VrpOffsets> offsets_along(const LiftedSpec& spec, const Eigen::VectorXd& s, double d) {
  const std::vector<double> c = commanded_offsets_along(spec, s, d);
  std::vector<VrpOffsets> out(c.size());
  for (size_t k = 0; k < c.size(); ++k) out[k] = {c[k] + d, c[k]};  // m = c + d (3.25)
  return out;
}

FixedPoint lifted_fixed_point(const LiftedSpec& spec, double d) {
  const AffineIterationMap m = iteration_affine_map(spec, d);
  const Eigen::Index dim = m.A.rows();
  const Eigen::MatrixXd I_minus_A = Eigen::MatrixXd::Identity(dim, dim) - m.A;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(I_minus_A);
  if (!lu.isInvertible()) throw NumericalError("I - A is singular: no unique fixed point");
  FixedPoint out;
  out.state = lu.solve(m.c);
  if (!out.state.allFinite()) throw NumericalError("lifted fixed point is not finite");
  out.per_waypoint = offsets_along(spec, out.state, d);
  return out;
}

FixedPoint sparse_periodic_fixed_point(const LiftedSpec& spec, double d) {
  if (spec.terminal != TerminalAnchor::kAnalysis) {
    throw InputError("terminal", "the sparse periodic route supports the analysis terminal only");
  }
  require_finite("d", d);
  const int n = spec.n;
  validate_q_filter(spec.q_filter, n);
  const int q = spec.q_filter;
  const std::vector<double> taps = q_filter_weights(q);
  const WaypointInterval w = waypoint_interval(spec.T, spec.b, spec.kxi);
  const double alpha = w.alpha, gamma = w.gamma, zeta = w.zeta, E = w.E;
  const double w1 = w.beta + w.gamma * w.alpha;
  const double wn = w.weight(n);
  const double g_tail = std::pow(gamma, n - 1);
  // Unknowns: x_k -> 3k, u_k -> 3k+1, G_k -> 3k+2 (indices mod n).
  auto X = [&](int k) { return 3 * (((k % n) + n) % n); };
  auto U = [&](int k) { return X(k) + 1; };
  auto G = [&](int k) { return X(k) + 2; };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>((20 + 2 * q) * n));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 * n);
  // r_k = alpha u_k + w1 (G_{k+1} - gamma^{n-1} G_k), the learned DCM before the update at k.
  auto add_r = [&](int row, int k, double scale) {
    t.emplace_back(row, U(k), scale * alpha);
    t.emplace_back(row, G(k + 1), scale * w1);
    t.emplace_back(row, G(k), -scale * w1 * g_tail);
  };
  for (int k = 0; k < n; ++k) {
    const WaypointGains& g = spec.gains.size() == 1 ? spec.gains.front() : spec.gains[k];
    // G_k - u_k - gamma G_{k+1} = 0
    const int rg = G(k);
    t.emplace_back(rg, G(k), 1.0);
    t.emplace_back(rg, U(k), -1.0);
    t.emplace_back(rg, G(k + 1), -gamma);
    // Steady learning u_k = k_f u_k - k_l (c_k [+ d]), c_k = u_k + zeta (x_k - r_k):
    // (1 - k_f + k_l) u_k + k_l zeta x_k - k_l zeta r_k = -k_l d (measured) or 0.
    // With the Q-filter k_f u_k becomes k_f sum_j q_j u_{k+j}, indices mod n in the steady state.
    const int ru = U(k);
    if (q == 0) {
      t.emplace_back(ru, U(k), 1.0 - g.kf + g.kl);
    } else {
      t.emplace_back(ru, U(k), 1.0 + g.kl);
      for (int j = -q; j <= q; ++j) t.emplace_back(ru, U(k + j), -g.kf * taps[static_cast<size_t>(j + q)]);
    }
    t.emplace_back(ru, X(k), g.kl * zeta);
    add_r(ru, k, -g.kl * zeta);
    rhs[ru] = spec.mode == ErrorSignal::kMeasured ? -g.kl * d : 0.0;
    // x_{k+1} = r_{k+1} + E (x_k - r_k - w_n u_{k+n}) - drift, with u_{k+n} = u_k.
    const int rx = X(k + 1);
    t.emplace_back(rx, X(k + 1), 1.0);
    add_r(rx, k + 1, -1.0);
    t.emplace_back(rx, X(k), -E);
    add_r(rx, k, E);
    t.emplace_back(rx, U(k), E * wn);
    rhs[rx] = -w.disturbance_drift(d);
  }
  Eigen::SparseMatrix<double> S(3 * n, 3 * n);
  S.setFromTriplets(t.begin(), t.end());  // duplicates (n = 1, 2 wrap-arounds) are summed
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(S);
  if (lu.info() != Eigen::Success) throw NumericalError("UMFPACK: periodic system is singular");
  const Eigen::VectorXd z = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !z.allFinite()) throw NumericalError("UMFPACK solve failed");
  FixedPoint out;
  out.state.resize(n + 1 + q);
  out.state[0] = z[X(0)];
  for (int m = 0; m < n; ++m) out.state[m + 1] = z[U(m)];
  for (int j = 0; j < q; ++j) out.state[n + 1 + j] = z[U(j - q)];  // the history u_{-w}..u_{-1}
  out.per_waypoint.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double r = alpha * z[U(k)] + w1 * (z[G(k + 1)] - g_tail * z[G(k)]);
    const double c = z[U(k)] + zeta * (z[X(k)] - r);
    out.per_waypoint[static_cast<size_t>(k)] = {c + d, c};
  }
  return out;
}

}  // namespace oilc

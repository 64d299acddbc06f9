#include "analysis/arnoldi.h"

#include <Spectra/GenEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "analysis/mismatch_model.h"
#include "model/errors.h"
#include "model/geometry.h"
#include "model/learner.h"

namespace oilc {

struct IterationOperator::Impl {
  int n = 1, a = 1, P = 0;   // waypoints, axes, plant states (0: the nominal DCM error model)
  int W = 0;                 // Q-filter half-width: the state ends with the history u_{-W}..u_{-1}
  std::vector<double> taps;  // q_{-W}..q_W (q_filter_weights)
  bool nominal = true;
  double alpha = 0, c = 0, gamma = 0, gamma_n2 = 0;  // w_0, w_m = c gamma^{m-1}, gamma^{n-2}
  double corr = 0;     // before[n-1] - w_{n-1}: the printed terminal's change of the last weight
  double after_n = 0;  // weight of the newest waypoint after learning (3.29)
  double E = 0, zeta = 0;
  double turn = 0;
  bool rotate_out = false;
  PlantBlock block;
  std::vector<double> kf;              // per step
  std::vector<Eigen::Matrix2d> RK, R;  // R_Delta K and R_Delta per step
  // Work space (the operator is applied by one solver at a time).
  mutable std::vector<double> U, Old, Y, Ynext;

  long dimension() const { return static_cast<long>(a) * ((nominal ? 1 : P) + n + W); }
  int head() const { return nominal ? 1 : P; }  // plant rows per axis before the offsets
  void apply(const double* in, double* out) const;

 private:
  // The steps of apply. One offset sequence u_{-W}..u_{2n-1}: the Q-filter's history (the offsets
  // used at the last W instants before the iteration), the list the vector brings in, the offsets
  // learned.
  double& u(int j, int i) const { return U[static_cast<size_t>((j + W) * a + i)]; }
  void load(const double* in) const;
  void old_sums() const;
  void error_at(int k, const double* r, double* e) const;
  void learn(int k, const double* e, double* u_new) const;
  void next_reference(int k, const double* u_new, double* New, double* r_next) const;
  void advance_plant(int k, const double* r, const double* r_next, const double* u_new) const;
  void store(double* out) const;
};

namespace {

template <typename Spec>
void fill_gains(IterationOperator::Impl& op, const Spec& s, int axes) {
  op.kf.resize(static_cast<size_t>(s.n));
  op.RK.resize(static_cast<size_t>(s.n));
  op.R.resize(static_cast<size_t>(s.n));
  for (int k = 0; k < s.n; ++k) {
    const StepGains g = step_gains(s, k);
    Eigen::Matrix2d K = Eigen::Matrix2d::Zero(), R = Eigen::Matrix2d::Identity();
    K.topLeftCorner(axes, axes) = g.K;
    R.topLeftCorner(axes, axes) = g.R;
    op.kf[static_cast<size_t>(k)] = g.kf;
    op.RK[static_cast<size_t>(k)] = R * K;
    op.R[static_cast<size_t>(k)] = R;
  }
}

}  // namespace

IterationOperator::IterationOperator(const IterationModel& m) : impl_(std::make_unique<Impl>()) {
  validate(m);
  Impl& op = *impl_;
  op.W = m.q_filter;
  op.taps = q_filter_weights(m.q_filter);
  op.a = m.needs_plane() ? 2 : 1;
  op.n = m.n;
  op.nominal = m.plant.is_nominal();
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  // gamma^n = e^{-T_iter / b}: the running sums scale by powers of gamma up to n.
  if (!(static_cast<double>(m.n) * std::log(w.gamma) > -575.0)) {
    throw InputError("t-iter",
                     "the matrix-free route needs T_iter / b < 575 (its geometric weights underflow)");
  }
  op.alpha = w.alpha;
  op.c = w.beta + w.gamma * w.alpha;
  op.gamma = w.gamma;
  op.gamma_n2 = m.n >= 2 ? std::pow(w.gamma, m.n - 2) : 0.0;
  op.E = w.E;
  op.zeta = w.zeta;
  const ReferenceWeights rw = reference_weights(w, m.n, m.terminal);
  op.corr = rw.before[static_cast<size_t>(m.n - 1)] - w.weight(m.n - 1);
  op.after_n = rw.after[static_cast<size_t>(m.n)];
  if (op.a == 2) {
    const PlanarLiftedSpec s = planar_spec(m);
    fill_gains(op, s, 2);
    op.turn = s.turn_angle;
    op.rotate_out = true;
  } else {
    fill_gains(op, lifted_spec(m), 1);
  }
  if (!op.nominal) {
    op.block = plant_block(m.plant, w, m.mode);
    op.P = op.block.size();
  }
  op.U.assign(static_cast<size_t>((2 * op.n + op.W) * op.a), 0.0);
  op.Old.assign(static_cast<size_t>(op.n * op.a), 0.0);
  op.Y.assign(static_cast<size_t>(std::max(op.P, 1) * op.a), 0.0);
  op.Ynext = op.Y;
}

IterationOperator::~IterationOperator() = default;
IterationOperator::IterationOperator(IterationOperator&&) noexcept = default;
IterationOperator& IterationOperator::operator=(IterationOperator&&) noexcept = default;

Eigen::Index IterationOperator::rows() const { return impl_->dimension(); }

void IterationOperator::perform_op(const double* x_in, double* y_out) const { impl_->apply(x_in, y_out); }

Eigen::VectorXd IterationOperator::apply(const Eigen::VectorXd& x) const {
  if (x.size() != rows()) throw InputError("vector", "needs " + std::to_string(rows()) + " entries");
  Eigen::VectorXd y(x.size());
  impl_->apply(x.data(), y.data());
  return y;
}

// The offsets the vector brings in: U_0..U_{n-1}, then the history U_{-W}..U_{-1}; the plant state.
void IterationOperator::Impl::load(const double* in) const {
  const int A = a, rows = head();
  for (int m = 0; m < n; ++m) {
    for (int i = 0; i < A; ++i) u(m, i) = in[A * (rows + m) + i];
  }
  for (int h = 0; h < W; ++h) {
    for (int i = 0; i < A; ++i) u(h - W, i) = in[A * (rows + n + h) + i];
  }
  for (int r = 0; r < rows * A; ++r) Y[static_cast<size_t>(r)] = in[r];
}

// Old_k = sum_{j=k+1}^{n-1} gamma^{j-k-1} U_j, backward (multiplying by gamma < 1: stable).
void IterationOperator::Impl::old_sums() const {
  const int A = a;
  for (int i = 0; i < A; ++i) {
    double s = 0.0;
    Old[static_cast<size_t>((n - 1) * A + i)] = 0.0;
    for (int k = n - 2; k >= 0; --k) {
      s = u(k + 1, i) + gamma * s;
      Old[static_cast<size_t>(k * A + i)] = s;
    }
  }
}

// The error the learner reads at waypoint k, from the reference r of waypoint k.
void IterationOperator::Impl::error_at(int k, const double* r, double* e) const {
  for (int i = 0; i < a; ++i) {
    if (nominal) {
      e[i] = u(k, i) + zeta * (Y[static_cast<size_t>(i)] - r[i]);  // (3.22)
    } else {
      double s = block.d_u * u(k, i) + block.d_r * r[i];
      for (int j = 0; j < P; ++j) {
        if (block.C(j) != 0.0) s += block.C(j) * Y[static_cast<size_t>(j * a + i)];
      }
      e[i] = s;
    }
  }
}

// (3.23) / (3.41): u_{k+n} = R (k_f u_k - K e); with the Q-filter k_f (Q u)_k =
// k_f sum_j q_j u_{k+j} (docs/lifted-model.md): u_{k+j} for k+j >= n already learned.
void IterationOperator::Impl::learn(int k, const double* e, double* u_new) const {
  const int A = a;
  const size_t ks = static_cast<size_t>(k);
  double qu[2];
  for (int l = 0; l < A; ++l) {
    if (W == 0) {
      qu[l] = u(k, l);
    } else {
      double s = 0.0;
      for (int j = -W; j <= W; ++j) s += taps[static_cast<size_t>(j + W)] * u(k + j, l);
      qu[l] = s;
    }
  }
  for (int i = 0; i < A; ++i) {
    double s = 0.0;
    for (int l = 0; l < A; ++l) s += kf[ks] * R[ks](i, l) * qu[l] - RK[ks](i, l) * e[l];
    u_new[i] = s;
  }
  for (int i = 0; i < A; ++i) u(k + n, i) = u_new[i];
}

// The learned DCM at k+1, the newest waypoint included. New_k = sum_{j=n}^{k+n-1} gamma^{j-k-1}
// U_j over the offsets learned so far, forward: New_{k+1} = New_k / gamma + gamma^{n-2} U_{k+n}.
// Every term's weight grows by 1/gamma per step, and so does the rounding already in the sum: its
// relative error stays bounded.
void IterationOperator::Impl::next_reference(int k, const double* u_new, double* New, double* r_next) const {
  for (int i = 0; i < a; ++i) {
    if (n == 1) {
      r_next[i] = alpha * u(k + 1, i);
      continue;
    }
    double G_next = 0.0;
    if (k + 1 <= n - 1) {
      New[i] = New[i] / gamma + gamma_n2 * u_new[i];
      G_next = Old[static_cast<size_t>((k + 1) * a + i)] + New[i];
    } else {  // k + 1 = n: G_n = sum_{j=n+1}^{2n-1} gamma^{j-n-1} U_j, summed once
      double s = 0.0;
      for (int j = 2 * n - 1; j >= n + 1; --j) s = u(j, i) + gamma * s;
      G_next = s;
    }
    r_next[i] = alpha * u(k + 1, i) + c * G_next + corr * u(k + n, i);
  }
}

// The plant over the interval from waypoint k to k+1.
void IterationOperator::Impl::advance_plant(int k, const double* r, const double* r_next,
                                            const double* u_new) const {
  const int A = a;
  if (nominal) {
    for (int i = 0; i < A; ++i) {
      const double r_after = r[i] - (n >= 2 ? corr * u(k + n - 1, i) : 0.0) + after_n * u_new[i];  // (3.29)
      Y[static_cast<size_t>(i)] = r_next[i] + E * (Y[static_cast<size_t>(i)] - r_after);           // (3.32)
    }
    return;
  }
  for (int j = 0; j < P; ++j) {
    for (int i = 0; i < A; ++i) {
      double s =
          block.Gamma(j, 0) * u(k, i) + block.Gamma(j, 1) * u(k + 1, i) + block.Gamma(j, 2) * r_next[i];
      for (int l = 0; l < P; ++l) {
        if (block.Phi(j, l) != 0.0) s += block.Phi(j, l) * Y[static_cast<size_t>(l * A + i)];
      }
      Ynext[static_cast<size_t>(j * A + i)] = s;
    }
  }
  std::swap(Y, Ynext);
}

// The plant state and the offsets learned; the next iteration's history (the offsets used at its
// last W instants, u_{n-W}..u_{n-1}); turned into the next iteration's frame.
void IterationOperator::Impl::store(double* out) const {
  const int A = a, rows = head();
  for (int row = 0; row < rows * A; ++row) out[row] = Y[static_cast<size_t>(row)];
  for (int m = 0; m < n; ++m) {
    for (int i = 0; i < A; ++i) out[A * (rows + m) + i] = u(n + m, i);
  }
  for (int h = 0; h < W; ++h) {
    for (int i = 0; i < A; ++i) out[A * (rows + n + h) + i] = u(n - W + h, i);
  }
  if (rotate_out) {  // every (x, y) pair by R^T
    const Eigen::Matrix2d Rt = rotation(turn).transpose();
    const long dim = dimension();
    for (long b = 0; b + 1 < dim; b += 2) {
      const Eigen::Vector2d v(out[b], out[b + 1]);
      const Eigen::Vector2d w = Rt * v;
      out[b] = w.x();
      out[b + 1] = w.y();
    }
  }
}

// One iteration of the lifted loop: the waypoints k = 0..n-1 in turn.
void IterationOperator::Impl::apply(const double* in, double* out) const {
  load(in);
  old_sums();
  double New[2] = {0.0, 0.0};
  double r[2], r_next[2], e[2], u_new[2];
  for (int i = 0; i < a; ++i)
    r[i] = alpha * u(0, i) + (n >= 2 ? c * Old[static_cast<size_t>(i)] + corr * u(n - 1, i) : 0.0);
  for (int k = 0; k < n; ++k) {
    error_at(k, r, e);
    learn(k, e, u_new);
    next_reference(k, u_new, New, r_next);
    advance_plant(k, r, r_next, u_new);
    for (int i = 0; i < a; ++i) r[i] = r_next[i];
  }
  store(out);
}

namespace {

// One implicitly restarted Arnoldi run from the start vector `v0`.
ArnoldiSpectrum arnoldi_run(IterationOperator& op, int nev, int ncv, const ArnoldiOptions& o,
                            const Eigen::VectorXd& v0) {
  const long dim = op.rows();
  ArnoldiSpectrum out;
  out.dimension = static_cast<int>(dim);
  out.requested = static_cast<int>(std::min<long>(nev, dim - 2));
  out.subspace = static_cast<int>(std::min<long>(std::max(ncv, 2 * out.requested + 1), dim));
  Spectra::GenEigsSolver<IterationOperator> eigs(op, out.requested, out.subspace);
  eigs.init(v0.data());
  eigs.compute(Spectra::SortRule::LargestMagn, o.max_restarts, o.tolerance);
  out.products = eigs.num_operations();
  out.restarts = eigs.num_iterations();
  if (eigs.info() != Spectra::CompInfo::Successful) {
    std::ostringstream os;
    os << "the Arnoldi iteration (Spectra) did not converge: " << out.requested
       << " eigenvalues of largest modulus of a " << dim << " x " << dim << " iteration matrix, subspace "
       << out.subspace << ", " << out.restarts << " restarts, tolerance " << o.tolerance
       << " (clustered moduli)";
    throw NumericalError(os.str());
  }
  const Eigen::VectorXcd values = eigs.eigenvalues();
  const Eigen::MatrixXcd vectors = eigs.eigenvectors();
  if (values.size() == 0 || !values.allFinite() || !vectors.allFinite()) {
    throw NumericalError("the Arnoldi iteration (Spectra) returned no finite eigenvalue");
  }
  out.eigenvalues.assign(values.data(), values.data() + values.size());
  sort_by_modulus(out.eigenvalues);
  out.spectral_radius = spectral_radius(out.eigenvalues);
  // The dominant Ritz pair's residual, recomputed with the operator (two real products).
  Eigen::Index top = 0;
  for (Eigen::Index i = 1; i < values.size(); ++i) {
    if (std::abs(values[i]) > std::abs(values[top])) top = i;
  }
  const Eigen::VectorXcd v = vectors.col(top);
  const Eigen::VectorXd re = op.apply(v.real()), im = op.apply(v.imag());
  out.products += 2;
  const Eigen::VectorXcd Av = re.cast<Complex>() + Complex(0.0, 1.0) * im.cast<Complex>();
  const double vn = v.norm();
  const double residual = (Av - values[top] * v).norm() / vn;
  const double scale = std::max(1.0, Av.norm() / vn);
  out.rho_uncertainty = residual + static_cast<double>(dim) * std::numeric_limits<double>::epsilon() * scale;
  if (!std::isfinite(out.rho_uncertainty)) throw NumericalError("the Arnoldi residual is not finite");
  return out;
}

}  // namespace

ArnoldiSpectrum arnoldi_spectrum(const IterationModel& m, const ArnoldiOptions& o) {
  require_int_in_range("arnoldi eigenvalues", o.eigenvalues, 1, 1000);
  require_int_in_range("arnoldi subspace", o.subspace, 3, 100000);
  require_int_in_range("arnoldi restarts", o.max_restarts, 1, 1000000);
  require_in_range("arnoldi tolerance", o.tolerance, 1e-15, 1e-4);
  IterationOperator op(m);
  const long dim = op.rows();
  if (dim < 8)
    throw InputError("waypoints",
                     "the matrix-free route needs a dimension of at least 8 (use the dense route)");
  // Arnoldi finds eigenvalues of largest modulus, but nothing certifies that none larger was
  // missed: with moduli clustered to 1e-5 (a lag, a filter) a run can converge to a Ritz value
  // of small residual below the true rho. Two runs from different start vectors with different
  // subspaces must agree within their residual bounds, or the answer is refused.
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  Eigen::VectorXd v1(dim), v2(dim);
  for (long i = 0; i < dim; ++i) v1[i] = uniform(rng);
  for (long i = 0; i < dim; ++i) v2[i] = uniform(rng);
  ArnoldiSpectrum a = arnoldi_run(op, o.eigenvalues, o.subspace, o, v1);
  const ArnoldiSpectrum b = arnoldi_run(op, o.eigenvalues + 2, o.subspace + o.subspace / 2, o, v2);
  const double gap = std::abs(a.spectral_radius - b.spectral_radius);
  if (!(gap <= a.rho_uncertainty + b.rho_uncertainty +
                   4.0 * std::numeric_limits<double>::epsilon() * a.spectral_radius)) {
    std::ostringstream os;
    os.precision(17);
    os << "two Arnoldi runs (Spectra) disagree on the spectral radius of a " << dim << " x " << dim
       << " iteration matrix: " << a.spectral_radius << " +- " << a.rho_uncertainty << " and "
       << b.spectral_radius << " +- " << b.rho_uncertainty << " (clustered moduli)";
    throw NumericalError(os.str());
  }
  const bool second = b.spectral_radius > a.spectral_radius;
  ArnoldiSpectrum out = second ? b : a;
  out.rho_uncertainty = std::max({a.rho_uncertainty, b.rho_uncertainty, gap});
  out.products = a.products + b.products;
  out.restarts = a.restarts + b.restarts;
  return out;
}

}  // namespace oilc

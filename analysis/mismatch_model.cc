#include "analysis/mismatch_model.h"

#include <Eigen/LU>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "model/defaults.h"
#include "model/errors.h"
#include "model/trajectory.h"

namespace oilc {

namespace {

// Indices of the plant states; -1 where a state is absent.
struct Layout {
  int p = 0, q = 1, z = -1, delay = -1, vf = -1, dprev = -1, rf = -1, em = -1, ec = -1;
  int size = 2;
  std::vector<std::string> names{"com", "com_velocity"};

  int add(const std::string& name) {
    names.push_back(name);
    return size++;
  }
};

Layout layout(const PlantMismatch& pl, bool sampled) {
  Layout L;
  if (pl.actuation_lag > 0.0) L.z = L.add("lagged_force");
  if (sampled && pl.delay_samples > 0) {
    L.delay = L.size;
    for (int i = 0; i < pl.delay_samples; ++i) L.add("delayed_force_" + std::to_string(i + 1));
  }
  if (pl.measurement == MeasurementKind::kDcmModel) {
    L.vf = L.add("filtered_velocity");
    if (sampled) L.dprev = L.add("previous_dcm");
    L.rf = L.add("filtered_dcm_rate");
  }
  if (sampled) {  // the sample before the waypoint instant, which the learner reads
    L.em = L.add("measured_sample");
    L.ec = L.add("commanded_sample");
  }
  return L;
}

// Continuous time: d/dt (Y, v_r, s, xi_r) = F (Y, v_r, s, xi_r), with the reference generator
// v_r' = s, s' = 0, xi_r' = (xi_r - v_r) / b started at (u_k, (u_{k+1} - u_k)/T, r*_k).
PlantBlock continuous_block(const PlantMismatch& pl, const WaypointInterval& w, ErrorSignal mode) {
  const Layout L = layout(pl, false);
  // Z = (Y, v_r, s, xi_r, d): the plant, the reference generator v_r' = s, s' = 0,
  // xi_r' = (xi_r - v_r) / b started at (u_k, (u_{k+1} - u_k)/T, r*_k), and the constant VRP
  // disturbance d, which an external force F = -d m / b^2 adds to the CoM acceleration.
  const int P = L.size, vr = P, s = P + 1, xr = P + 2, dd = P + 3;
  const double b = w.b, zeta = w.zeta;
  const double h = height_scale(pl, b, defaults::kGravity), mass = 1.0 + pl.mass_error;
  const double wc = 2.0 * M_PI * pl.lowpass_cutoff;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(P + 4, P + 4);
  // f = x - v_c, v_c = v_r + zeta (x + b x_dot - xi_r)  (3.3), (2.5)
  Eigen::RowVectorXd f = Eigen::RowVectorXd::Zero(P + 4);
  f(L.p) = 1.0 - zeta;
  f(L.q) = -zeta * b;
  f(vr) = -1.0;
  f(xr) = zeta;
  Eigen::RowVectorXd contact = h * f;
  if (L.z >= 0) {
    F.row(L.z) = (h * f) / pl.actuation_lag;
    F(L.z, L.z) -= 1.0 / pl.actuation_lag;
    contact.setZero();
    contact(L.z) = 1.0;
  }
  F(L.p, L.q) = 1.0;
  F.row(L.q) = contact / (b * b * mass);
  F(L.q, dd) = -1.0 / (b * b * mass);
  if (L.vf >= 0) {
    F(L.vf, L.q) = wc;
    F(L.vf, L.vf) = -wc;
    // d/dt (x + b v_f) = x_dot + b wc (x_dot - v_f), filtered once more.
    F(L.rf, L.q) = wc * (1.0 + b * wc);
    F(L.rf, L.vf) = -wc * b * wc;
    F(L.rf, L.rf) = -wc;
  }
  F(vr, s) = 1.0;
  F(xr, xr) = 1.0 / b;
  F(xr, vr) = -1.0 / b;
  const Eigen::MatrixXd G = (F * w.T).exp();

  Eigen::MatrixXd start = Eigen::MatrixXd::Zero(3, 3);  // (v_r, s, xi_r) from (u_k, u_{k+1}, r_{k+1})
  start.row(0) << 1.0, 0.0, 0.0;
  start.row(1) << -1.0 / w.T, 1.0 / w.T, 0.0;
  start.row(2) << w.alpha, w.beta, w.gamma;  // (2.8) at t = 0
  PlantBlock out;
  out.states = L.names;
  out.Phi = G.topLeftCorner(P, P);
  out.Gamma = G.block(0, P, P, 3) * start;
  out.Gamma_d = G.block(0, dd, P, 1);

  // The VRPs at the waypoint instant (left limit: v_r = u_k, xi_r = r_k before the update).
  PlantOutput& c = out.commanded;  // v_c = u_k + zeta (x + b x_dot - r_k)  (3.22)
  c.C = Eigen::RowVectorXd::Zero(P);
  c.C(L.p) = zeta;
  c.C(L.q) = zeta * b;
  c.d_u = 1.0;
  c.d_r = -zeta;
  PlantOutput& m = out.measured;
  m.C = Eigen::RowVectorXd::Zero(P);
  switch (pl.measurement) {
    case MeasurementKind::kIdeal:          // x - b^2 x_dd: the VRP of the total force
    case MeasurementKind::kForceSensor: {  // (2.16): x - b^2 F_contact / m_model, blind to pushes
      const double scale = pl.measurement == MeasurementKind::kForceSensor ? 1.0 : 1.0 / mass;
      if (L.z >= 0) {
        m.C(L.p) = 1.0;
        m.C(L.z) = -scale;
      } else {  // x - scale h (x - v_c)
        m.C = scale * h * c.C;
        m.d_u = scale * h * c.d_u;
        m.d_r = scale * h * c.d_r;
        m.C(L.p) += 1.0 - scale * h;
      }
      // The push is part of the total force (d (m_model / m_true)), not of the contact force.
      m.d_d = pl.measurement == MeasurementKind::kIdeal ? 1.0 / mass : 0.0;
      break;
    }
    case MeasurementKind::kDcmModel:  // (2.17): (x + b v_f) - b (filtered DCM rate)
      m.C(L.p) = 1.0;
      m.C(L.vf) = b;
      m.C(L.rf) = -b;
      break;
  }
  const PlantOutput& learner = mode == ErrorSignal::kMeasured ? m : c;
  out.C = learner.C;
  out.d_u = learner.d_u;
  out.d_r = learner.d_r;
  out.d_d = learner.d_d;
  return out;
}

// Sampled: the simulator's control loop, one sample at a time, on the columns of Y.
void sample_columns(const PlantMismatch& pl, const Layout& L, const WaypointInterval& w, Eigen::MatrixXd& Y,
                    const Eigen::RowVectorXd& v_r, const Eigen::RowVectorXd& xi_r,
                    const Eigen::RowVectorXd& d, const Eigen::RowVectorXd* noise_x = nullptr,
                    const Eigen::RowVectorXd* noise_v = nullptr) {
  const double b = w.b, zeta = w.zeta, dt = pl.sample_time;
  const double h = height_scale(pl, b, defaults::kGravity), mass = 1.0 + pl.mass_error;
  const Eigen::RowVectorXd x = Y.row(L.p), v = Y.row(L.q);
  const Eigen::RowVectorXd v_c = v_r + zeta * (x + b * v - xi_r);  // (3.3)
  const Eigen::RowVectorXd target = h * (x - v_c);                 // (2.5), height error
  Eigen::RowVectorXd realised = target;
  if (L.z >= 0) {
    Y.row(L.z) += (target - Y.row(L.z)) * (1.0 - std::exp(-dt / pl.actuation_lag));
    realised = Y.row(L.z);
  }
  if (L.delay >= 0) {  // the contacts realise the force of K samples ago
    const int K = pl.delay_samples;
    const Eigen::RowVectorXd oldest = Y.row(L.delay + K - 1);
    for (int i = K - 1; i > 0; --i) Y.row(L.delay + i) = Y.row(L.delay + i - 1);
    Y.row(L.delay) = realised;
    realised = oldest;
  }
  // An external force F = -d m_model / b^2 acts on the true mass beside the contacts.
  const Eigen::RowVectorXd a = (realised - d) / (b * b * mass);
  Eigen::RowVectorXd v_m;
  switch (pl.measurement) {
    case MeasurementKind::kIdeal:
      v_m = x - (realised - d) / mass;
      break;
    case MeasurementKind::kForceSensor:
      v_m = x - realised;
      break;
    case MeasurementKind::kDcmModel: {
      const double g = 1.0 - std::exp(-2.0 * M_PI * pl.lowpass_cutoff * dt);
      // The sensor's noise on the CoM position and velocity enters before the filters.
      Y.row(L.vf) += g * ((noise_v ? Eigen::RowVectorXd(v + *noise_v) : v) - Y.row(L.vf));
      const Eigen::RowVectorXd xi_m = (noise_x ? Eigen::RowVectorXd(x + *noise_x) : x) + b * Y.row(L.vf);
      Y.row(L.rf) += g * ((xi_m - Y.row(L.dprev)) / dt - Y.row(L.rf));
      Y.row(L.dprev) = xi_m;
      v_m = xi_m - b * Y.row(L.rf);
      break;
    }
  }
  Y.row(L.em) = v_m;
  Y.row(L.ec) = v_c;
  Y.row(L.p) += v * dt + 0.5 * dt * dt * a;
  Y.row(L.q) += dt * a;
}

PlantBlock sampled_block(const PlantMismatch& pl, const WaypointInterval& w, ErrorSignal mode) {
  const Layout L = layout(pl, true);
  const int P = L.size;
  const long ticks = require_whole_multiple("sample-time", w.T, pl.sample_time,
                                            "the waypoint duration must be a whole multiple of it");
  // Columns: the P plant states, then u_k, u_{k+1}, r_{k+1} and d.
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(P, P + 4);
  Y.leftCols(P).setIdentity();
  Eigen::RowVectorXd v_r(P + 4), xi_r(P + 4), d = Eigen::RowVectorXd::Zero(P + 4);
  d(P + 3) = 1.0;
  for (long q = 0; q < ticks; ++q) {
    const double t = pl.sample_time * static_cast<double>(q);
    const double f = vrp_weight(PolynomialOrder::kLinear, t, w.T);
    const DcmCoefficients c = dcm_coefficients(PolynomialOrder::kLinear, t, w.T, w.b);  // (2.8)
    v_r.setZero();
    xi_r.setZero();
    v_r(P) = 1.0 - f;
    v_r(P + 1) = f;
    xi_r(P) = c.alpha;
    xi_r(P + 1) = c.beta;
    xi_r(P + 2) = c.gamma;
    sample_columns(pl, L, w, Y, v_r, xi_r, d);
  }
  PlantBlock out;
  out.states = L.names;
  out.Phi = Y.leftCols(P);
  out.Gamma = Y.middleCols(P, 3);
  out.Gamma_d = Y.col(P + 3);
  // The learner learns from the sample before the waypoint instant.
  out.measured.C = Eigen::RowVectorXd::Unit(P, L.em);
  out.commanded.C = Eigen::RowVectorXd::Unit(P, L.ec);
  out.C = mode == ErrorSignal::kMeasured ? out.measured.C : out.commanded.C;
  return out;
}

}  // namespace

PlantBlock plant_block(const PlantMismatch& plant, const WaypointInterval& w, ErrorSignal mode) {
  validate(plant, w.T);
  return plant.sample_time > 0.0 ? sampled_block(plant, w, mode) : continuous_block(plant, w, mode);
}

void sampled_plant_sample(const PlantMismatch& plant, const WaypointInterval& w, Eigen::MatrixXd& Y,
                          const Eigen::RowVectorXd& v_r, const Eigen::RowVectorXd& xi_r,
                          const Eigen::RowVectorXd& d) {
  validate(plant, w.T);
  if (!(plant.sample_time > 0.0)) throw InputError("sample-time", "needs a sampled plant (> 0 s)");
  const Layout L = layout(plant, true);
  if (Y.rows() != L.size || v_r.size() != Y.cols() || xi_r.size() != Y.cols() || d.size() != Y.cols()) {
    throw InputError("plant state", "needs " + std::to_string(L.size) + " rows and matching references");
  }
  sample_columns(plant, L, w, Y, v_r, xi_r, d);
}

Eigen::MatrixXd sensor_noise_response(const PlantMismatch& plant, const WaypointInterval& w) {
  validate(plant, w.T);
  if (!(plant.sample_time > 0.0) || plant.measurement != MeasurementKind::kDcmModel) {
    throw InputError("noise-position",
                     "the sensor noise before the filters needs the dcm-model measurement "
                     "(--measurement dcm-model) and a sampled plant (--sample-time > 0)");
  }
  const Layout L = layout(plant, true);
  const long ticks = require_whole_multiple("sample-time", w.T, plant.sample_time,
                                            "the waypoint duration must be a whole multiple of it");
  const Eigen::Index cols = 2 * ticks;
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(L.size, cols);
  const Eigen::RowVectorXd zero = Eigen::RowVectorXd::Zero(cols);
  for (long q = 0; q < ticks; ++q) {
    Eigen::RowVectorXd nx = zero, nv = zero;
    nx(2 * q) = 1.0;
    nv(2 * q + 1) = 1.0;
    sample_columns(plant, L, w, Y, zero, zero, zero, &nx, &nv);
  }
  return Y;
}

long mismatch_dimension(const PlantMismatch& plant, const WaypointInterval& w, int n, int axes,
                        int q_filter) {
  validate(plant, w.T);
  validate_q_filter(q_filter, n);
  return static_cast<long>(axes) * (layout(plant, plant.sample_time > 0.0).size + n + q_filter);
}

MismatchPropagator::MismatchPropagator(int n, int axes, const PlantBlock& plant, const ReferenceWeights& rw,
                                       const Eigen::VectorXd& disturbance, int q_filter)
    : n_(n),
      a_(axes),
      P_(plant.size()),
      q_(q_filter),
      ring_(n + q_filter),
      taps_(q_filter_weights(q_filter)),
      plant_(plant),
      rw_(rw),
      d_(disturbance) {
  if (d_.size() != 0 && d_.size() != a_) throw InputError("disturbance", "needs one entry per axis");
  validate_q_filter(q_, n_);
  const int dim = a_ * (P_ + n_ + q_);
  S_ = RowMatrix::Zero(dim, dim + (d_.size() ? 1 : 0));        // the last column starts at zero
  for (int l = 0; l < dim; ++l) S_(physical_row(l), l) = 1.0;  // the identity, for q = 0
}

Eigen::Index MismatchPropagator::physical_row(Eigen::Index l) const {
  const Eigen::Index plant_rows = static_cast<Eigen::Index>(a_) * P_;
  if (l < plant_rows) return l;
  const int blk = static_cast<int>((l - plant_rows) / a_), i = static_cast<int>((l - plant_rows) % a_);
  const int m = blk < n_ ? blk : blk - n_ - q_;  // u_0..u_{n-1}, then u_{-w}..u_{-1}
  return u_row(m) + i;
}

void MismatchPropagator::step(const StepGains& g) {
  const Eigen::Index cols = S_.cols();
  RowMatrix r = RowMatrix::Zero(a_, cols), r_next = r;
  for (int m = 0; m < n_; ++m) {
    const auto u = S_.middleRows(u_row(m), a_);
    r.noalias() += rw_.before[m] * u;
    if (m >= 1) r_next.noalias() += rw_.before[m - 1] * u;
  }
  const RowMatrix u0 = S_.middleRows(u_row(0), a_);
  RowMatrix e = plant_.d_u * u0 + plant_.d_r * r;
  for (int j = 0; j < P_; ++j) {
    if (plant_.C(j) != 0.0) e.noalias() += plant_.C(j) * S_.middleRows(a_ * j, a_);
  }
  if (d_.size()) e.col(cols - 1) += plant_.d_d * d_;  // the affine column
  RowMatrix u_new;
  if (q_ == 0) {
    u_new = g.R * (g.kf * u0 - g.K * e);  // (3.23) / (3.41)
  } else {
    RowMatrix qu = RowMatrix::Zero(a_, cols);  // (Q u)_k, docs/lifted-model.md
    for (int j = -q_; j <= q_; ++j)
      qu.noalias() += taps_[static_cast<size_t>(j + q_)] * S_.middleRows(u_row(j), a_);
    u_new = g.R * (g.kf * qu - g.K * e);
  }
  r_next.noalias() += rw_.before[n_ - 1] * u_new;  // r_{k+1}, the newest waypoint included
  const RowMatrix u1 = n_ >= 2 ? RowMatrix(S_.middleRows(u_row(1), a_)) : u_new;
  RowMatrix Y_next = RowMatrix::Zero(a_ * P_, cols);
  for (int j = 0; j < P_; ++j) {
    auto out = Y_next.middleRows(a_ * j, a_);
    for (int i = 0; i < P_; ++i) {
      if (plant_.Phi(j, i) != 0.0) out.noalias() += plant_.Phi(j, i) * S_.middleRows(a_ * i, a_);
    }
    out.noalias() += plant_.Gamma(j, 0) * u0 + plant_.Gamma(j, 1) * u1 + plant_.Gamma(j, 2) * r_next;
    if (d_.size()) out.col(cols - 1) += plant_.Gamma_d(j) * d_;
  }
  S_.middleRows(u_row(-q_), a_) = u_new;  // the oldest slot (u_{k-w}; u_k unfiltered) takes the newest
  offset_ = (offset_ + 1) % ring_;
  S_.topRows(a_ * P_) = Y_next;
}

Eigen::MatrixXd MismatchPropagator::states() const {
  Eigen::MatrixXd out(S_.rows(), S_.cols());
  for (Eigen::Index l = 0; l < S_.rows(); ++l) out.row(l) = S_.row(physical_row(l));
  return out;
}

Eigen::MatrixXd mismatch_step_map(const LiftedSpec& s, const PlantMismatch& plant, int waypoint) {
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  require_dense_route_fits(mismatch_dimension(plant, w, s.n, 1, s.q_filter));
  MismatchPropagator prop(s.n, 1, plant_block(plant, w, s.mode), reference_weights(w, s.n, s.terminal),
                          Eigen::VectorXd(), s.q_filter);
  prop.step(step_gains(s, waypoint));
  return prop.states();
}

Eigen::MatrixXd mismatch_iteration_matrix(const LiftedSpec& s, const PlantMismatch& plant) {
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  require_dense_route_fits(mismatch_dimension(plant, w, s.n, 1, s.q_filter));
  MismatchPropagator prop(s.n, 1, plant_block(plant, w, s.mode), reference_weights(w, s.n, s.terminal),
                          Eigen::VectorXd(), s.q_filter);
  for (int k = 0; k < s.n; ++k) prop.step(step_gains(s, k));
  return prop.states();
}

AffineIterationMap mismatch_affine_iteration_map(const LiftedSpec& s, const PlantMismatch& plant, double d) {
  require_finite("disturbance", d);
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  const long dim = mismatch_dimension(plant, w, s.n, 1, s.q_filter);
  require_dense_route_fits(dim);
  MismatchPropagator prop(s.n, 1, plant_block(plant, w, s.mode), reference_weights(w, s.n, s.terminal),
                          Eigen::VectorXd::Constant(1, d), s.q_filter);
  for (int k = 0; k < s.n; ++k) prop.step(step_gains(s, k));
  const Eigen::MatrixXd S = prop.states();
  return {S.leftCols(dim), S.col(dim)};
}

MismatchFixedPoint mismatch_fixed_point(const LiftedSpec& s, const PlantMismatch& plant, double d) {
  const AffineIterationMap m = mismatch_affine_iteration_map(s, plant, d);
  const Eigen::Index dim = m.A.rows();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(dim, dim) - m.A);
  if (!lu.isInvertible()) throw NumericalError("I - A is singular: no unique fixed point");
  MismatchFixedPoint out;
  out.state = lu.solve(m.c);
  if (!out.state.allFinite()) throw NumericalError("mismatched fixed point is not finite");
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  const PlantBlock b = plant_block(plant, w, s.mode);
  const ReferenceWeights rw = reference_weights(w, s.n, s.terminal);
  const int P = b.size();
  double r = 0.0;  // the learned DCM at the first waypoint, before its update
  for (int k = 0; k < s.n; ++k) r += rw.before[static_cast<size_t>(k)] * out.state[P + k];
  auto read = [&](const PlantOutput& o) {
    return o.C.dot(out.state.head(P)) + o.d_u * out.state[P] + o.d_r * r + o.d_d * d;
  };
  out.measured = read(b.measured);
  out.commanded = read(b.commanded);
  return out;
}

Eigen::MatrixXd mismatch_planar_iteration_matrix(const PlanarLiftedSpec& s, const PlantMismatch& plant) {
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  require_dense_route_fits(mismatch_dimension(plant, w, s.n, 2, s.q_filter));
  MismatchPropagator prop(s.n, 2, plant_block(plant, w, s.mode), reference_weights(w, s.n, s.terminal),
                          Eigen::VectorXd(), s.q_filter);
  for (int k = 0; k < s.n; ++k) prop.step(step_gains(s, k));
  return in_next_iteration_frame(prop.states(), s.turn_angle);
}

}  // namespace oilc

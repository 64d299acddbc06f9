#include "analysis/noise.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <map>
#include <utility>

#include "analysis/mismatch_model.h"
#include "model/choice_names.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/option_table.h"

namespace oilc {
namespace {

// One waypoint step of the lateral loop: s' = M s + b eta + f d. M is a shift register with
// dense rows for the P plant states and for the newly learned offset (the last row); `shift`
// says whether the rows in between are the unit shift (they are for every builder today; the
// dense product is the fallback).
struct Step {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;   // response to a unit offset of the learner's error signal
  Eigen::VectorXd f;   // response to the constant VRP disturbance d
  Eigen::VectorXd g;   // response to a unit VRP disturbance over this interval only
  Eigen::VectorXd g0;  // the same without the learner reading it at the waypoint instant
  Eigen::VectorXd gr;  // g - g0: the reading alone (the feed-through d_d of the instant's error)
  bool shift = false;
};

// A disturbance held over some waypoint intervals, one state of the extended step map: a fresh
// sample (std `std`) at the intervals flagged `start`, acting as a VRP disturbance `scale` times
// its value over the intervals flagged `act`, and read by the learner through the feed-through
// d_d at the instant after each of them (the left limit there includes it).
struct Held {
  double std = 0.0, scale = 1.0;
  std::vector<bool> act, start;
};

// The lifted lateral loop, extended by the held disturbances' states (the touchdown pulse, the
// random CoP offset c) as its last rows: s = (Y, u, [history], [pulse], [c]).
class LateralLoop {
 public:
  LateralLoop(const IterationModel& m, double d, double impulse_vrp_std, double cop_std,
              const Eigen::MatrixXd& sensor_factor)
      : cop_std_(cop_std) {
    if (m.turn_angle != 0.0) {
      throw InputError("turn-angle",
                       "the noise analysis is per axis; turning couples the axes "
                       "(use --turn-angle 0)");
    }
    spec_ = lifted_spec(m);
    n_ = spec_.n;
    const WaypointInterval w = waypoint_interval(spec_.T, spec_.b, spec_.kxi);
    validate(m.plant, w.T);
    if (cop_std_ > 0.0 && (m.plant.actuation_lag > 0.0 || m.plant.delay_samples > 0 ||
                           m.plant.measurement == MeasurementKind::kForceSensor)) {
      throw InputError("cop-offset-std",
                       "the random CoP offset is modelled as a VRP disturbance, which needs a plant "
                       "without actuation lag and delay and a measurement other than force-sensor");
    }
    // A CoP shift o moves the realised force as a VRP disturbance h o would (the height error's
    // force scale h; docs/noise.md).
    cop_scale_ = height_scale(m.plant, m.b, defaults::kGravity);
    block_ = plant_block(m.plant, w, spec_.mode);
    rw_ = reference_weights(w, n_, spec_.terminal);
    P_ = block_.size();
    q_ = spec_.q_filter;
    dim_ = P_ + n_ + q_;  // the Q-filter's history rows last (docs/lifted-model.md)
    ss_ = single_support_pattern(m.n, m.t_iter, m.ds_share);
    Held pulse, cop;
    for (int k = 0; k < n_; ++k) {
      // A touchdown: the first waypoint of a DS phase (the plant's impulse starts there, a pulse
      // over that one interval).
      const bool touchdown = !ss(k) && ss(k + n_ - 1);
      pulse.act.push_back(touchdown);
      pulse.start.push_back(touchdown);
      cop.act.push_back(ss(k));
      cop.start.push_back(ss(k) && !ss(k - 1));
    }
    pulse.std = impulse_vrp_std;
    cop.std = cop_std_;
    cop.scale = cop_scale_;
    if (pulse.std > 0.0) held_.push_back(pulse);
    if (cop.std > 0.0) held_.push_back(cop);
    full_ = dim_ + static_cast<int>(held_.size());
    require_dense_route_fits(full_);
    if (sensor_factor.size() > 0) {
      if (sensor_factor.rows() != P_)
        throw InputError("noise-position", "the sensor noise needs the plant states");
      sensor_factor_ = sensor_factor;
      sensor_cov_ = sensor_factor * sensor_factor.transpose();
    }
    PlantBlock noise_block = block_;  // the affine column of a unit error-signal offset
    noise_block.Gamma_d.setZero();
    noise_block.d_d = 1.0;
    PlantBlock unread_block = block_;  // a unit disturbance the learner does not read at the instant
    unread_block.d_d = 0.0;
    std::map<std::pair<double, double>, int> seen;
    for (int k = 0; k < n_; ++k) {
      const StepGains g = step_gains(spec_, k);
      const auto key = std::make_pair(g.kf, g.K(0, 0));
      auto it = seen.find(key);
      if (it == seen.end()) {
        Step s;
        MismatchPropagator with_d(n_, 1, block_, rw_, Eigen::VectorXd::Constant(1, d), q_);
        with_d.step(g);
        const Eigen::MatrixXd S = with_d.states();
        s.M = S.leftCols(dim_);
        s.f = S.col(dim_);
        MismatchPropagator with_noise(n_, 1, noise_block, rw_, Eigen::VectorXd::Constant(1, 1.0), q_);
        with_noise.step(g);
        s.b = with_noise.states().col(dim_);
        MismatchPropagator with_unit(n_, 1, block_, rw_, Eigen::VectorXd::Constant(1, 1.0), q_);
        with_unit.step(g);
        s.g = with_unit.states().col(dim_);
        MismatchPropagator unread(n_, 1, unread_block, rw_, Eigen::VectorXd::Constant(1, 1.0), q_);
        unread.step(g);
        s.g0 = unread.states().col(dim_);
        s.gr = s.g - s.g0;
        s.shift = is_shift(s.M);
        it = seen.emplace(key, static_cast<int>(steps_.size())).first;
        steps_.push_back(std::move(s));
      }
      step_of_.push_back(it->second);
    }
    // Linear functionals of s_k: v_c - v_d and v_m - v_d at the waypoint instant (before the
    // update there), and u_k; the constant parts d_d d go with the mean.
    h_c_ = functional(block_.commanded);
    h_m_ = functional(block_.measured);
    c_c_ = block_.commanded.d_d * d;
    c_m_ = block_.measured.d_d * d;
  }

  int n() const { return n_; }
  /// Rows of the state: the lifted state and, with the random CoP offset, its state c last.
  int dim() const { return full_; }
  int P() const { return P_; }
  const Step& step(int k) const { return steps_[static_cast<size_t>(step_of_[static_cast<size_t>(k % n_)])]; }
  bool ss(int k) const { return ss_[static_cast<size_t>(((k % n_) + n_) % n_)]; }

  /// The held disturbances; held i is state dim_ + i.
  int held() const { return static_cast<int>(held_.size()); }
  /// Whether held i is drawn anew at step k, and its std.
  bool starts(int i, int k) const { return flag(held_[static_cast<size_t>(i)].start, k); }
  double held_std(int i) const { return held_[static_cast<size_t>(i)].std; }
  /// The sensor noise's factor L (P x r, L L^T its covariance over one interval), or empty.
  const Eigen::MatrixXd& sensor_factor() const { return sensor_factor_; }

  /// P += Q_k, the covariance step k adds.
  void add_input(int k, double s2, Eigen::MatrixXd& Pm) const {
    const Step& s = step(k);
    auto base = Pm.topLeftCorner(dim_, dim_);
    base.noalias() += s2 * s.b * s.b.transpose();
    if (sensor_cov_.size() > 0) Pm.topLeftCorner(P_, P_) += sensor_cov_;
  }
  /// Where a held disturbance is drawn anew its state is a fresh sample: variance std^2,
  /// uncorrelated with the rest.
  void resample(int k, Eigen::MatrixXd& Pm) const {
    for (int i = 0; i < held(); ++i) {
      if (!starts(i, k)) continue;
      Pm.row(dim_ + i).setZero();
      Pm.col(dim_ + i).setZero();
      Pm(dim_ + i, dim_ + i) = held_std(i) * held_std(i);
    }
  }

  /// M_k Z, using the shift structure when it holds.
  Eigen::MatrixXd apply(int k, const Eigen::MatrixXd& Z) const {
    const Step& s = step(k);
    Eigen::MatrixXd out(full_, Z.cols());
    if (!s.shift) {
      out.topRows(dim_).noalias() = s.M * Z.topRows(dim_);
    } else {
      out.topRows(P_).noalias() = s.M.topRows(P_) * Z.topRows(dim_);
      if (n_ >= 2) out.middleRows(P_, n_ - 1) = Z.middleRows(P_ + 1, n_ - 1);
      out.row(dim_ - 1).noalias() = s.M.row(dim_ - 1) * Z.topRows(dim_);
    }
    for (int i = 0; i < held(); ++i) {
      // It acts over its intervals; the learner reads it at the instant after one.
      const Held& h = held_[static_cast<size_t>(i)];
      if (flag(h.act, k)) out.topRows(dim_).noalias() += (h.scale * s.g0) * Z.row(dim_ + i);
      if (flag(h.act, k - 1)) out.topRows(dim_).noalias() += (h.scale * s.gr) * Z.row(dim_ + i);
      out.row(dim_ + i) = Z.row(dim_ + i);  // held: c_{k+1} = c_k
    }
    return out;
  }
  /// M_k P M_k^T for symmetric P.
  Eigen::MatrixXd congruence(int k, const Eigen::MatrixXd& Pm) const {
    const Eigen::MatrixXd T = apply(k, Pm);
    Eigen::MatrixXd out = apply(k, T.transpose());
    return 0.5 * (out + out.transpose());
  }

  /// v_c - v_d and v_m - v_d at the instant of waypoint k: a held disturbance acting over the
  /// interval before it is part of its left limit through the feed-through d_d.
  Eigen::RowVectorXd h_c(int k) const { return with_cop(h_c_, block_.commanded.d_d, k); }
  Eigen::RowVectorXd h_m(int k) const { return with_cop(h_m_, block_.measured.d_d, k); }
  double c_c() const { return c_c_; }
  double c_m() const { return c_m_; }

 private:
  bool is_shift(const Eigen::MatrixXd& M) const {
    if (q_ > 0) return false;  // the history rows break the pattern: the dense product
    for (int i = 0; i + 1 < n_; ++i) {
      for (int j = 0; j < dim_; ++j) {
        if (M(P_ + i, j) != (j == P_ + i + 1 ? 1.0 : 0.0)) return false;
      }
    }
    return true;
  }
  Eigen::RowVectorXd functional(const PlantOutput& o) const {
    Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(full_);
    h.head(P_) = o.C;
    h(P_) += o.d_u;
    for (int m = 0; m < n_; ++m) h(P_ + m) += o.d_r * rw_.before[static_cast<size_t>(m)];
    return h;
  }
  Eigen::RowVectorXd with_cop(Eigen::RowVectorXd h, double d_d, int k) const {
    for (int i = 0; i < held(); ++i) {
      const Held& x = held_[static_cast<size_t>(i)];
      if (flag(x.act, k - 1)) h(dim_ + i) = d_d * x.scale;
    }
    return h;
  }
  bool flag(const std::vector<bool>& f, int k) const { return f[static_cast<size_t>(((k % n_) + n_) % n_)]; }

  LiftedSpec spec_;
  PlantBlock block_;
  ReferenceWeights rw_;
  int n_ = 0, P_ = 0, q_ = 0, dim_ = 0, full_ = 0;
  std::vector<Step> steps_;
  std::vector<int> step_of_;
  Eigen::RowVectorXd h_c_, h_m_;
  double c_c_ = 0.0, c_m_ = 0.0;
  double cop_std_ = 0.0, cop_scale_ = 1.0;
  std::vector<Held> held_;
  Eigen::MatrixXd sensor_factor_, sensor_cov_;
  std::vector<bool> ss_;
};

// The sensor noise's covariance over one interval, S diag(std_x^2, std_v^2, ...) S^T on the plant
// states, as a factor L L^T of at most P columns (empty without sensor noise).
Eigen::MatrixXd sensor_noise_factor(const IterationModel& m, const NoiseOptions& o) {
  if (o.sensor_position_std == 0.0 && o.sensor_velocity_std == 0.0) return {};
  const WaypointInterval w = waypoint_interval(m.waypoint_duration(), m.b, m.kxi);
  Eigen::MatrixXd S;
  try {
    S = sensor_noise_response(m.plant, w);
  } catch (const InputError& e) {
    // Named as the option given: the velocity noise alone is not --noise-position.
    if (e.parameter() == "noise-position" && o.sensor_position_std == 0.0)
      throw InputError("noise-velocity", e.reason());
    throw;
  }
  for (Eigen::Index q = 0; q < S.cols(); ++q)
    S.col(q) *= q % 2 == 0 ? o.sensor_position_std : o.sensor_velocity_std;
  const Eigen::MatrixXd Q = S * S.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Q + Q.transpose()));
  Eigen::MatrixXd L = es.eigenvectors();
  for (Eigen::Index i = 0; i < L.cols(); ++i) L.col(i) *= std::sqrt(std::max(es.eigenvalues()(i), 0.0));
  return L;
}

double max_abs(const Eigen::MatrixXd& X) { return X.cwiseAbs().maxCoeff(); }

// P_0 = A P_0 A^T + Q by Smith's doubling: X_{j+1} = X_j + A_j X_j A_j^T, A_{j+1} = A_j^2, so
// that X_j sums the first 2^j terms of sum_i A^i Q A^iT.
Eigen::MatrixXd smith_doubling(Eigen::MatrixXd A, Eigen::MatrixXd Q, double tol, int* doublings) {
  for (int j = 0; j < 80; ++j) {
    const Eigen::MatrixXd add = A * Q * A.transpose();
    Q += add;
    *doublings = j + 1;
    if (!std::isfinite(max_abs(Q))) break;
    if (max_abs(add) <= tol * max_abs(Q)) return 0.5 * (Q + Q.transpose());
    A = A * A;
  }
  throw NumericalError("the noise statistics do not converge: the learning does not settle (rho >= 1)");
}

}  // namespace

NoiseMethod parse_noise_method(const std::string& name, const std::string& text) {
  // In the order of kNoiseRouteChoices.
  constexpr NoiseMethod kValues[] = {NoiseMethod::kAuto, NoiseMethod::kDense, NoiseMethod::kIterative};
  return kValues[choice_index(name, text, kNoiseRouteChoices)];
}

double offset_variance_asymptote(double kf, double kl, double sigma) {
  const double q = kf - kl;
  if (!(std::abs(q) < 1.0)) throw InputError("k_f - k_l", "needs |k_f - k_l| < 1 for a stationary variance");
  return kl * kl * sigma * sigma / (1.0 - q * q);
}

double folded_normal_mean(double mean, double std) {
  if (std <= 0.0) return std::abs(mean);
  const double z = mean / std;
  return std * std::sqrt(2.0 / M_PI) * std::exp(-0.5 * z * z) + mean * std::erf(z / std::sqrt(2.0));
}

const std::vector<ParameterSpec>& noise_option_table() {
  using namespace parameter_specs;
  static const NoiseOptions d;
  static const std::vector<ParameterSpec> table = {
      real("sigma", d.sigma, 0.0, 1.0, "m",
           "std of the white noise on the learner's error signal, per update"),
      real("force_lateral", kDefaultNoiseForce, -kMaxNoiseForce, kMaxNoiseForce, "N",
           "constant lateral force on the CoM: the repetitive part"),
      real("mass", d.mass, 1e-3, 1e5, "kg", "robot mass"),
      real("touchdown_impulse_std", d.touchdown_impulse_std, 0.0, 100.0, "N s",
           "std of a random lateral impulse at every touchdown, a pulse over one waypoint interval"),
      real("cop_offset_std", d.cop_offset_std, 0.0, 0.1, "m",
           "std of a random lateral CoP offset drawn anew at every footstep, held over its SS phase"),
      real("noise_position", d.sensor_position_std, 0.0, 0.1, "m",
           "dcm-model: std of a white CoM position noise per control sample, before the low-pass filters "
           "(needs --measurement dcm-model --sample-time S)"),
      real("noise_velocity", d.sensor_velocity_std, 0.0, 1.0, "m/s",
           "dcm-model: std of a white CoM velocity noise per control sample, before the low-pass filters"),
      choice("route", kNoiseRouteChoices,
             "Lyapunov route: auto | dense (Smith doubling) | iterative (step recursion)"),
  };
  return table;
}

void validate(const NoiseOptions& o) {
  const std::vector<ParameterSpec>& t = noise_option_table();
  require_option_value(option_row(t, "sigma"), o.sigma);
  require_finite("disturbance", o.disturbance);
  require_option_value(option_row(t, "touchdown_impulse_std"), o.touchdown_impulse_std);
  require_option_value(option_row(t, "mass"), o.mass);
  require_option_value(option_row(t, "cop_offset_std"), o.cop_offset_std);
  require_option_value(option_row(t, "noise_position"), o.sensor_position_std);
  require_option_value(option_row(t, "noise_velocity"), o.sensor_velocity_std);
}

namespace {

// One pass through the iteration: the map A of the lifted state, the noise inputs Z (scaled by
// their std) and the affine response c.
struct NoiseMap {
  Eigen::MatrixXd A, Z;
  Eigen::VectorXd c;
};

NoiseMap one_iteration(const LateralLoop& loop, double sigma) {
  const int n = loop.n(), dim = loop.dim();
  const Eigen::MatrixXd& L = loop.sensor_factor();
  int inputs = n + n * static_cast<int>(L.cols());
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < loop.held(); ++i) inputs += loop.starts(i, k) ? 1 : 0;
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(dim, dim + inputs + 1);
  W.leftCols(dim).setIdentity();
  const Eigen::Index base = loop.step(0).b.size();  // rows of the lifted state without c
  for (int k = 0, col = dim; k < n; ++k) {
    for (int i = 0; i < loop.held(); ++i) {
      if (!loop.starts(i, k)) continue;  // drawn anew: it forgets what came before
      W.row(base + i).setZero();
      W(base + i, col++) = loop.held_std(i);
    }
    W = loop.apply(k, W);
    W.col(col++).head(base) = sigma * loop.step(k).b;
    if (L.cols() > 0) {
      W.block(0, col, L.rows(), L.cols()) = L;
      col += static_cast<int>(L.cols());
    }
    W.col(dim + inputs).head(base) += loop.step(k).f;
  }
  return {W.leftCols(dim), W.middleCols(dim, inputs), W.col(dim + inputs)};
}

// The stationary covariance of the lifted state at the start of an iteration: by Smith doubling
// on A (dense), or by the step recursion from P = 0 until an iteration changes it by less than the
// tolerance (iterative). Sets the spectral radius (dense), the route and its iterations.
Eigen::MatrixXd stationary_covariance(const LateralLoop& loop, const NoiseMap& map, const NoiseOptions& o,
                                      NoiseStatistics& out) {
  const int n = loop.n(), dim = loop.dim();
  const bool dense =
      o.method == NoiseMethod::kDense || (o.method == NoiseMethod::kAuto && dim <= kNoiseDenseMaxDimension);
  if (dense) {
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(map.A, false).eigenvalues();
    out.spectral_radius = ev.cwiseAbs().maxCoeff();
    if (*out.spectral_radius >= 1.0) {
      throw NumericalError("no stationary noise statistics: the learning diverges (rho = " +
                           std::to_string(*out.spectral_radius) + " >= 1)");
    }
    out.method = "dense (Smith doubling)";
    return smith_doubling(map.A, map.Z * map.Z.transpose(), o.tolerance, &out.route_iterations);
  }
  const double s2 = o.sigma * o.sigma;
  Eigen::MatrixXd Pk = Eigen::MatrixXd::Zero(dim, dim);
  double prev_scale = 0.0;
  bool done = false;
  for (int it = 1; it <= o.max_iterations && !done; ++it) {
    const Eigen::MatrixXd before = Pk;
    for (int k = 0; k < n; ++k) {
      loop.resample(k, Pk);
      Pk = loop.congruence(k, Pk);
      loop.add_input(k, s2, Pk);
    }
    out.route_iterations = it;
    const double scale = max_abs(Pk), change = max_abs(Pk - before);
    if (!std::isfinite(scale) || (it > 50 && scale > 1e6 * std::max(prev_scale, 1e-300))) break;
    if (change <= o.tolerance * std::max(scale, 1e-300) || scale == 0.0) done = true;
    if (it == 50) prev_scale = scale;
  }
  if (!done) {
    throw NumericalError("the noise statistics do not converge within " + std::to_string(o.max_iterations) +
                         " iterations: the learning does not settle (rho >= 1 or close to it)");
  }
  out.method = "iterative (step recursion)";
  return Pk;
}

// The fixed point s* = (I - A)^{-1} c of the mean (zero without a disturbance).
Eigen::VectorXd mean_fixed_point(const NoiseMap& map, double disturbance) {
  const Eigen::Index dim = map.A.rows();
  if (disturbance == 0.0) return Eigen::VectorXd::Zero(dim);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(dim, dim) - map.A);
  const Eigen::VectorXd mean = lu.solve(map.c);
  if (!mean.allFinite()) throw NumericalError("I - A is singular: no fixed point of the mean");
  return mean;
}

// The covariance P0 and the mean through one iteration, waypoint by waypoint: the per-waypoint
// rms and means, their averages over the iteration, E|e_m|, and how far P returns to P0.
void periodic_statistics(const LateralLoop& loop, const Eigen::MatrixXd& P0, Eigen::VectorXd mean, double s2,
                         NoiseStatistics& out) {
  const int n = loop.n(), P = loop.P();
  Eigen::MatrixXd Pk = P0;
  double var_u = 0.0, var_c = 0.0, var_m = 0.0, residual = 0.0, e_m = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::RowVectorXd hc = loop.h_c(k), hm = loop.h_m(k);
    const double vu = std::max(0.0, Pk(P, P));
    const double vc = std::max(0.0, double(hc * Pk * hc.transpose()));
    const double vm = std::max(0.0, double(hm * Pk * hm.transpose()));
    const double mu = mean(P), mc = hc.dot(mean) + loop.c_c(), mm = hm.dot(mean) + loop.c_m();
    out.rms_offset_per_waypoint.push_back(std::sqrt(vu));
    out.rms_commanded_per_waypoint.push_back(std::sqrt(vc));
    out.rms_measured_per_waypoint.push_back(std::sqrt(vm));
    out.mean_offset_per_waypoint.push_back(mu);
    out.mean_commanded_per_waypoint.push_back(mc);
    out.mean_measured_per_waypoint.push_back(mm);
    var_u += vu / n;
    var_c += vc / n;
    var_m += vm / n;
    residual += std::abs(mm) / n;
    e_m += folded_normal_mean(mm, std::sqrt(vm)) / n;
    loop.resample(k, Pk);
    Pk = loop.congruence(k, Pk);
    loop.add_input(k, s2, Pk);
    mean = loop.apply(k, mean);
    mean.head(loop.step(k).f.size()) += loop.step(k).f;
  }
  const double scale = max_abs(P0);
  out.periodicity_residual = scale > 0.0 ? max_abs(Pk - P0) / scale : 0.0;
  out.rms_offset = std::sqrt(var_u);
  out.rms_commanded_error = std::sqrt(var_c);
  out.rms_measured_error = std::sqrt(var_m);
  out.repetitive_residual = residual;
  out.expected_e_m_lateral = e_m;
  for (double v : {out.rms_offset, out.rms_commanded_error, out.rms_measured_error, out.repetitive_residual,
                   out.expected_e_m_lateral}) {
    if (!std::isfinite(v)) throw NumericalError("the noise statistics are not finite");
  }
}

}  // namespace

NoiseStatistics noise_statistics(const IterationModel& m, const NoiseOptions& o) {
  if (m.kl_sagittal != m.kl_lateral) {  // the analysis is the lateral axis's: no silent other gain
    throw InputError("kl-sagittal",
                     "the noise analysis takes one axis (lateral, --kl); for the sagittal axis run it "
                     "with the sagittal gain as --kl (without a turn the axes have the same dynamics)");
  }
  validate(o);
  validate(m);
  // The impulse J as a pulse J / T over one waypoint interval: d = -b^2 (J / T) / m.
  const double impulse_vrp_std = m.b * m.b * o.touchdown_impulse_std / (o.mass * m.waypoint_duration());
  const LateralLoop loop(m, o.disturbance, impulse_vrp_std, o.cop_offset_std, sensor_noise_factor(m, o));
  NoiseStatistics out;
  out.n = loop.n();
  out.sigma = o.sigma;
  out.disturbance = o.disturbance;
  out.touchdown_impulse_std = o.touchdown_impulse_std;
  out.cop_offset_std = o.cop_offset_std;
  out.sensor_position_std = o.sensor_position_std;
  out.sensor_velocity_std = o.sensor_velocity_std;

  const NoiseMap map = one_iteration(loop, o.sigma);
  const Eigen::MatrixXd P0 = stationary_covariance(loop, map, o, out);
  periodic_statistics(loop, P0, mean_fixed_point(map, o.disturbance), o.sigma * o.sigma, out);
  return out;
}

}  // namespace oilc

// Turning with per-axis learning gains against an independent route: the planar iteration map
// identified from the closed-loop simulator (every offset component of both axes perturbed,
// the next iteration's learned list read back) against the lifted planar builders.
//  - the sampled mismatch route at the simulator's own dt_s runs the same control loop: the two
//    agree to rounding, for turning, k_l,sa != k_l,la, both error signals, with plant errors,
//    standing and walking, over one and several iterations;
//  - the continuous nominal builder is their limit at first order in dt_s;
//  - the learner rotates K with the heading of each iteration's frame, as the builder does: a
//    learner that kept K in the world frame would be caught (its two-iteration map is far from
//    the simulator's).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "analysis/identification.h"
#include "analysis/mismatch_model.h"
#include "analysis/spectrum.h"
#include "model/geometry.h"

namespace oilc {
namespace {

constexpr double kDeg = M_PI / 180.0;

double max_abs(const Eigen::MatrixXd& A) { return A.cwiseAbs().maxCoeff(); }

int state_index(const PlantBlock& block, const std::string& name) {
  for (int i = 0; i < block.size(); ++i) {
    if (block.states[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

PlantMismatch plant_of(const StandingExperiment& e) {
  PlantMismatch p;
  p.mass_error = e.errors.mass_error;
  p.height_error = e.errors.height_error;
  p.actuation_lag = e.errors.actuation_lag;
  p.delay_samples = e.errors.delay_samples;
  p.measurement = e.measurement.kind;
  p.lowpass_cutoff = e.measurement.lowpass_cutoff;
  return p;
}

PlanarLiftedSpec planar_spec_of(const PlanarExperiment& e) {
  PlanarLiftedSpec s;
  s.n = e.base.n;
  s.T = e.base.t_iter / e.base.n;
  s.b = e.base.b;
  s.kxi = e.base.kxi;
  s.turn_angle = e.turn_angle;
  s.mode = e.base.mode;
  s.terminal = e.base.terminal;
  s.kf.clear();
  for (const WaypointGains& g : standing_gains(e.base)) s.kf.push_back(g.kf);
  s.kl_sagittal = {e.kl_sagittal};
  s.kl_lateral = {e.kl_lateral};
  return s;
}

// The sampled lifted state (plant rows state-major: entry j of Y on axis a at row 2 j + a; then
// u_m on axis a at 2 (P + m) + a) started as the simulator starts: CoM on its reference with
// the DCM offset in its velocity, actuation at rest, filters reset, and (sampled) the first error
// sample taken with the reference before the first update (each axis alone: the plant is the same on
// both and nothing couples them before the first update).
struct Projection {
  Eigen::MatrixXd E;  // identified state -> lifted state
  Eigen::MatrixXd R;  // lifted state -> identified state
};

Projection planar_projection(const PlanarExperiment& e, const PlantMismatch& plant) {
  const int n = e.base.n;
  const double b = e.base.b;
  const WaypointInterval w = waypoint_interval(e.base.t_iter / n, b, e.base.kxi);
  const PlantBlock block = plant_block(plant, w, e.base.mode);
  const ReferenceWeights rw = reference_weights(w, n, e.base.terminal);
  const int P = block.size();
  // One axis first: columns (x, u_0..u_{n-1}).
  Eigen::MatrixXd E1 = Eigen::MatrixXd::Zero(P, n + 1);
  E1(state_index(block, "com_velocity"), 0) = 1.0 / b;
  const int vf = state_index(block, "filtered_velocity"), dprev = state_index(block, "previous_dcm");
  if (vf >= 0) E1(vf, 0) = 1.0 / b;
  if (dprev >= 0) E1(dprev, 0) = 1.0;
  if (plant.sample_time > 0.0) {
    Eigen::MatrixXd Y = E1;
    Eigen::RowVectorXd v_r = Eigen::RowVectorXd::Zero(n + 1), xi_r = v_r;
    v_r(1) = 1.0;
    for (int m = 0; m < n; ++m) xi_r(m + 1) = rw.before[static_cast<size_t>(m)];
    sampled_plant_sample(plant, w, Y, v_r, xi_r, Eigen::RowVectorXd::Zero(n + 1));
    for (const char* sample : {"measured_sample", "commanded_sample"}) {
      const int row = state_index(block, sample);
      E1.row(row) = Y.row(row);
    }
  }
  Projection out;
  out.E = Eigen::MatrixXd::Zero(2 * (P + n), 2 * (n + 1));
  out.R = Eigen::MatrixXd::Zero(2 * (n + 1), 2 * (P + n));
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < P; ++j) {
      for (int col = 0; col <= n; ++col) out.E(2 * j + a, 2 * col + a) = E1(j, col);
    }
    for (int m = 0; m < n; ++m) {
      out.E(2 * (P + m) + a, 2 * (m + 1) + a) = 1.0;
      out.R(2 * (m + 1) + a, 2 * (P + m) + a) = 1.0;
    }
    out.R(a, 2 * state_index(block, "com") + a) = 1.0;
    out.R(a, 2 * state_index(block, "com_velocity") + a) = b;
  }
  return out;
}

Eigen::MatrixXd power(const Eigen::MatrixXd& A, int k) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int i = 0; i < k; ++i) out = A * out;
  return out;
}

// The sampled lifted prediction of identified_planar_iteration_matrix(e, k).
Eigen::MatrixXd sampled_prediction(const PlanarExperiment& e, int k) {
  PlantMismatch plant = plant_of(e.base);
  plant.sample_time = e.base.dt_s;
  const Projection pr = planar_projection(e, plant);
  return pr.R * power(mismatch_planar_iteration_matrix(planar_spec_of(e), plant), k) * pr.E;
}

PlanarExperiment experiment(int n, double t_iter, double turn_deg, double ks, double kl, ErrorSignal mode) {
  PlanarExperiment e;
  e.base.n = n;
  e.base.t_iter = t_iter;
  e.base.kf_ss = 1.0;
  e.base.kf_ds = 0.5;
  e.base.mode = mode;
  e.base.dt_s = 1e-3;
  e.kl_sagittal = ks;
  e.kl_lateral = kl;
  e.turn_angle = turn_deg * kDeg;
  return e;
}

TEST(PlanarIdentification, TheSampledRouteRunsTheSimulatorsPlanarLoop) {
  // Timings not exact in binary (T_iter = 0.6 s, 0.9 s, dt_ILC = 0.05 s, 0.075 s), turning
  // both ways, k_l,sa != k_l,la, both error signals, standing and walking, with plant errors.
  struct Case {
    int n;
    double t_iter, turn_deg, ks, kl;
    ErrorSignal mode;
    double mass, height, lag;
    int delay;
    MeasurementKind kind;
    double step, separation;
  };
  const Case cases[] = {
      {12, 0.6, 10.0, 1.0, 0.5, ErrorSignal::kMeasured, 0.0, 0.0, 0.0, 0, MeasurementKind::kIdeal, 0.0, 0.0},
      {12, 0.6, -17.0, 0.4, 1.3, ErrorSignal::kCommanded, 0.0, 0.0, 0.0, 0, MeasurementKind::kIdeal, 0.0,
       0.0},
      {12, 0.9, 25.0, 1.0, 0.5, ErrorSignal::kMeasured, 0.1, 0.03, 0.015, 2, MeasurementKind::kForceSensor,
       0.15, 0.2},
      {12, 0.9, -10.0, 0.7, 1.2, ErrorSignal::kCommanded, -0.1, 0.0, 0.02, 1, MeasurementKind::kIdeal, 0.15,
       0.2},
      {12, 0.6, 40.0, 1.1, 0.3, ErrorSignal::kMeasured, 0.0, 0.0, 0.01, 0, MeasurementKind::kDcmModel, 0.1,
       0.2},
  };
  for (const Case& c : cases) {
    PlanarExperiment e = experiment(c.n, c.t_iter, c.turn_deg, c.ks, c.kl, c.mode);
    e.base.errors = {c.mass, c.height, c.lag, c.delay};
    e.base.measurement.kind = c.kind;
    e.base.measurement.lowpass_cutoff = 8.0;
    e.step_length = c.step;
    e.foot_separation = c.separation;
    for (int k : {1, 3}) {
      const Eigen::MatrixXd identified = identified_planar_iteration_matrix(e, k);
      const Eigen::MatrixXd lifted = sampled_prediction(e, k);
      EXPECT_LT(max_abs(identified - lifted), 1e-9 * std::max(1.0, max_abs(lifted)))
          << "turn " << c.turn_deg << " ks " << c.ks << " kl " << c.kl << " iterations " << k << " step "
          << c.step;
      // The axes are coupled: turning with per-axis gains moves y through x.
      double coupling = 0.0;
      for (int r = 0; r < identified.rows(); ++r) {
        for (int col = 0; col < identified.cols(); ++col) {
          if ((r + col) % 2 == 1) coupling = std::max(coupling, std::abs(identified(r, col)));
        }
      }
      EXPECT_GT(coupling, 1e-3) << "turn " << c.turn_deg;
    }
  }
}

TEST(PlanarIdentification, TheContinuousPlanarBuildersAreTheLimitAtFirstOrderInTheSampleTime) {
  // The nominal builder (with a nominal plant the measured and the commanded VRP coincide, so
  // one error signal covers both) and the continuous mismatch route with a lag and a mass error
  // (commanded-error learning, which stays stable with them). The gap is about dt_s / T of ||A||
  // (T = T_iter / n, the waypoint interval: the learner reads the sample before the waypoint,
  // one sample of T late) and halves with dt_s.
  for (bool mismatched : {false, true}) {
    PlanarExperiment e =
        experiment(12, 0.9, 15.0, 1.0, 0.5, mismatched ? ErrorSignal::kCommanded : ErrorSignal::kMeasured);
    PlantMismatch plant;
    if (mismatched) {
      e.base.errors.mass_error = plant.mass_error = 0.1;
      e.base.errors.actuation_lag = plant.actuation_lag = 0.02;
    }
    const PlanarLiftedSpec s = planar_spec_of(e);
    const Projection pr = planar_projection(e, plant);
    const Eigen::MatrixXd A = mismatched
                                  ? Eigen::MatrixXd(pr.R * mismatch_planar_iteration_matrix(s, plant) * pr.E)
                                  : planar_iteration_matrix(s);
    double previous = 0.0;
    for (double dt : {1.5e-3, 7.5e-4, 3.75e-4}) {
      e.base.dt_s = dt;
      const double err = (identified_planar_iteration_matrix(e) - A).norm();
      EXPECT_LT(err, 1.5 * dt / s.T * A.norm()) << "dt " << dt << " mismatched " << mismatched;
      EXPECT_GT(err, 0.1 * dt / s.T * A.norm()) << "dt " << dt;  // the sampled loop is not the continuous one
      if (previous > 0.0) {
        EXPECT_NEAR(previous / err, 2.0, 0.2) << "dt " << dt << " mismatched " << mismatched;  // first order
      }
      previous = err;
    }
  }
}

// The two-iteration map of a learner that kept K = diag(k_l,sa, k_l,la) in the world frame
// instead of rotating it with the iteration's heading: in the frame G_1 its gain is
// R(Delta alpha)^T K R(Delta alpha) in the second iteration.
Eigen::MatrixXd world_frame_gain_prediction(const PlanarExperiment& e) {
  PlantMismatch plant = plant_of(e.base);
  plant.sample_time = e.base.dt_s;
  const PlanarLiftedSpec s = planar_spec_of(e);
  const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
  const PlantBlock block = plant_block(plant, w, s.mode);
  const ReferenceWeights rw = reference_weights(w, s.n, s.terminal);
  const Eigen::Matrix2d Rd = rotation(s.turn_angle);
  auto iteration = [&](bool rotated_gain) {
    MismatchPropagator prop(s.n, 2, block, rw);
    for (int k = 0; k < s.n; ++k) {
      StepGains g = step_gains(s, k);
      if (rotated_gain) g.K = Rd.transpose() * g.K * Rd;
      prop.step(g);
    }
    return in_next_iteration_frame(prop.states(), s.turn_angle);
  };
  const Projection pr = planar_projection(e, plant);
  return pr.R * iteration(true) * iteration(false) * pr.E;
}

TEST(PlanarIdentification, TheLearnerRotatesTheGainWithTheIterationFrameAsTheBuilderDoes) {
  PlanarExperiment e = experiment(12, 0.6, 20.0, 1.0, 0.5, ErrorSignal::kMeasured);
  const Eigen::MatrixXd identified = identified_planar_iteration_matrix(e, 2);
  const double agreement = max_abs(identified - sampled_prediction(e, 2));
  const double world = max_abs(identified - world_frame_gain_prediction(e));
  EXPECT_LT(agreement, 1e-9);
  EXPECT_GT(world, 1e-3);  // the alternative is far outside the rounding of the agreement
  // With equal gains the frame of K does not matter: the two predictions coincide.
  e.kl_sagittal = e.kl_lateral = 0.8;
  EXPECT_LT(max_abs(world_frame_gain_prediction(e) - sampled_prediction(e, 2)), 1e-12);
}

}  // namespace
}  // namespace oilc

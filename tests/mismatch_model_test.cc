// The mismatched lifted model against independent routes: the nominal builder (a plant equal to
// the model must give Section 3.2's matrix), the closed-loop simulator (the sampled route runs
// the same control loop: identified iteration matrices must agree to rounding), and the
// continuous route as the limit of the sampled one (first order in dt_s).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "analysis/fixed_point.h"
#include "analysis/identification.h"
#include "analysis/mismatch_model.h"
#include "analysis/spectrum.h"
#include "analysis/spectrum_routes.h"
#include "model/choice_names.h"
#include "model/errors.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::constant_spec;
using testing_support::matched_distance;

constexpr double kB = 0.3112;

int state_index(const PlantBlock& block, const std::string& name) {
  for (int i = 0; i < block.size(); ++i) {
    if (block.states[static_cast<size_t>(i)] == name) return i;
  }
  return -1;
}

// (com, com_velocity, u...) -> (xi = com + b com_velocity, com, u...)
Eigen::MatrixXd to_dcm_coordinates(const Eigen::MatrixXd& A, int axes) {
  const Eigen::Index dim = A.rows();
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(dim, dim);
  for (int a = 0; a < axes; ++a) {
    // rows: xi_a from (p_a, q_a); p_a kept. Plant rows are state-major: p_x p_y q_x q_y.
    T.row(a).setZero();
    T(a, a) = 1.0;
    T(a, axes + a) = kB;
    T.row(axes + a).setZero();
    T(axes + a, a) = 1.0;
  }
  return T * A * T.inverse();
}

// Removes the CoM rows/columns (entries axes..2 axes-1 in DCM coordinates).
Eigen::MatrixXd without_com(const Eigen::MatrixXd& A, int axes) {
  const Eigen::Index dim = A.rows(), out_dim = dim - axes;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < dim; ++i) {
    if (i < axes || i >= 2 * axes) keep.push_back(i);
  }
  Eigen::MatrixXd out(out_dim, out_dim);
  for (Eigen::Index r = 0; r < out_dim; ++r) {
    for (Eigen::Index c = 0; c < out_dim; ++c) out(r, c) = A(keep[r], keep[c]);
  }
  return out;
}

double max_abs(const Eigen::MatrixXd& A) { return A.cwiseAbs().maxCoeff(); }

TEST(MismatchModel, APlantEqualToTheModelReproducesTheNominalBuilder) {
  const PlantMismatch nominal;  // continuous, ideal measurement, no errors
  for (int n : {1, 2, 7, 24}) {
    for (auto mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
      for (auto terminal : {TerminalAnchor::kAnalysis, TerminalAnchor::kPrinted}) {
        if (terminal == TerminalAnchor::kPrinted && n < 2) continue;
        LiftedSpec s = constant_spec(n, n == 1 ? 0.6 : 2.4, 0.8, 1.1);
        s.mode = mode;
        s.terminal = terminal;
        if (n == 7)
          s.gains = {{1.0, 1.0}, {0.5, 1.0}, {0.5, 0.7}, {1.0, 0.4}, {1.0, 1.3}, {0.9, 1.0}, {1.0, 0.2}};
        const Eigen::MatrixXd A = to_dcm_coordinates(mismatch_iteration_matrix(s, nominal), 1);
        const Eigen::MatrixXd A0 = iteration_matrix(s);
        // The CoM decouples: (xi, u) do not depend on it ...
        EXPECT_LT(A.block(0, 1, 1, 1).cwiseAbs().maxCoeff(), 1e-12) << n;
        EXPECT_LT(A.bottomRows(n).col(1).cwiseAbs().maxCoeff(), 1e-12) << n;
        // ... and the rest is the nominal matrix.
        EXPECT_LT(max_abs(without_com(A, 1) - A0), 1e-12 * std::max(1.0, max_abs(A0))) << n;
        // The CoM's own mode: x_dot = -(x - xi)/b decays by e^{-T_iter/b} per iteration.
        EXPECT_NEAR(A(1, 1), std::exp(-s.T * n / kB), 1e-12) << n;
      }
    }
  }
}

TEST(MismatchModel, ANominalPlaneWithTurningAndPerAxisGainsReproducesThePlanarBuilder) {
  PlanarLiftedSpec s;
  s.n = 12;
  s.T = 1.2 / 12;
  s.turn_angle = 10.0 * M_PI / 180.0;
  s.kf = {0.9};
  s.kl_sagittal = {1.0};
  s.kl_lateral = {0.5};
  const Eigen::MatrixXd A = to_dcm_coordinates(mismatch_planar_iteration_matrix(s, PlantMismatch{}), 2);
  const Eigen::MatrixXd A0 = planar_iteration_matrix(s);
  EXPECT_LT(max_abs(without_com(A, 2) - A0), 1e-12 * std::max(1.0, max_abs(A0)));
}

// The simulator's identified (x, u) map against the sampled lifted model started in the same
// state: CoM on its reference with the DCM offset in its velocity, actuation at rest, filters
// reset, and the first error taken with the reference before the first update.
Eigen::MatrixXd lifted_projection_power(const StandingExperiment& e, const PlantMismatch& plant, int power) {
  LiftedSpec s = constant_spec(e.n, e.t_iter, e.kf_ss, e.kl);
  s.mode = e.mode;
  s.gains = standing_gains(e);
  const WaypointInterval w = waypoint_interval(s.T, e.b, e.kxi);
  const PlantBlock block = plant_block(plant, w, e.mode);
  const Eigen::MatrixXd A1 = mismatch_iteration_matrix(s, plant);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(A1.rows(), A1.cols());
  for (int i = 0; i < power; ++i) A = A1 * A;
  const int P = block.size(), n = e.n;
  const ReferenceWeights rw = reference_weights(w, n, s.terminal);
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(P + n, n + 1);
  E(state_index(block, "com_velocity"), 0) = 1.0 / e.b;
  const int vf = state_index(block, "filtered_velocity"), dprev = state_index(block, "previous_dcm");
  if (vf >= 0) E(vf, 0) = 1.0 / e.b;  // the filters are reset to the initial state
  if (dprev >= 0) E(dprev, 0) = 1.0;
  for (int m = 0; m < n; ++m) E(P + m, m + 1) = 1.0;
  // The first error sample: what the loop would measure now with the reference before learning.
  Eigen::MatrixXd Y = E.topRows(P);
  Eigen::RowVectorXd v_r = Eigen::RowVectorXd::Zero(n + 1), xi_r = v_r;
  v_r(1) = 1.0;
  for (int m = 0; m < n; ++m) xi_r(m + 1) = rw.before[static_cast<size_t>(m)];
  sampled_plant_sample(plant, w, Y, v_r, xi_r, Eigen::RowVectorXd::Zero(n + 1));
  for (const char* sample : {"measured_sample", "commanded_sample"}) {
    const int err = state_index(block, sample);
    E(err, Eigen::all) = Y.row(err);
  }
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n + 1, P + n);
  R(0, state_index(block, "com")) = 1.0;
  R(0, state_index(block, "com_velocity")) = e.b;
  for (int m = 0; m < n; ++m) R(m + 1, P + m) = 1.0;
  return R * A * E;
}

Eigen::MatrixXd lifted_projection(const StandingExperiment& e, const PlantMismatch& plant) {
  return lifted_projection_power(e, plant, 1);
}

TEST(MismatchModel, TheSampledRouteRunsTheSimulatorsControlLoop) {
  struct Case {
    double mass, height, lag;
    int delay;
    MeasurementKind kind;
    ErrorSignal mode;
  };
  const Case cases[] = {
      {0.0, 0.0, 0.0, 0, MeasurementKind::kIdeal, ErrorSignal::kMeasured},
      {0.1, 0.0, 0.0, 0, MeasurementKind::kIdeal, ErrorSignal::kMeasured},
      {0.0, 0.05, 0.02, 0, MeasurementKind::kIdeal, ErrorSignal::kMeasured},
      {-0.1, 0.03, 0.01, 2, MeasurementKind::kForceSensor, ErrorSignal::kMeasured},
      {0.05, -0.04, 0.015, 3, MeasurementKind::kIdeal, ErrorSignal::kCommanded},
      {0.0, 0.0, 0.0, 1, MeasurementKind::kDcmModel, ErrorSignal::kMeasured},
      {0.2, 0.0, 0.02, 0, MeasurementKind::kDcmModel, ErrorSignal::kMeasured},
  };
  for (const Case& c : cases) {
    StandingExperiment e;
    e.n = 6;
    e.t_iter = 0.6;
    e.kf_ss = 1.0;
    e.kf_ds = 0.5;
    e.kl = 0.8;
    e.mode = c.mode;
    e.dt_s = 1e-3;
    e.errors = {c.mass, c.height, c.lag, c.delay};
    e.measurement.kind = c.kind;
    e.measurement.lowpass_cutoff = 8.0;
    PlantMismatch plant;
    plant.mass_error = c.mass;
    plant.height_error = c.height;
    plant.actuation_lag = c.lag;
    plant.delay_samples = c.delay;
    plant.measurement = c.kind;
    plant.lowpass_cutoff = 8.0;
    plant.sample_time = e.dt_s;
    const Eigen::MatrixXd identified = identified_iteration_matrix(e);
    const Eigen::MatrixXd lifted = lifted_projection(e, plant);
    EXPECT_LT(max_abs(identified - lifted), 1e-9 * std::max(1.0, max_abs(lifted)))
        << "mass " << c.mass << " height " << c.height << " lag " << c.lag << " delay " << c.delay
        << " measurement " << measurement_name(c.kind);
  }
}

double rho_of(const LiftedSpec& s, const PlantMismatch& p) {
  return spectral_radius(dense_eigenvalues(mismatch_iteration_matrix(s, p)));
}

TEST(MismatchModel, TheSampledLoopConvergesToTheContinuousOneAtFirstOrder) {
  struct Case {
    double mass, height, lag;
    MeasurementKind kind;
  };
  for (const Case& c :
       {Case{0.0, 0.0, 0.02, MeasurementKind::kIdeal}, Case{0.15, 0.05, 0.0, MeasurementKind::kIdeal},
        Case{0.1, 0.0, 0.02, MeasurementKind::kIdeal}, Case{0.1, -0.05, 0.0, MeasurementKind::kForceSensor},
        Case{-0.1, 0.0, 0.01, MeasurementKind::kForceSensor},
        Case{0.0, 0.0, 0.0, MeasurementKind::kDcmModel}}) {
    const LiftedSpec s = constant_spec(12, 1.2, 0.9, 0.6);
    PlantMismatch p;
    p.mass_error = c.mass;
    p.height_error = c.height;
    p.actuation_lag = c.lag;
    p.measurement = c.kind;
    const double continuous = rho_of(s, p);
    double previous = 0.0;
    for (double dt : {2e-3, 1e-3, 5e-4}) {
      p.sample_time = dt;
      const double err = std::abs(rho_of(s, p) - continuous);
      if (previous > 0.0) {
        // Halving dt_s halves the gap: first order (the force is held over each sample and the
        // learner reads the sample before the waypoint).
        EXPECT_NEAR(previous / err, 2.0, 0.25) << "dt " << dt << " lag " << c.lag;
      }
      previous = err;
    }
    EXPECT_LT(previous, 0.05);
  }
}

TEST(MismatchModel, AnActuationLagLeavesTheDeadbeatGainsWithAnEigenvalueNearOne) {
  // k_f = k_l = 1 with measured-error learning is nominally deadbeat (rho ~ 1e-4 at 240
  // waypoints); with a 20 ms lag of the contact force it is not.
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.0);
  const double nominal = spectral_radius_of(m);
  m.plant.actuation_lag = 0.02;
  const double lagged = spectral_radius_of(m);
  EXPECT_LT(nominal, 1e-3);
  EXPECT_GT(lagged, 0.5);
}

TEST(MismatchModel, OverSeveralIterationsTheSimulatorFollowsThePowersOfTheLaggedMatrix) {
  // The lag and the CoM carry state from one iteration into the next, which the one-iteration
  // identification cannot see: six simulated iterations against R A^6 E.
  StandingExperiment e;
  e.n = 24;
  e.t_iter = 1.2;
  e.kf_ss = e.kf_ds = 1.0;
  e.kl = 1.0;
  e.dt_s = 5e-4;
  e.errors.actuation_lag = 0.03;
  e.errors.mass_error = 0.1;
  PlantMismatch p;
  p.actuation_lag = 0.03;
  p.mass_error = 0.1;
  p.sample_time = e.dt_s;
  const int k = 6;
  const Eigen::MatrixXd identified = identified_iteration_matrix(e, k);
  const LiftedSpec s = constant_spec(e.n, e.t_iter, 1.0, 1.0);
  const double rho = spectral_radius(dense_eigenvalues(mismatch_iteration_matrix(s, p)));
  EXPECT_GT(rho, 0.8);  // far from deadbeat: the powers have not decayed after 6 iterations
  const Eigen::MatrixXd one = lifted_projection(e, p);  // R A E
  const Eigen::MatrixXd predicted = lifted_projection_power(e, p, k);
  EXPECT_LT(max_abs(identified - predicted), 1e-9 * std::max(1.0, max_abs(predicted)));
  EXPECT_GT(max_abs(predicted), 0.1 * max_abs(one));
}

TEST(MismatchModel, AnEqualPlantHasTheNominalFixedPointAndAMismatchedOneTheSimulatedOne) {
  // The affine part (a constant push): with a nominal plant the mismatch model's fixed point is
  // the nominal lifted one; with errors it is where the sampled simulation converges.
  const IterationModel nominal = [] {
    IterationModel m = constant_gain_model(12, 0.6, 0.9, 0.7);
    m.kf_ds = 0.6;
    return m;
  }();
  const double d = disturbance_of_force(30.0, kB, 77.5);
  const FixedPoint reference = lifted_fixed_point(lifted_spec(nominal), d);
  const MismatchFixedPoint same = mismatch_fixed_point(lifted_spec(nominal), PlantMismatch{}, d);
  EXPECT_NEAR(same.measured, reference.per_waypoint.front().measured, 1e-12);
  EXPECT_NEAR(same.commanded, reference.per_waypoint.front().commanded, 1e-12);
  struct Case {
    double mass, height, lag;
    int delay;
    MeasurementKind kind;
    ErrorSignal mode;
  };
  for (const Case& c : {Case{0.1, 0.0, 0.02, 0, MeasurementKind::kIdeal, ErrorSignal::kMeasured},
                        Case{-0.1, 0.05, 0.0, 2, MeasurementKind::kForceSensor, ErrorSignal::kMeasured},
                        Case{0.0, 0.0, 0.01, 1, MeasurementKind::kDcmModel, ErrorSignal::kMeasured},
                        Case{0.2, -0.03, 0.015, 3, MeasurementKind::kIdeal, ErrorSignal::kCommanded}}) {
    IterationModel m = nominal;
    m.mode = c.mode;
    m.plant.mass_error = c.mass;
    m.plant.height_error = c.height;
    m.plant.actuation_lag = c.lag;
    m.plant.delay_samples = c.delay;
    m.plant.measurement = c.kind;
    m.plant.sample_time = 0.001;
    const FixedPointComparison f = compare_fixed_points(m, 30.0, 77.5);
    ASSERT_TRUE(f.simulated.has_value()) << f.simulation_note;
    ASSERT_TRUE(f.simulated->converged);
    EXPECT_NEAR(f.lifted.measured, f.simulated->first_waypoint.measured, 1e-9) << measurement_name(c.kind);
    EXPECT_NEAR(f.lifted.commanded, f.simulated->first_waypoint.commanded, 1e-9) << measurement_name(c.kind);
    // and the errors move it: the nominal plant converges elsewhere (the force sensor is blind
    // to the push, the dcm-model sees it through its filters)
    EXPECT_GT(std::abs(f.lifted.measured - reference.per_waypoint.front().measured) +
                  std::abs(f.lifted.commanded - reference.per_waypoint.front().commanded),
              1e-5);
  }
}

TEST(MismatchModel, RefusesADelayWithoutSamplingAndASampleTimeThatDoesNotDivideT) {
  PlantMismatch p;
  p.delay_samples = 2;
  EXPECT_THROW(validate(p, 0.01), InputError);
  p.sample_time = 0.003;
  EXPECT_THROW(validate(p, 0.01), InputError);
  p.sample_time = 0.002;
  EXPECT_NO_THROW(validate(p, 0.01));
  p.mass_error = 2.0;
  try {
    validate(p, 0.01);
    FAIL() << "mass error 2 accepted";
  } catch (const InputError& err) {
    EXPECT_EQ(err.parameter(), "mass-error");
  }
}

}  // namespace
}  // namespace oilc

// Where the learning converges under a constant push, by four routes: the thesis's closed
// forms (3.65)-(3.73), the dense lifted fixed point, the sparse periodic steady state and the
// closed-loop simulation; plus the identified iteration matrix against the numeric builder.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/fixed_point.h"
#include "analysis/identification.h"

namespace oilc {
namespace {

constexpr double kForce = 30.0;  // [N]
const double kD = disturbance_of_force(kForce, 0.3112, 77.5);

LiftedSpec spec(int n, double t_iter, double kf, double kl, ErrorSignal mode) {
  LiftedSpec s;
  s.n = n;
  s.T = t_iter / n;
  s.gains = {{kf, kl}};
  s.mode = mode;
  return s;
}

TEST(FixedPoint, DisturbanceOfAPushIsMinusBSquaredFOverM) {
  EXPECT_NEAR(kD, -0.0375, 1e-4);  // docs/model.md: 30 N on 77.5 kg
}

TEST(FixedPoint, ClosedFormsOf372And373MatchTheLiftedFixedPoint) {
  for (double t_iter : {0.3, 1.2, 2.4}) {
    for (auto [kf, kl] : {std::pair{0.8, 1.0}, {0.5, 0.3}, {0.95, 1.5}, {1.0, 0.5}}) {
      for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
        const VrpOffsets cf = closed_form_fixed_point(t_iter, 0.3112, 4.0, kf, kl, mode, kD);
        const FixedPoint lp = lifted_fixed_point(spec(1, t_iter, kf, kl, mode), kD);
        EXPECT_NEAR(cf.measured, lp.per_waypoint[0].measured, 1e-12) << t_iter << " " << kf << " " << kl;
        EXPECT_NEAR(cf.commanded, lp.per_waypoint[0].commanded, 1e-12);
      }
    }
  }
}

TEST(FixedPoint, SparsePeriodicSteadyStateMatchesTheDenseOne) {
  for (int n : {1, 2, 3, 24, 240}) {
    for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
      LiftedSpec s = spec(n, 2.4, 0.8, 1.1, mode);
      if (n == 24) {  // per-waypoint gains: k_f = 0.5 on every fourth waypoint
        s.gains.clear();
        for (int j = 0; j < n; ++j) s.gains.push_back({j % 4 == 0 ? 0.5 : 1.0, 0.9});
      }
      const FixedPoint dense = lifted_fixed_point(s, kD), sparse = sparse_periodic_fixed_point(s, kD);
      EXPECT_LT((dense.state - sparse.state).cwiseAbs().maxCoeff(), 1e-11) << "n " << n;
      for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(dense.per_waypoint[k].measured, sparse.per_waypoint[k].measured, 1e-11);
        EXPECT_NEAR(dense.per_waypoint[k].commanded, sparse.per_waypoint[k].commanded, 1e-11);
      }
    }
  }
}

TEST(FixedPoint, ForgettingFactorOneDrivesTheLearnedSignalToTheDesiredVrp) {
  // Section 3.3: with k_f = 1, v_m -> v_d (measured mode) and v_c -> v_d (commanded mode) at
  // every waypoint, for any constant disturbance.
  for (int n : {1, 2, 24}) {
    for (double d : {kD, 0.02, -0.1}) {
      for (double kl : {0.3, 1.0, 1.6}) {
        const FixedPoint m = sparse_periodic_fixed_point(spec(n, 2.4, 1.0, kl, ErrorSignal::kMeasured), d);
        const FixedPoint c = sparse_periodic_fixed_point(spec(n, 2.4, 1.0, kl, ErrorSignal::kCommanded), d);
        for (int k = 0; k < n; ++k) {
          EXPECT_NEAR(m.per_waypoint[k].measured, 0.0, 1e-12);
          EXPECT_NEAR(c.per_waypoint[k].commanded, 0.0, 1e-12);
          EXPECT_NEAR(c.per_waypoint[k].measured, d, 1e-12);  // v_m - v_c = d remains
        }
      }
    }
  }
  // With k_f < 1 neither is zero: forgetting leaves part of the error.
  const FixedPoint f = lifted_fixed_point(spec(1, 2.4, 0.8, 1.0, ErrorSignal::kMeasured), kD);
  EXPECT_GT(std::abs(f.per_waypoint[0].measured), 1e-3);
}

TEST(FixedPoint, SimulationConvergesToTheLiftedFixedPoint) {
  for (int n : {1, 2, 12}) {
    for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
      StandingExperiment e;
      e.n = n;
      e.kf_ss = e.kf_ds = 0.8;
      e.kl = 1.0;
      e.mode = mode;
      e.dt_s = 1e-4;
      const SimulatedFixedPoint sim = simulated_fixed_point(e, kForce, 1e-12, 400);
      ASSERT_TRUE(sim.converged);
      const FixedPoint lp = lifted_fixed_point(spec(n, 2.4, 0.8, 1.0, mode), kD);
      for (int k = 0; k < n; ++k) {
        // The sampled controller is O(dt_s) from the continuous-time model (1e-4 s here).
        EXPECT_NEAR(sim.per_waypoint[k].measured, lp.per_waypoint[k].measured, 2e-6) << n << " " << k;
        EXPECT_NEAR(sim.per_waypoint[k].commanded, lp.per_waypoint[k].commanded, 2e-6);
      }
    }
  }
}

TEST(Identification, SimulatorIdentifiedMatrixConvergesToTheBuilderAtFirstOrder) {
  StandingExperiment e;
  e.n = 4;
  e.kf_ss = e.kf_ds = 0.9;
  e.kl = 0.7;
  LiftedSpec s = spec(4, 2.4, 0.9, 0.7, ErrorSignal::kMeasured);
  const Eigen::MatrixXd A = iteration_matrix(s);
  double previous = 0.0;
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    e.dt_s = dt;
    const double err = (identified_iteration_matrix(e) - A).norm();
    EXPECT_LT(err, 3.0 * dt * A.norm()) << "dt " << dt;
    if (previous > 0.0) {
      EXPECT_NEAR(previous / err, 2.0, 0.2);  // halving dt halves the error
    }
    previous = err;
  }
}

TEST(Identification, VaryingForgettingFactorFromTheStepPlanMatchesTheBuilder) {
  // k_f = 0.5 in DS, 1 in SS (Section 4.1.1), the pattern taken from the step plan.
  StandingExperiment e;
  e.n = 24;
  e.kf_ss = 1.0;
  e.kf_ds = 0.5;
  e.kl = 1.0;
  e.dt_s = 2.5e-4;
  LiftedSpec s;
  s.n = 24;
  s.T = 0.1;
  s.gains = standing_gains(e);
  int ds = 0;
  for (const auto& g : s.gains) ds += g.kf == 0.5;
  EXPECT_EQ(ds, 6);  // 2 x 0.3 s of DS in 2.4 s at 0.1 s per waypoint
  const Eigen::MatrixXd A = iteration_matrix(s);
  // The difference vanishes with the sampling time at first order: the two are one model.
  const double coarse = (identified_iteration_matrix(e) - A).norm();
  e.dt_s /= 2;
  const double fine = (identified_iteration_matrix(e) - A).norm();
  EXPECT_NEAR(coarse / fine, 2.0, 0.2);
  EXPECT_LT(fine, 0.01 * A.norm());
}

TEST(Identification, PrintedTerminalLearnerMatchesThePrintedTerminalBuilder) {
  StandingExperiment e;
  e.n = 6;
  e.kf_ss = e.kf_ds = 1.0;
  e.kl = 0.8;
  e.t_iter = 0.6;
  e.dt_s = 2.5e-4;
  e.terminal = TerminalAnchor::kPrinted;
  LiftedSpec s = spec(6, 0.6, 1.0, 0.8, ErrorSignal::kMeasured);
  s.terminal = TerminalAnchor::kPrinted;
  const Eigen::MatrixXd printed = iteration_matrix(s);
  s.terminal = TerminalAnchor::kAnalysis;
  const Eigen::MatrixXd analysis = iteration_matrix(s);
  const Eigen::MatrixXd identified = identified_iteration_matrix(e);
  const double err = (identified - printed).norm();
  e.dt_s /= 2;
  const double fine = (identified_iteration_matrix(e) - printed).norm();
  EXPECT_NEAR(err / fine, 2.0, 0.2);                    // first-order convergence to the printed builder
  EXPECT_GT((identified - analysis).norm(), 10 * err);  // the two semantics are distinguishable
}

}  // namespace
}  // namespace oilc

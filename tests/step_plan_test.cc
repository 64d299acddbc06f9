// The step plan: continuity of DCM and CoM across phases, the dynamics along the whole plan,
// the [EMO17] start at rest, repetition of the iterations in their own frames, and the
// learner's sampled reference.
#include <gtest/gtest.h>

#include <cmath>

#include "model/learner.h"
#include "model/step_plan.h"

namespace oilc {
namespace {

WalkParameters straight() {
  WalkParameters p;
  p.iterations = 3;
  return p;
}

TEST(StepPlan, CountsPhasesAsTheIterationDefinitionSays) {
  const StepPlan plan(straight());
  // 2 start phases + 4 per iteration (Section 3.1.1) + closing SS and DS.
  EXPECT_EQ(plan.transition_phase_count(), 2 + 4 * 3 + 2);
  EXPECT_DOUBLE_EQ(plan.oilc_start(), 0.6 + 0.3);
  EXPECT_DOUBLE_EQ(plan.iteration_duration(), 2.4);
  EXPECT_NEAR(plan.vrp_height(), 0.3112 * 0.3112 * 9.81, 1e-12);
}

TEST(StepPlan, StartsAtRestThanksToTheContinuityWaypoint) {
  for (PolynomialOrder o : {PolynomialOrder::kLinear, PolynomialOrder::kCubic, PolynomialOrder::kQuintic}) {
    WalkParameters p = straight();
    p.order = o;
    const StepPlan plan(p);
    const PlanSample s = plan.evaluate(1e-12);
    const Eigen::Vector3d start = plan.phases().front().v_start;
    EXPECT_NEAR((s.dcm - start).norm(), 0.0, 1e-9);
    EXPECT_NEAR((s.com - start).norm(), 0.0, 1e-9);
    // DCM velocity (xi - v)/b vanishes: the robot stands still at t = 0.
    EXPECT_NEAR((s.dcm - s.vrp).norm(), 0.0, 1e-9);
    // Without the extra waypoint (phase 1 kept at the start point) the DCM would not start there:
    // the waypoint really moves.
    EXPECT_GT((plan.continuity_waypoint() - start).norm(), 1e-3);
  }
}

TEST(StepPlan, DcmAndComAreContinuousAcrossEveryPhaseBoundary) {
  for (PolynomialOrder o : {PolynomialOrder::kLinear, PolynomialOrder::kCubic, PolynomialOrder::kQuintic}) {
    WalkParameters p = straight();
    p.order = o;
    p.turn_angle = 0.2;
    const StepPlan plan(p);
    for (size_t k = 1; k < plan.phases().size(); ++k) {
      const double t = plan.phases()[k].t_start;
      const PlanSample before = plan.evaluate(t - 1e-9), after = plan.evaluate(t + 1e-9);
      EXPECT_LT((before.dcm - after.dcm).norm(), 1e-7) << "phase " << k;
      EXPECT_LT((before.com - after.com).norm(), 1e-7) << "phase " << k;
      EXPECT_LT((before.vrp - after.vrp).norm(), 1e-7) << "phase " << k;  // waypoints shared
    }
  }
}

TEST(StepPlan, DcmAndComObeyTheirDynamicsAlongThePlan) {
  WalkParameters p = straight();
  p.order = PolynomialOrder::kCubic;
  const StepPlan plan(p);
  const double b = p.b, h = 1e-6;
  for (double t = 0.05; t < plan.end_time(); t += 0.0737) {
    const PlanSample s = plan.evaluate(t);
    const PlanSample sp = plan.evaluate(t + h), sm = plan.evaluate(t - h);
    const Eigen::Vector3d xi_dot = (sp.dcm - sm.dcm) / (2 * h);
    const Eigen::Vector3d x_dot = (sp.com - sm.com) / (2 * h);
    EXPECT_LT((xi_dot - (s.dcm - s.vrp) / b).norm(), 1e-5) << "t " << t;  // (2.6)
    EXPECT_LT((x_dot + (s.com - s.dcm) / b).norm(), 1e-5) << "t " << t;   // (2.2)
  }
}

TEST(StepPlan, EndsStandingAtTheMidpointOfTheFeet) {
  const StepPlan plan(straight());
  const PlanSample s = plan.evaluate(plan.walk_end() + 1e-9);
  EXPECT_LT((s.dcm - s.vrp).norm(), 1e-9);
  // 3 iterations of 2 steps of 0.15 m.
  EXPECT_NEAR(s.vrp.x(), 6 * 0.15, 1e-12);
  EXPECT_NEAR(s.vrp.y(), 0.0, 1e-12);
}

TEST(StepPlan, IterationsRepeatInTheirOwnFrame) {
  WalkParameters p = straight();
  p.iterations = 4;
  p.turn_angle = 10.0 * M_PI / 180.0;
  p.step_lateral = 0.03;
  const StepPlan plan(p);
  const double T = plan.iteration_duration();
  // VRP relative to the start of its iteration, rotated into the iteration frame.
  auto local = [&](int i, double tau) {
    const double t0 = plan.oilc_start() + i * T;
    const Phase& ph = plan.phase_at(t0 + 1e-9);
    const Eigen::Vector3d d = plan.evaluate(t0 + tau).vrp - plan.evaluate(t0).vrp;
    return rotate_planar(-ph.heading, d.head<2>());
  };
  for (double tau : {0.1, 0.9, 1.05, 1.5, 2.2}) {
    EXPECT_LT((local(0, tau) - local(1, tau)).norm(), 1e-12);
    EXPECT_LT((local(1, tau) - local(2, tau)).norm(), 1e-12);
  }
}

TEST(StepPlan, SampledReferenceEqualsThePlanForFirstOrderInterpolation) {
  const StepPlan plan(straight());
  const double dt = 0.01;
  const auto samples = plan.waypoint_samples(dt, 1000);
  for (size_t j = 0; j < samples.size(); j += 7) {
    const PlanSample s = plan.evaluate(plan.oilc_start() + j * dt);
    EXPECT_LT((samples[j].vrp - s.vrp).norm(), 1e-12) << j;
    EXPECT_LT((samples[j].dcm - s.dcm).norm(), 1e-10) << j;
  }
}

TEST(StepPlan, LearningStopsFourPhasesBeforeTheEnd) {
  const StepPlan plan(straight());
  const auto samples = plan.waypoint_samples(0.01, 1000);
  // phi_c + 4 <= n_phi: every phase of iterations 0 and 1 and the first half of iteration 2.
  const int per_iteration = 240;
  EXPECT_TRUE(samples[0].can_learn);
  EXPECT_TRUE(samples[2 * per_iteration + 119].can_learn);
  EXPECT_FALSE(samples[2 * per_iteration + 120].can_learn);
  EXPECT_TRUE(samples[10].single_support);
  EXPECT_FALSE(samples[95].single_support);  // 0.95 s lies in the first DS
}

TEST(StepPlan, TheSupportPatternOfTheWaypointsRepeatsExactlyOverALongWalk) {
  // Phase starts are summed durations, waypoint times multiples of dt_ILC: after thousands of
  // iterations the two roundings differ by more than an ulp, and a waypoint on a boundary must
  // still fall into the same phase in every iteration (the per-phase k_f depends on it).
  WalkParameters p = straight();
  p.single_support = 0.25;  // T_iter = 0.6 s, 60 waypoints; 3000 iterations = 30 min of walking
  p.double_support = 0.05;
  p.iterations = 3002;
  const StepPlan plan(p);
  const int n = 60;
  const auto samples = plan.waypoint_samples(0.01, 3000L * n);
  long mismatched = 0;
  for (long j = n; j < 3000L * n; ++j) {
    mismatched +=
        samples[static_cast<size_t>(j)].single_support != samples[static_cast<size_t>(j % n)].single_support;
  }
  EXPECT_EQ(mismatched, 0);
  const Phase& boundary = plan.phase_at(plan.phases()[5000].t_start - 1e-9);  // within the tolerance
  EXPECT_EQ(&boundary, &plan.phases()[5000]);
}

TEST(StepPlan, RefusesNonPositiveDurations) {
  WalkParameters p = straight();
  p.single_support = 0.0;
  EXPECT_THROW(StepPlan{p}, std::invalid_argument);
  p = straight();
  p.double_support = -0.1;
  try {
    StepPlan plan(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("walking.t_ds"), std::string::npos);
  }
}

}  // namespace
}  // namespace oilc

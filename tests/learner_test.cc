// The online learner of Algorithm 1: it reproduces the plan when it learns nothing, learns by
// (3.2) with R_Delta and per-axis gains, stops as lines 15-16 say, and allocates nothing per
// sample (so that it can run inside a real-time controller).
#include <gtest/gtest.h>

#include <cmath>

#include "model/learner.h"
#include "tests/allocation_counter.h"

namespace oilc {
namespace {

struct Fixture {
  WalkParameters walk;
  LearnerSettings settings;
  Fixture() {
    walk.iterations = 4;
    settings.waypoints = 240;
    settings.ticks_per_waypoint = 10;
    settings.dt_ilc = 0.01;
    settings.dt_s = 0.001;
  }
  long samples() const { return 240L * 6 + 10; }
};

TEST(VrpOilcLearner, ReproducesThePlanWhenItLearnsNothing) {
  Fixture f;
  f.settings.gains.kl_sagittal = f.settings.gains.kl_lateral = 0.0;  // k_l = 0
  // Zero offsets stay zero whatever k_f is (k_f itself: LearnsTheNextIterationsWaypoint...).
  f.settings.gains.kf_single_support = 0.6;
  f.settings.gains.kf_double_support = 0.3;
  const StepPlan plan(f.walk);
  VrpOilcLearner learner(f.settings, plan.waypoint_samples(0.01, f.samples()));
  ErrorSample err;
  err.measured = {0.3, -0.2};  // ignored with k_l = 0
  for (long tick = 0; tick < 240L * 10 * 3; tick += 3) {
    const double t = plan.oilc_start() + tick * 0.001;
    const PlanSample d = plan.evaluate(t);
    const LearnedReference r = learner.update(tick, d, err);
    ASSERT_LT((r.vrp - d.vrp).norm(), 1e-12) << "tick " << tick;
    ASSERT_LT((r.dcm - d.dcm).norm(), 1e-10) << "tick " << tick;
  }
}

TEST(VrpOilcLearner, LearnsTheNextIterationsWaypointByEquation32) {
  Fixture f;
  f.settings.gains = {0.8, 0.5, 1.3, 0.7};  // k_f SS, k_f DS, k_l sagittal, k_l lateral
  const StepPlan plan(f.walk);
  const auto samples = plan.waypoint_samples(0.01, f.samples());
  VrpOilcLearner learner(f.settings, samples);
  ErrorSample err;
  err.measured = {0.02, -0.01};
  const long k = 5;  // waypoint 5 lies in SS
  ASSERT_TRUE(samples[k].single_support);
  long kds = 1;  // the first learning waypoint in DS
  while (samples[static_cast<size_t>(kds)].single_support || !samples[static_cast<size_t>(kds)].can_learn)
    ++kds;
  // Offsets of iteration 0 that are not zero, so that k_f (0.8 in SS, 0.5 in DS) matters.
  const Eigen::Vector2d u0(0.004, -0.003), u0ds(-0.002, 0.005);
  learner.set_initial_deviation(static_cast<int>(k), u0);
  learner.set_initial_deviation(static_cast<int>(kds), u0ds);
  for (long tick = 0; tick <= std::max(k, kds) * 10; ++tick) learner.update(tick, plan.evaluate(0), err);
  // v_l,1(k) - v_d,1(k) = k_f (v_l,0 - v_d,0) + K_l (v_d - v_m).
  const Eigen::Vector2d expected(0.8 * 0.004 + 1.3 * 0.02, 0.8 * -0.003 + 0.7 * -0.01);
  EXPECT_LT((learner.deviation(k + 240) - expected).norm(), 1e-15);
  const Eigen::Vector2d expected_ds(0.5 * -0.002 + 1.3 * 0.02, 0.5 * 0.005 + 0.7 * -0.01);
  EXPECT_LT((learner.deviation(kds + 240) - expected_ds).norm(), 1e-15) << "DS waypoint " << kds;
  // Waypoint 0 is not learned (Algorithm 1 starts at i = 0, t = 0 without a measurement).
  EXPECT_LT((learner.deviation(240)).norm(), 1e-15);
}

TEST(VrpOilcLearner, RotatesTheLearnedStepByRDeltaAndUsesLocalAxes) {
  Fixture f;
  const double dalpha = 0.3;
  f.walk.turn_angle = dalpha;
  f.settings.turn_angle = dalpha;
  f.settings.gains = {1.0, 1.0, 1.0, 0.5};
  const StepPlan plan(f.walk);
  const auto samples = plan.waypoint_samples(0.01, f.samples());
  VrpOilcLearner learner(f.settings, samples);
  ErrorSample err;
  err.measured = {0.0, 0.01};
  // Go to waypoint 3 of iteration 1, whose frame has heading dalpha.
  const long k = 240 + 3;
  for (long tick = 0; tick <= k * 10; ++tick) learner.update(tick, plan.evaluate(0), err);
  const double h = samples[k].heading;
  ASSERT_NEAR(h, dalpha, 1e-12);
  // Error in the local frame, scaled per axis, back to world axes, then R_Delta, plus the
  // forgetting term of the waypoint's own (already learned) deviation.
  const Eigen::Vector2d local = rotate_planar(-h, err.measured);
  const Eigen::Vector2d scaled(1.0 * local.x(), 0.5 * local.y());
  const Eigen::Vector2d expected = rotate_planar(dalpha, learner.deviation(k) + rotate_planar(h, scaled));
  EXPECT_LT((learner.deviation(k + 240) - expected).norm(), 1e-14);
}

TEST(VrpOilcLearner, RepeatsItsLastWaypointOnceTheRobotStops) {
  Fixture f;
  const StepPlan plan(f.walk);
  const auto samples = plan.waypoint_samples(0.01, f.samples());
  VrpOilcLearner learner(f.settings, samples);
  ErrorSample err;
  err.measured = {0.01, 0.01};
  long first_stop = -1;
  for (long k = 0; k < static_cast<long>(samples.size()) - 242; ++k) {
    if (!samples[k].can_learn) {
      first_stop = k;
      break;
    }
  }
  ASSERT_GT(first_stop, 0);
  for (long tick = 0; tick <= (first_stop + 20) * 10; ++tick) learner.update(tick, plan.evaluate(0), err);
  // Absolute learned VRP of the waypoints appended after the stop equals the last learned one.
  const Eigen::Vector2d last_learned =
      learner.deviation(first_stop - 1 + 240) + samples[first_stop - 1 + 240].vrp.head<2>();
  for (long m = first_stop + 240; m <= first_stop + 20 + 240; ++m) {
    EXPECT_LT((learner.deviation(m) + samples[m].vrp.head<2>() - last_learned).norm(), 1e-12);
  }
}

TEST(VrpOilcLearner, AllocatesNothingPerSample) {
  Fixture f;
  const StepPlan plan(f.walk);
  VrpOilcLearner learner(f.settings, plan.waypoint_samples(0.01, f.samples()));
  const PlanSample d = plan.evaluate(1.0);
  ErrorSample err;
  err.measured = {0.001, 0.002};
  learner.update(0, d, err);
  const long before = allocation_count();
  for (long tick = 1; tick < 240L * 10 * 4; ++tick) learner.update(tick, d, err);
  EXPECT_EQ(allocation_count(), before);
}

TEST(PreviousIterationLearner, AllocatesNothingPerSampleEither) {
  Fixture f;
  const StepPlan plan(f.walk);
  PreviousIterationLearner learner(f.settings, plan);
  const PlanSample d = plan.evaluate(1.0);
  ErrorSample err;
  learner.update(0, d, err);
  const long before = allocation_count();
  for (long tick = 1; tick < 2400L * 3; ++tick) learner.update(tick, d, err);
  EXPECT_EQ(allocation_count(), before);
}

TEST(PreviousIterationLearner, ShiftsBothWaypointsOfThePhaseAndBreaksDcmContinuity) {
  Fixture f;
  f.settings.gains = {1.0, 1.0, 1.0, 1.0};
  const StepPlan plan(f.walk);
  PreviousIterationLearner learner(f.settings, plan);
  ErrorSample err;
  err.measured = {0.0, 0.01};  // a constant lateral error every sample
  Eigen::Vector3d before = Eigen::Vector3d::Zero(), after = Eigen::Vector3d::Zero();
  double vrp_offset = 0.0;
  // Iteration 1, across the SS -> DS boundary at local time 0.9 s.
  const long boundary = 2400 + 900;
  for (long tick = 0; tick <= boundary; ++tick) {
    const PlanSample d = plan.evaluate(plan.oilc_start() + tick * 0.001);
    const LearnedReference r = learner.update(tick, d, err);
    if (tick == boundary - 1) before = r.dcm - d.dcm;
    if (tick == boundary) {
      after = r.dcm - d.dcm;
      vrp_offset = r.vrp.y() - d.vrp.y();
    }
  }
  // (3.17): dv = k_l e in iteration 1; the VRP moves by it everywhere.
  EXPECT_NEAR(vrp_offset, 0.01, 1e-12);
  // The learned DCM offset jumps at the phase boundary from (1 - e^{-dt/b}) dv to
  // (1 - e^{-T_DS/b}) dv: the discontinuity Section 3.1.5 blames for the failure.
  EXPECT_NEAR(before.y(), (1.0 - std::exp(-0.001 / 0.3112)) * 0.01, 1e-9);
  EXPECT_NEAR(after.y(), (1.0 - std::exp(-0.3 / 0.3112)) * 0.01, 1e-9);
}

}  // namespace
}  // namespace oilc

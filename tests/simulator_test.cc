// Closed-loop behaviour of the point-mass simulation against what the theory says, from
// formulas derived here rather than numbers copied from a run:
//  - plain DCM control under a constant push settles where the error dynamics (3.31) say,
//  - measurement-error learning with k_f = 1 removes the measured VRP error (Section 3.3),
//  - commanded-error learning removes the commanded one, leaving v_m - v_c = d,
//  - learning from the previous iteration diverges (Figure 3.2).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "model/errors.h"
#include "model/plant.h"
#include "model/simulator.h"

namespace oilc {
namespace {

constexpr double kForce = 30.0;  // [N], Figure 3.2

SimulationConfig pushed(int iterations) {
  SimulationConfig c;
  c.walk.iterations = iterations;
  c.disturbances.force = {0.0, kForce};
  return c;
}

// Steady state of (3.31) with d = -b^2 F / m: xi - xi_d = -d / (k_xi b); v_c - v_d = zeta times
// that; v_m - v_d = v_c - v_d + d.
double d_of(const SimulationConfig& c) { return -c.walk.b * c.walk.b * kForce / c.mass; }
double no_learning_measured_error(const SimulationConfig& c) {
  const double zeta = 1 + c.kxi * c.walk.b;
  const double d = d_of(c);
  return std::abs(-zeta * d / (c.kxi * c.walk.b) + d);
}

TEST(Simulator, WithoutLearningThePushLeavesThePredictedVrpError) {
  SimulationConfig c = pushed(6);
  c.ilc_enabled = false;
  const SimulationResult r = simulate(c);
  const double expected = no_learning_measured_error(c);  // 30.1 mm
  for (size_t i = 1; i < r.iterations.size(); ++i) {
    EXPECT_NEAR(r.iterations[i].e_m, expected, 0.01 * expected) << "iteration " << i;
    EXPECT_NEAR(r.iterations[i].e_m_lateral, expected, 0.01 * expected);
    EXPECT_LT(r.iterations[i].e_m_sagittal, 0.01 * expected);  // only the sampled controller
  }
}

TEST(Simulator, MeasurementErrorLearningRemovesTheMeasuredError) {
  SimulationConfig c = pushed(8);
  c.signal = ErrorSignal::kMeasured;
  const SimulationResult r = simulate(c);
  const double reference = no_learning_measured_error(c);
  // Iteration 0 learns for iteration 1: the error is gone within a few iterations
  // (Figures 4.2, 4.4) and stays gone.
  EXPECT_GT(r.iterations[0].e_m, 0.8 * reference);
  EXPECT_LT(r.iterations[1].e_m, 0.02 * reference);
  for (size_t i = 2; i < r.iterations.size(); ++i) EXPECT_LT(r.iterations[i].e_m, 0.005 * reference);
}

TEST(Simulator, CommandedErrorLearningRemovesTheCommandedError) {
  SimulationConfig c = pushed(8);
  c.signal = ErrorSignal::kCommanded;
  const SimulationResult r = simulate(c);
  const double zeta = 1 + c.kxi * c.walk.b;
  const double no_learning_commanded = zeta * std::abs(d_of(c)) / (c.kxi * c.walk.b);
  EXPECT_GT(r.iterations[0].e_c, 0.8 * no_learning_commanded);
  for (size_t i = 2; i < r.iterations.size(); ++i) {
    EXPECT_LT(r.iterations[i].e_c, 0.005 * no_learning_commanded);
    // What remains measured is the push itself: v_m - v_c = d (3.25).
    EXPECT_NEAR(r.iterations[i].e_m, std::abs(d_of(c)), 0.01 * std::abs(d_of(c)));
  }
}

TEST(Simulator, LearningFromThePreviousIterationDiverges) {
  SimulationConfig c = pushed(8);
  c.learner = LearnerKind::kPreviousIteration;
  const SimulationResult r = simulate(c);
  // The deviation grows from iteration to iteration (Figure 3.2) instead of shrinking.
  for (size_t i = 3; i < r.iterations.size(); ++i) {
    EXPECT_GT(r.iterations[i].e_m, 1.5 * r.iterations[i - 1].e_m) << "iteration " << i;
  }
  EXPECT_GT(r.iterations.back().e_m, 10 * no_learning_measured_error(c));
}

TEST(Simulator, UndisturbedWalkingTracksThePlan) {
  SimulationConfig c;
  c.walk.iterations = 3;
  c.ilc_enabled = false;
  SimulationOptions o;
  o.record_trajectory = true;
  const SimulationResult r = simulate(c, o);
  // The plan starts at rest (continuity waypoint) and the plant is the model: only the
  // zero-order hold of the sampled controller separates them.
  EXPECT_LT(r.max_dcm_error, 1e-3);
  for (const auto& e : r.iterations) EXPECT_LT(e.e_m, 1e-3);
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_LT((r.trajectory.back().x - r.trajectory.back().v_d).norm(), 0.01);  // ends standing
}

TEST(Simulator, ForceSensorsAreBlindToExternalPushes) {
  SimulationConfig c = pushed(5);
  c.measurement.kind = MeasurementKind::kForceSensor;
  c.ilc_enabled = false;
  const SimulationResult plain = simulate(c);
  // Without learning the FT sensors (2.16) see the contact forces the controller commanded,
  // so their VRP is v_c: the measured error is the commanded one, not the true one.
  const double zeta = 1 + c.kxi * c.walk.b;
  const double reference = no_learning_measured_error(c);
  for (size_t i = 1; i < plain.iterations.size(); ++i) {
    EXPECT_NEAR(plain.iterations[i].e_m, plain.iterations[i].e_c, 1e-9);
    EXPECT_NEAR(plain.iterations[i].e_c, zeta * std::abs(d_of(c)) / (c.kxi * c.walk.b), 0.01 * reference);
    EXPECT_NEAR(plain.iterations[i].e_true, reference, 0.01 * reference);
  }
  // Measurement-error learning on FT sensors is therefore commanded-error learning: v_c goes
  // to v_d and the true VRP keeps the push, |d| = b^2 F / m.
  c.ilc_enabled = true;
  const SimulationResult learned = simulate(c);
  for (size_t i = 2; i < learned.iterations.size(); ++i) {
    EXPECT_LT(learned.iterations[i].e_m, 0.01 * reference);
    EXPECT_NEAR(learned.iterations[i].e_true, std::abs(d_of(c)), 0.01 * std::abs(d_of(c)));
  }
}

TEST(Simulator, ForceSensorLearningRemovesARepetitiveCopOffset) {
  SimulationConfig c;
  c.walk.iterations = 6;
  c.measurement.kind = MeasurementKind::kForceSensor;
  c.disturbances.cop_offset_lateral = 0.01;  // [m], outward in every single support
  c.gains.kf_double_support = 1.0;
  SimulationConfig off = c;
  off.ilc_enabled = false;
  const SimulationResult with = simulate(c), without = simulate(off);
  EXPECT_GT(without.iterations.back().e_m, 3e-3);
  EXPECT_LT(with.iterations.back().e_m, 0.1 * without.iterations.back().e_m);
}

TEST(Simulator, IsReproducibleForOneSeed) {
  SimulationConfig c = pushed(2);
  c.measurement.kind = MeasurementKind::kDcmModel;
  const SimulationResult a = simulate(c), b = simulate(c);
  EXPECT_EQ(a.iterations[1].e_m, b.iterations[1].e_m);
  c.seed = 2;
  const SimulationResult other = simulate(c);
  EXPECT_NE(a.iterations[1].e_m, other.iterations[1].e_m);
}

TEST(Simulator, RefusesAnIlcIntervalThatIsNotAMultipleOfTheSampleTime) {
  SimulationConfig c;
  c.dt_ilc = 0.0105;
  try {
    simulate(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "walking.dt_ilc");
  }
  c = SimulationConfig{};
  c.dt_s = 0.02;  // > dt_ILC (Definition 3.1.3)
  EXPECT_THROW(simulate(c), InputError);
}

// The progress callback sees the run's ticks in order, ends at the total, is called about every
// progress_ticks ticks, and does not change what is simulated.
TEST(Simulator, ProgressCallbackCountsTheTicksAndChangesNothing) {
  const SimulationConfig c = pushed(3);
  SimulationOptions quiet;
  SimulationOptions counted;
  std::vector<std::pair<long, long>> calls;
  counted.progress = [&calls](long done, long total) { calls.emplace_back(done, total); };
  counted.progress_ticks = 500;
  const SimulationResult a = simulate(c, quiet);
  const SimulationResult b = simulate(c, counted);
  ASSERT_GE(calls.size(), 3u);
  const long total = calls.front().second;
  // The run covers the standing start and every iteration at the control rate dt_s.
  const double duration = static_cast<double>(total) * c.dt_s;
  EXPECT_GT(duration, c.walk.iterations * StepPlan(c.walk).iteration_duration());
  EXPECT_EQ(calls.front().first, 0);
  EXPECT_EQ(calls.back().first, total);
  for (size_t k = 1; k < calls.size(); ++k) {
    EXPECT_EQ(calls[k].second, total);
    EXPECT_GT(calls[k].first, calls[k - 1].first);
    EXPECT_LE(calls[k].first - calls[k - 1].first, 500);
  }
  EXPECT_EQ(static_cast<long>(calls.size()), (total + 499) / 500 + 1);
  ASSERT_EQ(a.iterations.size(), b.iterations.size());
  for (size_t i = 0; i < a.iterations.size(); ++i) EXPECT_EQ(a.iterations[i].e_m, b.iterations[i].e_m);
}

// disturbance.cop_offset_std: the plant's realised force differs from that of a plant without it
// by -m r / b^2 (lateral, outward of the stance foot) with r constant over each SS phase, a fresh
// value for every footstep, nothing in DS or before OILC; the draws have the configured spread,
// are the same for one seed, and leave the touchdown impulses' own stream unchanged.
TEST(Simulator, RandomCopOffsetIsOneDrawPerFootstepHeldOverItsSingleSupport) {
  WalkParameters w;
  w.iterations = 400;
  const StepPlan plan(w);
  const double m = 77.5, b = w.b, dt = 0.01, std = 3e-3;
  ModelErrors errors;
  Disturbances base;
  base.touchdown_impulse_std = 0.5;
  Disturbances random = base;
  random.cop_offset_std = std;
  PointMassPlant a(m, b, w.gravity, plan.vrp_height(), errors, base, 7);
  PointMassPlant c(m, b, w.gravity, plan.vrp_height(), errors, random, 7);
  PointMassPlant c2(m, b, w.gravity, plan.vrp_height(), errors, random, 7);
  std::map<int, std::vector<double>> per_phase;  // SS phase -> r at each of its samples
  const Eigen::Vector3d commanded(0.0, 0.0, m * w.gravity);
  for (double t = 0.0; t < plan.end_time() - 1e-9; t += dt) {
    const Phase& ph = plan.phase_at(t);
    const ForceBreakdown fa = a.forces(t, dt, commanded, ph), fc = c.forces(t, dt, commanded, ph);
    EXPECT_EQ(fc.total, c2.forces(t, dt, commanded, ph).total);  // one seed, one sequence
    EXPECT_EQ(fa.external, fc.external);                         // the impulses are untouched
    const Eigen::Vector2d diff = (fc.contact - fa.contact).head<2>();
    if (ph.kind != PhaseKind::kSingleSupport || ph.iteration < 0) {
      EXPECT_EQ(diff.norm(), 0.0) << t;
      continue;
    }
    EXPECT_NEAR(diff.x(), 0.0, 1e-12);  // lateral only (heading 0)
    per_phase[ph.transition_index].push_back(-diff.y() * b * b / m * ph.side);
  }
  ASSERT_GT(per_phase.size(), 700u);
  double sum = 0.0, sum2 = 0.0;
  for (const auto& [phase, r] : per_phase) {
    for (double x : r) EXPECT_NEAR(x, r.front(), 1e-12) << "phase " << phase;
    sum += r.front();
    sum2 += r.front() * r.front();
  }
  const double k = static_cast<double>(per_phase.size());
  const double mean = sum / k, sd = std::sqrt(sum2 / k - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * std / std::sqrt(k));   // zero mean
  EXPECT_NEAR(sd, std, 4.0 * std / std::sqrt(2.0 * k));  // the configured spread
  // Consecutive footsteps are independent: their correlation is within noise of 0.
  double cross = 0.0, prev = 0.0;
  bool first = true;
  for (const auto& [phase, r] : per_phase) {
    if (!first) cross += prev * r.front();
    prev = r.front();
    first = false;
  }
  EXPECT_LT(std::abs(cross / (k - 1.0)) / (sd * sd), 4.0 / std::sqrt(k));
}

}  // namespace
}  // namespace oilc

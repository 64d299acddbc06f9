// The humanoid in DART (docs/humanoid.md): standing, walking, falling and learning.
#include <gtest/gtest.h>

#include <cmath>

#include "humanoid/humanoid_config.h"
#include "humanoid/humanoid_plant.h"
#include "humanoid/humanoid_simulation.h"
#include "model/dcm_controller.h"

namespace oilc::humanoid {
namespace {

// The robot of the humanoid keys' defaults (Atlas, its feet, box soles).
RobotDescription atlas() { return to_humanoid_settings(ParameterSet(humanoid_parameters())).robot; }

SimulationConfig walk(int iterations, bool learning) {
  SimulationConfig c;
  c.walk.iterations = iterations;
  c.walk.b = std::sqrt(kAtlasComHeight / c.walk.gravity);
  c.walk.stand_hold = 0.2;
  c.ilc_enabled = learning;
  c.measurement.kind = MeasurementKind::kForceSensor;
  return c;
}

HumanoidSettings nominal_robot() {
  HumanoidSettings h;
  h.robot = atlas();
  h.mass_errors = MassErrors::kNone;
  return h;
}

TEST(HumanoidPlant, StandingTheContactForcesCarryTheWeightAndEachCopLiesInItsSole) {
  SimulationConfig c = walk(1, false);
  const StepPlan plan(c.walk);
  HumanoidPlant plant(nominal_robot(), plan, c.dt_s, c.walk.gravity, c.disturbances, c.seed);
  const DcmController dcm{c.walk.b, c.kxi};
  const PlanSample standing = plan.evaluate(0.0);
  const double weight = plant.true_mass() * c.walk.gravity;
  for (int k = 0; k < 500; ++k) {  // 0.5 s of the start transfer's first part: standing still
    const double t = k * c.dt_s;
    const PointMassState s = plant.estimate();
    const Eigen::Vector3d vc = dcm.commanded_vrp(standing.vrp, standing.dcm, s.com + c.walk.b * s.velocity);
    const ForceBreakdown f =
        plant.advance(t, c.dt_s, dcm.commanded_force(plant.model_mass(), s.com, vc), plan.phase_at(0.0));
    if (k < 100) continue;  // the first contacts settle
    EXPECT_NEAR(f.contact.z(), weight, 0.01 * weight) << "t = " << t;
    for (int side = 0; side < 2; ++side) {
      const FootContact& fc = plant.contact(side);
      ASSERT_GT(fc.force.z(), 0.1 * weight) << "both feet carry load";
      // The CoP in the sole's rectangle, in the foot's frame.
      const Eigen::Isometry3d& foot = plant.robot().foot[side]->getWorldTransform();
      const Eigen::Vector3d local = foot.inverse() * fc.cop - plant.robot().sole[side].center;
      EXPECT_LE(std::abs(local.x()), 0.5 * plant.robot().sole[side].length + 1e-6);
      EXPECT_LE(std::abs(local.y()), 0.5 * plant.robot().sole[side].width + 1e-6);
    }
  }
  EXPECT_FALSE(plant.fall());
}

TEST(HumanoidWalk, WithoutLearningTheDcmTrackingErrorStaysBoundedOverAWalk) {
  const HumanoidRun run = simulate_humanoid(walk(1, false), nominal_robot());
  EXPECT_FALSE(run.simulation.fall);
  EXPECT_LT(run.simulation.max_dcm_error, 0.03);  // [m]
  ASSERT_EQ(run.simulation.iterations.size(), 1u);
  EXPECT_LT(run.simulation.iterations[0].e_m, 0.02);
}

TEST(HumanoidWalk, AFiveHundredNewtonPushIsDetectedAsAFall) {
  SimulationConfig c = walk(1, false);
  c.disturbances.force = {0.0, 500.0};
  c.disturbances.force_start = 0.3;
  const HumanoidRun run = simulate_humanoid(c, nominal_robot());
  ASSERT_TRUE(run.simulation.fall);
  EXPECT_GT(run.simulation.fall->time, 0.3);
  EXPECT_LT(run.simulation.fall->time, StepPlan(c.walk).end_time());
  EXPECT_NE(run.simulation.fall->cause.find("pelvis"), std::string::npos);
  EXPECT_NEAR(run.simulation.simulated_time, run.simulation.fall->time, 2 * c.dt_s);  // the run ended there
}

TEST(HumanoidWalk, TwoIdenticalRunsGiveIdenticalOutput) {
  SimulationConfig c = walk(1, true);
  c.walk.iterations = 1;
  SimulationOptions o;
  o.record_trajectory = true;
  HumanoidSettings h = nominal_robot();
  h.mass_errors = MassErrors::kTable;
  const SimulationResult a = simulate_humanoid(c, h, o).simulation, b = simulate_humanoid(c, h, o).simulation;
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t k = 0; k < a.trajectory.size(); ++k) {
    ASSERT_EQ(a.trajectory[k].v_m, b.trajectory[k].v_m) << k;
    ASSERT_EQ(a.trajectory[k].x, b.trajectory[k].x) << k;
  }
  EXPECT_EQ(a.iterations[0].e_m, b.iterations[0].e_m);
}

TEST(HumanoidWalk, TheTableA1RedistributionChangesTheUnlearnedErrorAtConstantTotalMass) {
  HumanoidSettings table = nominal_robot();
  table.mass_errors = MassErrors::kTable;
  const HumanoidRun with = simulate_humanoid(walk(1, false), table);
  const HumanoidRun without = simulate_humanoid(walk(1, false), nominal_robot());
  EXPECT_NEAR(with.robot_mass, without.robot_mass, 1e-9 * without.robot_mass);
  EXPECT_NEAR(with.simulation.robot_mass, without.simulation.robot_mass, 1e-9 * without.robot_mass);
  EXPECT_GT(with.mass_moved, 1.0);
  // The controller thinks the CoM is where the URDF puts it: the error changes (two runs of one
  // robot differ by exactly nothing, the previous test). On Atlas the change is small: the table
  // moves its CoM by about 2 mm (docs/humanoid.md).
  EXPECT_GT(std::abs(with.simulation.iterations[0].e_m - without.simulation.iterations[0].e_m), 1e-6);
  EXPECT_GT(std::abs(with.simulation.iterations[0].e_true - without.simulation.iterations[0].e_true), 1e-4);
}

TEST(HumanoidWalk, LearningLowersTheMeasuredVrpErrorAsInFigure44) {
  HumanoidSettings table = nominal_robot();
  table.mass_errors = MassErrors::kTable;
  const HumanoidRun run = simulate_humanoid(walk(3, true), table);
  ASSERT_FALSE(run.simulation.fall);
  ASSERT_EQ(run.simulation.iterations.size(), 3u);
  EXPECT_LT(run.simulation.iterations.back().e_m, 0.7 * run.simulation.iterations.front().e_m);
}

}  // namespace
}  // namespace oilc::humanoid

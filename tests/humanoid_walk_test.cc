// The humanoid in DART (docs/humanoid.md): standing, walking, falling and learning.
#include <gtest/gtest.h>

#include <cmath>

#include "humanoid/humanoid_config.h"
#include "humanoid/humanoid_plant.h"
#include "humanoid/humanoid_simulation.h"
#include "humanoid/whole_body_controller.h"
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

// The whole-body controller at the standing configuration, on a copy of the nominal robot.
struct Standing {
  SimulationConfig c = walk(1, false);
  StepPlan plan{c.walk};
  HumanoidPlant plant{nominal_robot(), plan, c.dt_s, c.walk.gravity, c.disturbances, c.seed};
  FootSchedule feet{plan, nominal_robot().step_height};

  WholeBodyTargets targets(const Eigen::Vector3d& force) const {
    WholeBodyTargets t;
    t.force = force;
    for (int s = 0; s < 2; ++s) t.feet[s] = feet.at(s, 0.0);
    return t;
  }
};

TEST(WholeBodyController, ThePlannedContactForceRealisesAHorizontalForceInEveryDirection) {
  // The friction pyramid of each corner spans both signs of both tangents: a horizontal force on
  // the CoM in any direction is within reach of two flat soles (50 N against a friction of
  // 0.5 times about 900 N of weight).
  Standing st;
  WholeBodyController ctl(clone_robot(st.plant.robot()), st.plant.standing());
  ctl.set_state(st.plant.standing(), Eigen::VectorXd::Zero(st.plant.standing().size()));
  const double weight = ctl.mass() * st.c.walk.gravity;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                   Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)}) {
    const WholeBodyTargets t = st.targets(50.0 * d);
    ASSERT_TRUE(t.feet[0].contact && t.feet[1].contact);
    const WholeBodyCommand& cmd = ctl.compute(t);
    EXPECT_NEAR(cmd.contact_force.dot(d), 50.0, 2.5) << d.transpose();
    EXPECT_NEAR(cmd.contact_force.z(), weight, 0.01 * weight) << d.transpose();
    EXPECT_FALSE(cmd.torque_limited);
  }
}

TEST(WholeBodyController, AStanceSoleThatMovesIsDampedToRest) {
  // The whole robot sliding forward at 0.1 m/s (a pure translation of the floating base, the
  // pelvis upright and unturned: its joint frame is the world's): each stance sole's planned
  // acceleration is -stance_damping times its velocity.
  Standing st;
  WholeBodyController ctl(clone_robot(st.plant.robot()), st.plant.standing());
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(st.plant.standing().size());
  dq[3] = 0.1;  // [m/s]
  ctl.set_state(st.plant.standing(), dq);
  const WholeBodyCommand& cmd = ctl.compute(st.targets(Eigen::Vector3d::Zero()));
  const dart::dynamics::Skeleton& sk = *ctl.model().skeleton;
  const double damping = WholeBodyGains{}.stance_damping;
  for (int side = 0; side < 2; ++side) {
    const Eigen::MatrixXd j = sk.getWorldJacobian(ctl.model().foot[side], ctl.model().sole[side].center);
    const Eigen::Vector3d v = (j * dq).tail<3>(), a = (j * cmd.acceleration).tail<3>();
    EXPECT_NEAR(v.x(), 0.1, 1e-12);
    EXPECT_LT((a + damping * v).norm(), 1e-6) << "side " << side << ": a = " << a.transpose();
  }
}

TEST(WholeBodyController, ClipsEachTorqueToItsLimitAndSaysSo) {
  Standing st;
  Robot small = clone_robot(st.plant.robot());
  const Eigen::VectorXd upper = small.skeleton->getForceUpperLimits(),
                        lower = small.skeleton->getForceLowerLimits();
  small.skeleton->setForceUpperLimits(1e-3 * upper);  // 1/1000 of Atlas's limits cannot hold it up
  small.skeleton->setForceLowerLimits(1e-3 * lower);
  WholeBodyController ctl(std::move(small), st.plant.standing());
  ctl.set_state(st.plant.standing(), Eigen::VectorXd::Zero(st.plant.standing().size()));
  const WholeBodyCommand& cmd = ctl.compute(st.targets(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(cmd.torque_limited);
  int at_limit = 0;
  for (Eigen::Index i = 6; i < cmd.torque.size(); ++i) {
    EXPECT_LE(cmd.torque[i], 1e-3 * upper[i]) << i;
    EXPECT_GE(cmd.torque[i], 1e-3 * lower[i]) << i;
    at_limit += cmd.torque[i] == 1e-3 * upper[i] || cmd.torque[i] == 1e-3 * lower[i];
  }
  EXPECT_GT(at_limit, 0);
}

TEST(HumanoidPlant, TheGroundPushesEachFootAtTheCentreOfPressureTheControllerPlanned) {
  // The torques ask the ground for the corner forces of the controller's plan; the contacts of
  // the simulation must realise them: each foot's force and CoP as planned. A constant forward
  // force on the CoM (40 N, no DCM feedback: its moment about the CoM moves the CoPs about 3 cm
  // off their soles' centres; the CoM moves 2 cm in the 0.3 s).
  Standing st;
  double gap = 0.0, offset = 0.0, force_gap = 0.0;
  int samples = 0;
  for (int k = 0; k < 300; ++k) {
    st.plant.advance(k * st.c.dt_s, st.c.dt_s, Eigen::Vector3d(40, 0, 0), st.plan.phase_at(0.0));
    if (k < 100) continue;  // the first contacts settle
    const WholeBodyCommand& cmd = st.plant.last_command();
    for (int side = 0; side < 2; ++side) {
      const Eigen::Isometry3d& foot = st.plant.robot().foot[side]->getWorldTransform();
      const Eigen::Vector3d centre = foot * st.plant.robot().sole[side].center;
      gap += (cmd.cop[side] - st.plant.contact(side).cop).head<2>().norm();
      offset += (cmd.cop[side] - centre).head<2>().norm();
      force_gap += (cmd.foot_force[side] - st.plant.contact(side).force).norm();
      ++samples;
    }
  }
  ASSERT_FALSE(st.plant.fall());
  gap /= samples;
  offset /= samples;
  force_gap /= samples;
  EXPECT_GT(offset, 0.01) << "the planned CoPs sit " << offset << " m from the soles' centres";
  EXPECT_LT(gap, 0.2 * offset) << "planned and realised CoP " << gap << " m apart, offset " << offset << " m";
  EXPECT_LT(force_gap, 20.0) << "planned and realised foot forces " << force_gap << " N apart";
}

TEST(HumanoidPlant, StandingThePelvisTurnsTowardsThePhasesHeading) {
  // The pelvis orientation task follows the heading of the phase; both feet stay where they
  // stand, so the hips' yaw joints turn the pelvis (part of the way: the posture task pulls back).
  for (const double heading : {0.1, -0.1}) {
    Standing st;
    const DcmController dcm{st.c.walk.b, st.c.kxi};
    const PlanSample standing = st.plan.evaluate(0.0);
    Phase phase = st.plan.phase_at(0.0);
    phase.heading = heading;
    for (int k = 0; k < 800; ++k) {
      const PointMassState s = st.plant.estimate();
      const Eigen::Vector3d vc =
          dcm.commanded_vrp(standing.vrp, standing.dcm, s.com + st.c.walk.b * s.velocity);
      st.plant.advance(k * st.c.dt_s, st.c.dt_s, dcm.commanded_force(st.plant.model_mass(), s.com, vc),
                       phase);
    }
    ASSERT_FALSE(st.plant.fall());
    const Eigen::Matrix3d r = st.plant.robot().skeleton->getRootBodyNode()->getWorldTransform().linear();
    const double yaw = std::atan2(r(1, 0), r(0, 0));
    EXPECT_GT(yaw / heading, 0.3) << "heading " << heading << ", pelvis yaw " << yaw;
    EXPECT_LT(yaw / heading, 1.05) << "heading " << heading << ", pelvis yaw " << yaw;
  }
}

TEST(HumanoidPlant, APushedRobotFallsWhenThePelvisTiltIsOverTheLimitInDegrees) {
  // Only the tilt can end this run (humanoid.fall_drop at its largest): the fall is reported at
  // the first sample whose pelvis tilt, the angle of its z axis from the vertical, is over 10 deg.
  Standing st;
  st.c.disturbances.force = {0.0, 500.0};
  st.c.disturbances.force_start = 0.1;
  HumanoidSettings h = nominal_robot();
  h.fall_drop = 2.0;
  h.fall_tilt = 10.0;
  HumanoidPlant plant(h, st.plan, st.c.dt_s, st.c.walk.gravity, st.c.disturbances, st.c.seed);
  const DcmController dcm{st.c.walk.b, st.c.kxi};
  const PlanSample standing = st.plan.evaluate(0.0);
  double previous = 0.0;
  for (int k = 0; k < 3000 && !plant.fall(); ++k) {
    const PointMassState s = plant.estimate();
    const Eigen::Vector3d vc =
        dcm.commanded_vrp(standing.vrp, standing.dcm, s.com + st.c.walk.b * s.velocity);
    plant.advance(k * st.c.dt_s, st.c.dt_s, dcm.commanded_force(plant.model_mass(), s.com, vc),
                  st.plan.phase_at(0.0));
    const Eigen::Vector3d z = plant.robot().skeleton->getRootBodyNode()->getWorldTransform().linear().col(2);
    const double tilt = std::atan2(z.head<2>().norm(), z.z()) * 180.0 / M_PI;
    if (plant.fall()) {
      EXPECT_GT(tilt, 10.0);
      EXPECT_LE(previous, 10.0);
      EXPECT_NE(plant.fall()->cause.find("tilted"), std::string::npos) << plant.fall()->cause;
    }
    previous = tilt;
  }
  ASSERT_TRUE(plant.fall());
}

// The robot's angular momentum about its CoM, from each link's inertia and motion [N m s].
Eigen::Vector3d centroidal_angular_momentum(const dart::dynamics::Skeleton& sk) {
  const Eigen::Vector3d com = sk.getCOM(), vcom = sk.getCOMLinearVelocity();
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < sk.getNumBodyNodes(); ++i) {
    const dart::dynamics::BodyNode* b = sk.getBodyNode(i);
    const Eigen::Matrix3d r = b->getWorldTransform().linear();
    const double m = b->getMass();
    l += r * b->getInertia().getMoment() * r.transpose() * b->getAngularVelocity() +
         m * (b->getCOM() - com).cross(b->getCOMLinearVelocity() - vcom);
  }
  return l;
}

TEST(HumanoidPlant, APushActsThroughTheCoMTheAngularMomentumChangesByTheContactMomentsAlone) {
  // Euler's law about the CoM: dL/dt is the moment of the contact forces (each foot's force at its
  // CoP; its x and y parts need nothing else) plus that of the push, which acts along a line
  // through the CoM and so has none (gravity has none either). A push applied anywhere else
  // (the pelvis origin, 0.1 to 0.2 m below the CoM) would add about 10 to 20 N m.
  Standing st;
  st.c.disturbances.force = {0.0, 100.0};
  st.c.disturbances.force_start = 0.2;
  HumanoidPlant plant(nominal_robot(), st.plan, st.c.dt_s, st.c.walk.gravity, st.c.disturbances, st.c.seed);
  const dart::dynamics::Skeleton& sk = *plant.robot().skeleton;
  const DcmController dcm{st.c.walk.b, st.c.kxi};
  const PlanSample standing = st.plan.evaluate(0.0);
  Eigen::Vector3d residual = Eigen::Vector3d::Zero(), moments = Eigen::Vector3d::Zero();
  int samples = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * st.c.dt_s;
    const PointMassState s = plant.estimate();
    const Eigen::Vector3d vc =
        dcm.commanded_vrp(standing.vrp, standing.dcm, s.com + st.c.walk.b * s.velocity);
    const Eigen::Vector3d l0 = centroidal_angular_momentum(sk), com0 = sk.getCOM();
    plant.advance(t, st.c.dt_s, dcm.commanded_force(plant.model_mass(), s.com, vc), st.plan.phase_at(0.0));
    if (t < 0.25) continue;  // the contacts settled, the push on
    const Eigen::Vector3d com = 0.5 * (com0 + sk.getCOM());
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int side = 0; side < 2; ++side)
      moment += (plant.contact(side).cop - com).cross(plant.contact(side).force);
    residual += (centroidal_angular_momentum(sk) - l0) / st.c.dt_s - moment;
    moments += moment.cwiseAbs();
    ++samples;
  }
  ASSERT_FALSE(plant.fall());
  residual /= samples;
  moments /= samples;
  EXPECT_LT(std::abs(residual.x()), 2.0) << "mean dL/dt - contact moment " << residual.transpose()
                                         << " N m; mean |contact moment| " << moments.transpose();
  EXPECT_LT(std::abs(residual.y()), 2.0) << residual.transpose();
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

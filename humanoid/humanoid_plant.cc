#include "humanoid/humanoid_plant.h"

#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/CollisionResult.hpp>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/constraint/ContactConstraint.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/ShapeNode.hpp>

#include <chrono>
#include <cmath>
#include <sstream>

#include "humanoid/mass_table.h"
#include "model/errors.h"

namespace oilc::humanoid {
namespace {

// The initial guess of the standing posture, by joint name where the robot has it (Atlas's
// names): knees bent so that the legs are away from their singular stretched pose, arms down
// beside the body instead of Atlas's zero pose (arms stretched sideways) [rad]. Other joints
// start at 0 (or the nearest limit).
struct JointGuess {
  const char* name;
  double angle;
};
constexpr JointGuess kStandingGuess[] = {
    {"l_leg_hpy", -0.45}, {"r_leg_hpy", -0.45}, {"l_leg_kny", 0.9}, {"r_leg_kny", 0.9}, {"l_leg_aky", -0.45},
    {"r_leg_aky", -0.45}, {"l_arm_shx", -1.3},  {"r_arm_shx", 1.3}, {"l_arm_elx", 0.4}, {"r_arm_elx", -0.4},
};

Eigen::VectorXd posture_guess(const dart::dynamics::Skeleton& sk) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sk.getNumDofs()));
  for (size_t i = 6; i < sk.getNumDofs(); ++i) {
    const dart::dynamics::DegreeOfFreedom* dof = sk.getDof(i);
    double a = 0.0;
    for (const JointGuess& g : kStandingGuess)
      if (dof->getName() == g.name) a = g.angle;
    q[static_cast<Eigen::Index>(i)] =
        std::clamp(a, dof->getPositionLowerLimit(), dof->getPositionUpperLimit());
  }
  return q;
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace

HumanoidPlant::HumanoidPlant(const HumanoidSettings& settings, const StepPlan& plan, double dt,
                             double gravity, const Disturbances& disturbances, unsigned seed)
    : settings_(settings),
      robot_(load_robot(settings.robot)),
      schedule_(plan, settings.step_height),
      external_(disturbances, seed) {
  require_positive("humanoid.fall_drop", settings.fall_drop, "m");
  require_in_range("humanoid.fall_tilt", settings.fall_tilt, 1.0, 90.0, "deg");
  require_in_range("humanoid.contact_cfm", settings.contact_cfm, 1e-9, 1.0);
  Robot model = clone_robot(robot_);  // the controller's: the URDF's masses
  if (settings.mass_errors != MassErrors::kNone) {
    const std::string key = settings.mass_table.empty() ? "humanoid.mass_errors" : "humanoid.mass_table";
    const std::map<std::string, double> table =
        settings.mass_table.empty() ? table_a1_masses(robot_) : read_mass_table(settings.mass_table);
    const double scale = settings.mass_errors == MassErrors::kScaled ? settings.mass_scale : 1.0;
    moved_ = apply_mass_table(robot_, table, scale,
                              settings.mass_errors == MassErrors::kScaled ? "humanoid.mass_scale" : key);
  }

  // Standing at the plan's start, with the controller's CoM where the plan has it.
  const Eigen::Vector3d feet[2] = {schedule_.initial(kLeft), schedule_.initial(kRight)};
  const Eigen::Vector3d com = plan.evaluate(0.0).com;
  model.skeleton->setGravity(Eigen::Vector3d(0, 0, -gravity));
  q0_ = standing_configuration(model, com, feet, posture_guess(*model.skeleton));
  controller_ = std::make_unique<WholeBodyController>(std::move(model), q0_, settings.gains);

  // DART keeps the contact parameters in static members: every plant sets its own.
  dart::constraint::ContactConstraint::setConstraintForceMixing(settings.contact_cfm);
  world_ = std::make_shared<dart::simulation::World>();
  world_->setGravity(Eigen::Vector3d(0, 0, -gravity));
  world_->setTimeStep(dt);
  world_->getConstraintSolver()->setCollisionDetector(dart::collision::DARTCollisionDetector::create());
  if (settings.robot.sole == SoleShape::kMesh) {
    // DART's own detector has no mesh contacts; FCL has.
    world_->getConstraintSolver()->setCollisionDetector(dart::collision::FCLCollisionDetector::create());
  }
  world_->addSkeleton(make_ground(settings.robot));
  robot_.skeleton->setPositions(q0_);
  robot_.skeleton->setVelocities(Eigen::VectorXd::Zero(q0_.size()));
  world_->addSkeleton(robot_.skeleton);
  standing_pelvis_height_ = robot_.skeleton->getRootBodyNode()->getWorldTransform().translation().z();
  controller_->set_state(q0_, Eigen::VectorXd::Zero(q0_.size()));
}

HumanoidPlant::~HumanoidPlant() = default;

PointMassState HumanoidPlant::estimate() const { return {controller_->com(), controller_->com_velocity()}; }
Eigen::Vector3d HumanoidPlant::true_com() const { return robot_.skeleton->getCOM(); }
double HumanoidPlant::true_mass() const { return robot_.mass; }
double HumanoidPlant::model_mass() const { return controller_->mass(); }

std::vector<LinkMass> HumanoidPlant::changed_masses() const {
  std::vector<LinkMass> out;
  const dart::dynamics::Skeleton& model = *controller_->model().skeleton;
  for (size_t i = 0; i < robot_.skeleton->getNumBodyNodes(); ++i) {
    const dart::dynamics::BodyNode* b = robot_.skeleton->getBodyNode(i);
    const double m = model.getBodyNode(i)->getMass();
    if (b->getMass() != m) out.push_back({b->getName(), m, b->getMass()});
  }
  return out;
}

ForceBreakdown HumanoidPlant::advance(double t, double /*dt*/, const Eigen::Vector3d& commanded,
                                      const Phase& phase) {
  WholeBodyTargets targets;
  targets.force = commanded;
  targets.heading = phase.heading;
  for (int s = 0; s < 2; ++s) targets.feet[s] = schedule_.at(s, t);
  const auto c0 = std::chrono::steady_clock::now();
  const WholeBodyCommand& cmd = controller_->compute(targets);
  const auto c1 = std::chrono::steady_clock::now();
  controller_seconds_ += std::chrono::duration<double>(c1 - c0).count();
  if (cmd.torque_limited) ++torque_limited_;
  dart::dynamics::Skeleton& sk = *robot_.skeleton;
  sk.setForces(cmd.torque);
  Eigen::Vector3d external = Eigen::Vector3d::Zero();
  external.head<2>() = external_.at(t, phase);
  if (external.squaredNorm() > 0.0) {
    // On the base, along a line through the whole robot's CoM: a push on the CoM, as for the
    // point mass, with no moment about it.
    sk.getRootBodyNode()->addExtForce(external, sk.getCOM(), false, false);
  }
  const auto s0 = std::chrono::steady_clock::now();
  world_->step();
  world_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  ++samples_;
  sk.clearExternalForces();
  read_contacts();
  controller_->set_state(sk.getPositions(), sk.getVelocities());
  check_fall(t + world_->getTimeStep());
  const Eigen::Vector3d contact = contact_[kLeft].force + contact_[kRight].force;
  return {contact, external, contact + external + robot_.mass * world_->getGravity()};
}

void HumanoidPlant::read_contacts() {
  Eigen::Vector3d moment[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int s = 0; s < 2; ++s) contact_[s] = FootContact{};
  const dart::collision::CollisionResult& res = world_->getLastCollisionResult();
  for (size_t i = 0; i < res.getNumContacts(); ++i) {
    const dart::collision::Contact& c = res.getContact(i);
    const auto* a = c.collisionObject1->getShapeFrame()->asShapeNode();
    const auto* b = c.collisionObject2->getShapeFrame()->asShapeNode();
    for (int s = 0; s < 2; ++s) {
      double sign = 0.0;  // the force on the foot: Contact::force acts on the first object's body
      if (a && a->getBodyNodePtr() == robot_.foot[s]) sign = 1.0;
      if (b && b->getBodyNodePtr() == robot_.foot[s]) sign = -1.0;
      if (sign == 0.0) continue;
      const Eigen::Vector3d f = sign * c.force;
      contact_[s].force += f;
      moment[s] += c.point * f.z();
      ++contact_[s].points;
    }
  }
  for (int s = 0; s < 2; ++s) {
    if (contact_[s].force.z() > 0.0) contact_[s].cop = moment[s] / contact_[s].force.z();
  }
}

void HumanoidPlant::check_fall(double t) {
  if (fall_) return;
  const Eigen::Isometry3d& base = robot_.skeleton->getRootBodyNode()->getWorldTransform();
  const double drop = standing_pelvis_height_ - base.translation().z();
  const double tilt = std::acos(std::clamp(base.linear()(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
  if (!std::isfinite(drop) || !std::isfinite(tilt)) {
    fall_ = Fall{t, "the robot's state is not finite"};
  } else if (drop > settings_.fall_drop) {
    fall_ = Fall{t, "the pelvis is " + fixed(drop, 3) + " m below its standing height (humanoid.fall_drop " +
                        fixed(settings_.fall_drop, 3) + " m)"};
  } else if (tilt > settings_.fall_tilt) {
    fall_ = Fall{t, "the pelvis is tilted " + fixed(tilt, 1) + " deg from upright (humanoid.fall_tilt " +
                        fixed(settings_.fall_tilt, 1) + " deg)"};
  }
}

}  // namespace oilc::humanoid

#include "humanoid/robot.h"

#include <dart/config.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include "model/errors.h"

namespace oilc::humanoid {
namespace {

using dart::dynamics::BodyNode;
using dart::dynamics::CollisionAspect;
using dart::dynamics::DynamicsAspect;
using dart::dynamics::ShapeNode;
using dart::dynamics::SkeletonPtr;

constexpr double kSoleBoxThickness = 0.02;  /**< [m] */
constexpr double kSoleSphereRadius = 0.005; /**< [m] */

// DART reports parse problems on std::cerr; they are kept and quoted in the error instead.
class CapturedStderr {
 public:
  CapturedStderr() : old_(std::cerr.rdbuf(text_.rdbuf())) {}
  ~CapturedStderr() { std::cerr.rdbuf(old_); }
  std::string first_line() const {
    std::string s = text_.str();
    const auto end = s.find('\n');
    s = s.substr(0, end);
    // Drop DART's colour codes and location prefix.
    std::string clean;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '\x1b') {
        while (i < s.size() && s[i] != 'm') ++i;
        continue;
      }
      clean += s[i];
    }
    return clean;
  }

 private:
  std::ostringstream text_;
  std::streambuf* old_;
};

void require_regular_file(const std::string& key, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (path.empty()) throw InputError(key, "needs a file name");
  if (ec || !fs::exists(st)) throw InputError(key, "'" + path + "' does not exist");
  if (!fs::is_regular_file(st)) throw InputError(key, "'" + path + "' is not a regular file");
}

SkeletonPtr parse_urdf(const std::string& key, const std::string& path) {
  require_regular_file(key, path);
  dart::utils::DartLoader loader;
  SkeletonPtr skel;
  std::string reason;
  {
    CapturedStderr captured;
    skel = loader.parseSkeleton(dart::common::Uri::createFromPath(std::filesystem::absolute(path).string()));
    reason = captured.first_line();
  }
  if (!skel) {
    throw InputError(
        key, "'" + path + "' could not be read as a URDF" + (reason.empty() ? "" : " (" + reason + ")"));
  }
  return skel;
}

// The bounding box of a body's collision geometry in the body frame; false without any.
bool collision_bounds(BodyNode* body, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo.setConstant(std::numeric_limits<double>::infinity());
  hi.setConstant(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (ShapeNode* sn : body->getShapeNodesWith<CollisionAspect>()) {
    const auto& box = sn->getShape()->getBoundingBox();
    const Eigen::Isometry3d t = sn->getRelativeTransform();
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? box.getMax().x() : box.getMin().x(),
                                   (c & 2) ? box.getMax().y() : box.getMin().y(),
                                   (c & 4) ? box.getMax().z() : box.getMin().z());
      const Eigen::Vector3d p = t * corner;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      any = true;
    }
  }
  return any && lo.allFinite() && hi.allFinite();
}

void add_contact_shape(BodyNode* foot, const dart::dynamics::ShapePtr& shape, const Eigen::Vector3d& at,
                       double friction) {
  ShapeNode* sn = foot->createShapeNodeWith<CollisionAspect, DynamicsAspect>(shape);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = at;
  sn->setRelativeTransform(t);
  sn->getDynamicsAspect()->setFrictionCoeff(friction);
}

}  // namespace

std::array<Eigen::Vector3d, 4> Sole::corners() const {
  const double hx = 0.5 * length, hy = 0.5 * width;
  return {center + Eigen::Vector3d(hx, hy, 0), center + Eigen::Vector3d(-hx, hy, 0),
          center + Eigen::Vector3d(-hx, -hy, 0), center + Eigen::Vector3d(hx, -hy, 0)};
}

std::string default_urdf() { return std::string(DART_DATA_GLOBAL_PATH) + "sdf/atlas/atlas_v3_no_head.urdf"; }

Robot load_robot(const RobotDescription& d) {
  Robot r;
  r.skeleton = parse_urdf("humanoid.urdf", d.urdf);
  if (!dynamic_cast<dart::dynamics::FreeJoint*>(r.skeleton->getRootJoint())) {
    throw InputError("humanoid.urdf",
                     "'" + d.urdf + "' has no floating base (its root is fixed to the world)");
  }
  const std::string keys[2] = {"humanoid.left_foot", "humanoid.right_foot"};
  const std::string names[2] = {d.left_foot, d.right_foot};
  if (d.left_foot == d.right_foot)
    throw InputError("humanoid.right_foot", "must differ from humanoid.left_foot");
  for (int s = 0; s < 2; ++s) {
    BodyNode* foot = r.skeleton->getBodyNode(names[s]);
    if (!foot) throw InputError(keys[s], "'" + d.urdf + "' has no link named '" + names[s] + "'");
    Eigen::Vector3d lo, hi;
    if (!collision_bounds(foot, lo, hi)) {
      throw InputError(keys[s], "link '" + names[s] + "' has no collision geometry to take its sole from");
    }
    r.foot[s] = foot;
    r.sole[s].center = Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z());
    r.sole[s].length = hi.x() - lo.x();
    r.sole[s].width = hi.y() - lo.y();
  }
  // Only the soles touch the ground.
  for (size_t i = 0; i < r.skeleton->getNumBodyNodes(); ++i) {
    BodyNode* b = r.skeleton->getBodyNode(i);
    const bool is_foot = b == r.foot[kLeft] || b == r.foot[kRight];
    if (d.sole == SoleShape::kMesh && is_foot) {
      for (ShapeNode* sn : b->getShapeNodesWith<CollisionAspect>()) {
        if (!sn->getDynamicsAspect()) sn->createDynamicsAspect();
        sn->getDynamicsAspect()->setFrictionCoeff(d.friction);
      }
      continue;
    }
    b->removeAllShapeNodesWith<CollisionAspect>();
  }
  for (int s = 0; s < 2 && d.sole != SoleShape::kMesh; ++s) {
    const Sole& sole = r.sole[s];
    if (d.sole == SoleShape::kBox) {
      add_contact_shape(r.foot[s],
                        std::make_shared<dart::dynamics::BoxShape>(
                            Eigen::Vector3d(sole.length, sole.width, kSoleBoxThickness)),
                        sole.center + Eigen::Vector3d(0, 0, 0.5 * kSoleBoxThickness), d.friction);
    } else {
      for (const Eigen::Vector3d& c : sole.corners()) {
        add_contact_shape(r.foot[s], std::make_shared<dart::dynamics::SphereShape>(kSoleSphereRadius),
                          c + Eigen::Vector3d(0, 0, kSoleSphereRadius), d.friction);
      }
    }
  }
  r.mass = r.skeleton->getMass();
  return r;
}

Robot clone_robot(const Robot& robot) {
  Robot c = robot;
  c.skeleton = robot.skeleton->cloneSkeleton();
  for (int s = 0; s < 2; ++s) c.foot[s] = c.skeleton->getBodyNode(robot.foot[s]->getName());
  return c;
}

dart::dynamics::SkeletonPtr make_ground(const RobotDescription& d) {
  namespace fs = std::filesystem;
  const fs::path candidate = fs::path(d.urdf).parent_path() / "ground.urdf";
  SkeletonPtr ground;
  std::error_code ec;
  if (fs::is_regular_file(candidate, ec)) {
    dart::utils::DartLoader loader;
    CapturedStderr quiet;
    ground = loader.parseSkeleton(dart::common::Uri::createFromPath(fs::absolute(candidate).string()));
  }
  if (ground && ground->getNumBodyNodes() == 1 && ground->getBodyNode(0)->getNumShapeNodes() > 0) {
    // DART's Atlas ground is a 25 m x 0.05 m x 25 m box about y = -0.95 m in a y-up world.
    BodyNode* body = ground->getBodyNode(0);
    Eigen::Vector3d lo, hi;
    collision_bounds(body, lo, hi);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // y up -> z up
    t.translation() = Eigen::Vector3d(0, 0, -hi.y());  // its top face at z = 0
    ground->getRootJoint()->setTransformFromParentBodyNode(t);
  } else {
    ground = dart::dynamics::Skeleton::create("ground");
    auto pair = ground->createJointAndBodyNodePair<dart::dynamics::WeldJoint>();
    auto box = std::make_shared<dart::dynamics::BoxShape>(Eigen::Vector3d(50, 50, 0.1));
    ShapeNode* sn = pair.second->createShapeNodeWith<CollisionAspect, DynamicsAspect>(box);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(0, 0, -0.05);
    sn->setRelativeTransform(t);
  }
  for (ShapeNode* sn : ground->getBodyNode(0)->getShapeNodesWith<CollisionAspect>()) {
    if (!sn->getDynamicsAspect()) sn->createDynamicsAspect();
    sn->getDynamicsAspect()->setFrictionCoeff(d.friction);
  }
  return ground;
}

}  // namespace oilc::humanoid

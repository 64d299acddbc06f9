#pragma once
// The multi-body robot of the humanoid plant (docs/humanoid.md): a floating-base skeleton read
// from a URDF by DART, its two feet, the sole of each foot as the contact geometry, and the
// ground. Two copies are made of every robot: the controller's model (the URDF as written) and
// the simulated robot (the same kinematics, its link masses redistributed by a mass table).
#include <Eigen/Core>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <string>

namespace oilc::humanoid {

/// The contact geometry of each sole.
///  box:    one thin box at the bottom of the foot's collision geometry (4 contact points on flat
///          ground; the default: about as fast as `points`, and a foot edge contact is found);
///  points: four small spheres at the sole's corners;
///  mesh:   the URDF's own collision meshes of the feet (mesh-box contacts; several times slower).
enum class SoleShape { kBox, kPoints, kMesh };

struct RobotDescription {
  std::string urdf;       /**< path of the URDF (humanoid.urdf) */
  std::string left_foot;  /**< link name of the left foot (humanoid.left_foot) */
  std::string right_foot; /**< link name of the right foot (humanoid.right_foot) */
  SoleShape sole = SoleShape::kBox;
  double friction = 0.8; /**< Coulomb friction of soles and ground [-] */
};

/// The sole of one foot, in the foot link's frame: a rectangle in the plane z = center.z().
struct Sole {
  Eigen::Vector3d center = Eigen::Vector3d::Zero(); /**< centre of the sole's bottom face [m] */
  double length = 0.0;                              /**< extent along the foot's x [m] */
  double width = 0.0;                               /**< extent along the foot's y [m] */
  /// The four corners of the bottom face, in the foot frame [m].
  std::array<Eigen::Vector3d, 4> corners() const;
};

enum Side { kLeft = 0, kRight = 1 };

struct Robot {
  dart::dynamics::SkeletonPtr skeleton;
  dart::dynamics::BodyNode* foot[2] = {nullptr, nullptr}; /**< kLeft, kRight */
  Sole sole[2];
  double mass = 0.0; /**< total mass [kg] */
};

/// Reads the robot. Every error is an InputError naming the key: `humanoid.urdf` (missing,
/// not a regular file, not a URDF, not a floating-base tree), `humanoid.left_foot` /
/// `humanoid.right_foot` (no such link, or a link without collision geometry to take the sole
/// from). The sole is the bottom face of the bounding box of the foot's collision geometry; the
/// other links' collision geometry is removed (only the soles touch the ground: the plant has no
/// self-collision and no hand or knee contacts, docs/humanoid.md).
Robot load_robot(const RobotDescription& description);

/// A copy of the robot with the same geometry and masses (the controller's model).
Robot clone_robot(const Robot& robot);

/// The ground of the URDF's folder if it has a `ground.urdf` (DART's Atlas data, made for a
/// y-up world, turned to z up), else a large box; its top face is the plane z = 0.
dart::dynamics::SkeletonPtr make_ground(const RobotDescription& description);

/// The default URDF: Atlas (atlas_v3_no_head.urdf) where Debian's dart-doc installs DART's data.
std::string default_urdf();

}  // namespace oilc::humanoid

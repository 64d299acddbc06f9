#pragma once
// Planar rotations about the vertical axis: R_Delta of (3.1), headings of the step plan, the
// frame of an iteration. The one implementation of a rotation in the toolkit.
#include <Eigen/Core>
#include <cmath>

namespace oilc {

/// R(angle) about z [rad], counter-clockwise.
inline Eigen::Matrix2d rotation(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

/// R(angle) v.
inline Eigen::Vector2d rotate_planar(double angle, const Eigen::Vector2d& v) { return rotation(angle) * v; }

}  // namespace oilc

#include "humanoid/whole_body_controller.h"

#include <dart/dynamics/Frame.hpp>
#include <dart/math/Geometry.hpp>

#include <Eigen/QR>
#include <cmath>

#include "humanoid/nnls.h"
#include "model/errors.h"

namespace oilc::humanoid {
namespace {

using dart::dynamics::Frame;

Eigen::Matrix3d yaw_rotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// [angular; linear] error of a body frame against a target, in the world: log(R_d R^T), p_d - p.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& actual, const Eigen::Vector3d& offset,
                                       const Eigen::Matrix3d& r_desired, const Eigen::Vector3d& p_desired) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = dart::math::logMap(Eigen::Matrix3d(r_desired * actual.linear().transpose()));
  e.tail<3>() = p_desired - actual * offset;
  return e;
}

}  // namespace

struct WholeBodyController::Work {
  Eigen::MatrixXd mass;
  Eigen::VectorXd bias;
  Eigen::VectorXd q, dq;
};

WholeBodyController::WholeBodyController(Robot model, const Eigen::VectorXd& q0, const WholeBodyGains& gains)
    : model_(std::move(model)), q0_(q0), gains_(gains), work_(std::make_unique<Work>()) {
  const auto n = static_cast<Eigen::Index>(model_.skeleton->getNumDofs());
  upper_ = model_.skeleton->getForceUpperLimits();
  lower_ = model_.skeleton->getForceLowerLimits();
  command_.torque = Eigen::VectorXd::Zero(n);
  work_->q = q0;
  work_->dq = Eigen::VectorXd::Zero(n);
}

WholeBodyController::~WholeBodyController() = default;

void WholeBodyController::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  work_->q = q;
  work_->dq = dq;
  model_.skeleton->setPositions(q);
  model_.skeleton->setVelocities(dq);
}

Eigen::Vector3d WholeBodyController::com() const { return model_.skeleton->getCOM(); }
Eigen::Vector3d WholeBodyController::com_velocity() const { return model_.skeleton->getCOMLinearVelocity(); }

const WholeBodyCommand& WholeBodyController::compute(const WholeBodyTargets& targets) {
  dart::dynamics::Skeleton& sk = *model_.skeleton;
  const auto n = static_cast<Eigen::Index>(sk.getNumDofs());
  const Eigen::VectorXd& q = work_->q;
  const Eigen::VectorXd& dq = work_->dq;
  const WholeBodyGains& g = gains_;
  const Eigen::MatrixXd& mass = sk.getMassMatrix();
  const Eigen::VectorXd& bias = sk.getCoriolisAndGravityForces();
  dart::dynamics::BodyNode* pelvis = sk.getRootBodyNode();

  // Contact forces: lambda >= 0 on the friction pyramid edges of each stance sole's corners.
  // b_lambda = J_c^T G maps them to generalised forces, c_lambda to the total force.
  std::vector<int> stance;
  for (int s = 0; s < 2; ++s)
    if (targets.feet[s].contact) stance.push_back(s);
  const auto p = static_cast<Eigen::Index>(stance.size());
  const Eigen::Index m = 16 * p;                                 // 4 corners x 4 edges per sole
  Eigen::MatrixXd b_lambda(n, m), c_lambda(3, m), points(3, m);  // points: each column's corner
  Eigen::MatrixXd js(6 * p, n);
  Eigen::VectorXd as(6 * p);
  for (Eigen::Index k = 0; k < p; ++k) {
    const int s = stance[static_cast<size_t>(k)];
    const Eigen::Vector3d& offset = model_.sole[s].center;
    const Eigen::MatrixXd j = sk.getWorldJacobian(model_.foot[s], offset);  // [angular; linear]
    const Eigen::MatrixXd dj = sk.getJacobianClassicDeriv(model_.foot[s], offset, Frame::World());
    js.middleRows(6 * k, 6) = j;
    as.segment(6 * k, 6) = -dj * dq - g.stance_damping * (j * dq);
    const Eigen::Isometry3d& t = model_.foot[s]->getWorldTransform();
    const Eigen::Vector3d tx = t.linear().col(0), ty = t.linear().col(1), nz = t.linear().col(2);
    const Eigen::Vector3d edges[4] = {
        (nz + g.friction * tx).normalized(), (nz - g.friction * tx).normalized(),
        (nz + g.friction * ty).normalized(), (nz - g.friction * ty).normalized()};
    const Eigen::Vector3d centre = t * offset;
    Eigen::Index col = 16 * k;
    for (const Eigen::Vector3d& corner : model_.sole[s].corners()) {
      const Eigen::Vector3d r = t * corner - centre;
      for (const Eigen::Vector3d& u : edges) {
        // A force u at the corner: moment r x u about the sole centre, force u.
        Eigen::Matrix<double, 6, 1> w;
        w << r.cross(u), u;
        b_lambda.col(col) = j.transpose() * w;
        c_lambda.col(col) = u;
        points.col(col) = t * corner;
        ++col;
      }
    }
  }

  // Equality constraints eliminated: stance soles J_s qdd = a_s by qdd = x_s + N_s z; the
  // floating-base rows M_b qdd + h_b = B_b lambda by z = K^+ (B_b lambda - g0) + N_K y, K = M_b N_s.
  Eigen::VectorXd x_s = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd n_s = Eigen::MatrixXd::Identity(n, n);
  if (p > 0) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(js.transpose());
    const Eigen::MatrixXd qfull = qr.householderQ();
    const Eigen::MatrixXd r = qr.matrixQR().topRows(6 * p).triangularView<Eigen::Upper>();
    x_s = qfull.leftCols(6 * p) * r.transpose().triangularView<Eigen::Lower>().solve(as);
    n_s = qfull.rightCols(n - 6 * p);
  }
  const Eigen::MatrixXd k_mat = mass.topRows(6) * n_s;  // 6 x r
  const Eigen::Index rdim = n_s.cols();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qk(k_mat.transpose());
  const Eigen::MatrixXd uk = qk.householderQ();
  const Eigen::MatrixXd rk = qk.matrixQR().topRows(6).triangularView<Eigen::Upper>();
  // K^+ v = U1 R^-T v.
  auto k_pinv = [&](const Eigen::MatrixXd& v) -> Eigen::MatrixXd {
    return uk.leftCols(6) * rk.transpose().triangularView<Eigen::Lower>().solve(v);
  };
  const Eigen::VectorXd g0 = bias.head(6) + mass.topRows(6) * x_s;
  const Eigen::VectorXd x0 = x_s - n_s * k_pinv(g0);
  const Eigen::MatrixXd x_lambda = n_s * k_pinv(b_lambda.topRows(6));
  const Eigen::MatrixXd x_y = n_s * uk.rightCols(rdim - 6);

  // Tasks A qdd ~ b on the accelerations.
  std::vector<std::pair<Eigen::MatrixXd, Eigen::VectorXd>> tasks;
  for (int s = 0; s < 2; ++s) {
    if (targets.feet[s].contact) continue;
    const FootMotion& fm = targets.feet[s];
    const Eigen::Vector3d& offset = model_.sole[s].center;
    const Eigen::MatrixXd j = sk.getWorldJacobian(model_.foot[s], offset);
    const Eigen::MatrixXd dj = sk.getJacobianClassicDeriv(model_.foot[s], offset, Frame::World());
    const Eigen::Matrix<double, 6, 1> e =
        pose_error(model_.foot[s]->getWorldTransform(), offset, yaw_rotation(fm.yaw), fm.position);
    Eigen::Matrix<double, 6, 1> v_d, a_d;
    v_d << 0, 0, fm.yaw_rate, fm.velocity;
    a_d << 0, 0, fm.yaw_acceleration, fm.acceleration;
    const Eigen::Matrix<double, 6, 1> a_star = a_d + g.swing_stiffness * e + g.swing_damping * (v_d - j * dq);
    tasks.emplace_back(g.swing_weight * j, g.swing_weight * (a_star - dj * dq));
  }
  {
    const Eigen::MatrixXd j = sk.getWorldJacobian(pelvis).topRows<3>();
    const Eigen::MatrixXd dj =
        sk.getJacobianClassicDeriv(pelvis, Eigen::Vector3d::Zero(), Frame::World()).topRows<3>();
    const Eigen::Vector3d e = dart::math::logMap(
        Eigen::Matrix3d(yaw_rotation(targets.heading) * pelvis->getWorldTransform().linear().transpose()));
    const Eigen::Vector3d alpha = g.orientation_stiffness * e - g.orientation_damping * (j * dq);
    tasks.emplace_back(g.orientation_weight * j, g.orientation_weight * (alpha - dj * dq));
  }
  {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n - 6, n);
    a.rightCols(n - 6).setIdentity();
    const Eigen::VectorXd b =
        g.posture_stiffness * (q0_.tail(n - 6) - q.tail(n - 6)) - g.posture_damping * dq.tail(n - 6);
    tasks.emplace_back(g.posture_weight * a, g.posture_weight * b);
  }
  tasks.emplace_back(std::sqrt(g.regularisation) * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n));
  Eigen::Index rows = 0;
  for (const auto& t : tasks) rows += t.first.rows();
  Eigen::MatrixXd a(rows, n);
  Eigen::VectorXd b(rows);
  rows = 0;
  for (const auto& t : tasks) {
    a.middleRows(rows, t.first.rows()) = t.first;
    b.segment(rows, t.first.rows()) = t.second;
    rows += t.first.rows();
  }

  // The free accelerations y minimised in closed form: the residual A (x0 + X_l l + X_y y) - b
  // projected off the range of A X_y.
  const Eigen::MatrixXd a_y = a * x_y;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qy(a_y);
  const Eigen::MatrixXd qy1 = qy.householderQ() * Eigen::MatrixXd::Identity(rows, a_y.cols());
  Eigen::MatrixXd a_l = a * x_lambda;
  Eigen::VectorXd r0 = a * x0 - b;
  a_l -= qy1 * (qy1.transpose() * a_l);
  r0 -= qy1 * (qy1.transpose() * r0);

  // The reduced problem in lambda: min |A_l l + r0|^2 + w_F^2 |(C l - F_d) / m|^2 + eps |l|^2, l >= 0.
  const Eigen::Vector3d force_d = targets.force - model_.mass * sk.getGravity();
  const double wf = g.force_weight / model_.mass;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
  if (m > 0) {
    Eigen::MatrixXd h = a_l.transpose() * a_l + wf * wf * c_lambda.transpose() * c_lambda;
    h.diagonal().array() += g.force_regularisation * wf * wf;
    const Eigen::VectorXd c = -a_l.transpose() * r0 + wf * wf * c_lambda.transpose() * force_d;
    lambda = non_negative_least_squares(h, c);
  }
  // Back to the accelerations: y for this lambda, then qdd.
  const Eigen::VectorXd y = qy.solve(-(a * (x0 + x_lambda * lambda) - b));
  const Eigen::VectorXd qdd = x0 + x_lambda * lambda + x_y * y;

  // Joint torques from the model's dynamics, clipped to the limits.
  command_.acceleration = qdd;
  command_.contact_force = c_lambda * lambda;
  for (int s = 0; s < 2; ++s) command_.foot_force[s] = command_.cop[s] = Eigen::Vector3d::Zero();
  for (Eigen::Index k = 0; k < p; ++k) {
    const int s = stance[static_cast<size_t>(k)];
    const auto cols = Eigen::seqN(16 * k, 16);
    command_.foot_force[s] = c_lambda(Eigen::all, cols) * lambda(cols);
    const Eigen::VectorXd normal = c_lambda(2, cols).transpose().cwiseProduct(lambda(cols));
    if (command_.foot_force[s].z() > 0.0) command_.cop[s] = points(Eigen::all, cols) * normal / normal.sum();
  }
  command_.torque = mass * qdd + bias - b_lambda * lambda;
  command_.torque.head(6).setZero();
  command_.torque_limited = false;
  for (Eigen::Index i = 6; i < n; ++i) {
    const double t = std::clamp(command_.torque[i], lower_[i], upper_[i]);
    command_.torque_limited = command_.torque_limited || t != command_.torque[i];
    command_.torque[i] = t;
  }
  return command_;
}

Eigen::VectorXd standing_configuration(Robot& model, const Eigen::Vector3d& com,
                                       const Eigen::Vector3d feet[2], const Eigen::VectorXd& posture) {
  dart::dynamics::Skeleton& sk = *model.skeleton;
  const auto n = static_cast<Eigen::Index>(sk.getNumDofs());
  Eigen::VectorXd q = posture;
  q.head(6).setZero();
  sk.setPositions(q);
  sk.setVelocities(Eigen::VectorXd::Zero(n));
  // Start with the soles near the ground, then let Gauss-Newton place everything.
  const double lowest = std::min((model.foot[kLeft]->getWorldTransform() * model.sole[kLeft].center).z(),
                                 (model.foot[kRight]->getWorldTransform() * model.sole[kRight].center).z());
  q[5] -= lowest;
  sk.setPositions(q);
  // The feet, the CoM and the pelvis orientation exactly; the posture in their null space.
  constexpr double kDamping = 1e-10;
  constexpr double kPostureGain = 0.2;  // share of the posture error removed per step [-]
  double err = 0.0;
  for (int it = 0; it < 200; ++it) {
    Eigen::MatrixXd j(18, n);
    Eigen::VectorXd e(18);
    for (int s = 0; s < 2; ++s) {
      j.middleRows(6 * s, 6) = sk.getWorldJacobian(model.foot[s], model.sole[s].center);
      e.segment<6>(6 * s) = pose_error(model.foot[s]->getWorldTransform(), model.sole[s].center,
                                       Eigen::Matrix3d::Identity(), feet[s]);
    }
    j.middleRows(12, 3) = sk.getCOMLinearJacobian();
    e.segment<3>(12) = com - sk.getCOM();
    j.middleRows(15, 3) = sk.getWorldJacobian(sk.getRootBodyNode()).topRows<3>();
    e.segment<3>(15) =
        dart::math::logMap(Eigen::Matrix3d(sk.getRootBodyNode()->getWorldTransform().linear().transpose()));
    err = e.cwiseAbs().maxCoeff();
    if (err < 1e-10) break;
    const Eigen::MatrixXd pinv =
        j.transpose() * (j * j.transpose() + kDamping * Eigen::MatrixXd::Identity(18, 18))
                            .ldlt()
                            .solve(Eigen::MatrixXd::Identity(18, 18));
    Eigen::VectorXd posture_step = Eigen::VectorXd::Zero(n);
    posture_step.tail(n - 6) = kPostureGain * (posture.tail(n - 6) - sk.getPositions().tail(n - 6));
    const Eigen::VectorXd step = pinv * e + (posture_step - pinv * (j * posture_step));
    sk.setVelocities(step);
    sk.integratePositions(1.0);
    sk.setVelocities(Eigen::VectorXd::Zero(n));
  }
  if (!(err < 1e-4)) {
    // Out of the robot's reach: the CoM height b^2 g (model.b) or feet that cannot carry it.
    throw InputError("model.b", "the robot cannot stand with its CoM at " + std::to_string(com.z()) +
                                    " m above the soles (b^2 g; the task residual is " + std::to_string(err) +
                                    " in m and rad): give a b the robot's legs reach, or check "
                                    "humanoid.urdf, humanoid.left_foot and humanoid.right_foot");
  }
  return sk.getPositions();
}

}  // namespace oilc::humanoid

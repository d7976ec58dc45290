#include "kinematics/jacobians.hpp"

#include "kinematics/forward_kinematics.hpp"

#include <cmath>

namespace smoothsim::kinematics {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace

JointJacobian jointJacobian(const RobotModel& model, const JointVector& q) {
  // Joint i turns frames i..6 about z_{i-1} through o_{i-1} (A_i starts with Rz(q_i)):
  //   v_i = z_{i-1} × (p − o_{i-1}),  ω_i = z_{i-1}    (all in the world frame).
  const auto frames = worldJointFrames(model, q);
  const Eigen::Vector3d p = frames[kNumJoints] * model.flange_T_tool.translation();
  JointJacobian J;
  for (int i = 0; i < kNumJoints; ++i) {
    const Pose& f = frames[static_cast<std::size_t>(i)];
    const Eigen::Vector3d z = f.linear().col(2);
    J.block<3, 1>(0, i) = z.cross(p - f.translation());
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

PositionParamJacobian positionParameterJacobian(const RobotModel& model, const JointVector& q) {
  // A_i = Rz(q+θ0)·Tz(d)·Tx(a)·Rx(α)·Ry(β) with frame i-1 = F (world): each parameter is a screw
  // motion of everything distal, so ∂p is an axis (translation) or axis × lever (rotation):
  //   Δθ: z_F × (p − o_F)          Δd: z_F
  //   Δa: x'                         Δα: x' × (p − o_i)     x' = R_F·Rz(q+θ0)·e_x (= x_i before Ry)
  //   Δβ: y_i × (p − o_i)            y_i = R_F·Rz·Rx(α)·e_y (Ry(β) leaves y unchanged)
  // o_i = o_F + d·z_F + a·x' is the origin of frame i (Rx, Ry add no translation).
  const auto frames = worldJointFrames(model, q);
  const Eigen::Vector3d p = frames[kNumJoints] * model.flange_T_tool.translation();
  PositionParamJacobian J = PositionParamJacobian::Zero();
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint& joint = model.joints[static_cast<std::size_t>(i)];
    const Pose& f = frames[static_cast<std::size_t>(i)];
    const Pose& next = frames[static_cast<std::size_t>(i) + 1];
    const Eigen::Vector3d z = f.linear().col(2);
    const double theta = q[i] + joint.theta0_rad;
    const Eigen::Vector3d x_prime =
        f.linear() * Eigen::Vector3d(std::cos(theta), std::sin(theta), 0.0);
    const Eigen::Vector3d y_next = next.linear().col(1);
    const Eigen::Vector3d lever_prev = p - f.translation();
    const Eigen::Vector3d lever_next = p - next.translation();
    J.col(param::kAlpha + i) = x_prime.cross(lever_next);
    J.col(param::kA + i) = x_prime;
    J.col(param::kD + i) = z;
    J.col(param::kTheta + i) = z.cross(lever_prev);
    J.col(param::kBeta + i) = y_next.cross(lever_next);
  }
  // world_T_base' = world_T_base·Trans(δp)·Rot(δφ): p' = R_wb(δp + (I + [δφ]×) b) + t_wb, with b
  // the tool point in the base frame, so ∂p/∂δp = R_wb and ∂p/∂δφ = −R_wb·[b]×.
  const Eigen::Matrix3d r_wb = model.world_T_base.linear();
  const Eigen::Vector3d b = model.world_T_base.inverse() * p;
  J.block<3, 3>(0, param::kBaseTranslation) = r_wb;
  J.block<3, 3>(0, param::kBaseRotation) = -r_wb * skew(b);
  // flange_T_tool'.translation() += δt: ∂p/∂δt = R_world_flange.
  J.block<3, 3>(0, param::kToolTranslation) = frames[kNumJoints].linear();
  return J;
}

}  // namespace smoothsim::kinematics

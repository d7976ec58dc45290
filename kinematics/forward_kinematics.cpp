#include "kinematics/forward_kinematics.hpp"

#include <cmath>

namespace smoothsim::kinematics {

Pose jointTransform(const Joint& joint, double q_rad) {
  // Rz(θ)·Tz(d)·Tx(a)·Rx(α) written out (standard DH), then ·Ry(β) on the right (Hayati).
  const double theta = q_rad + joint.theta0_rad;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(joint.alpha_rad), sa = std::sin(joint.alpha_rad);
  Eigen::Matrix3d r;
  r << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,   //
      0.0, sa, ca;
  if (joint.beta_rad != 0.0) {
    const double cb = std::cos(joint.beta_rad), sb = std::sin(joint.beta_rad);
    Eigen::Matrix3d ry;
    ry << cb, 0.0, sb,  //
        0.0, 1.0, 0.0,  //
        -sb, 0.0, cb;
    r = r * ry;
  }
  Pose a = Pose::Identity();
  a.linear() = r;
  a.translation() << joint.a_m * ct, joint.a_m * st, joint.d_m;
  return a;
}

ForwardKinematics forwardKinematics(const RobotModel& model, const JointVector& q) {
  ForwardKinematics fk;
  fk.base_T_flange = Pose::Identity();
  for (int i = 0; i < kNumJoints; ++i) {
    fk.base_T_flange = fk.base_T_flange * jointTransform(model.joints[static_cast<std::size_t>(i)], q[i]);
  }
  fk.world_T_tool = model.world_T_base * fk.base_T_flange * model.flange_T_tool;
  return fk;
}

Pose toolPose(const RobotModel& model, const JointVector& q) {
  return forwardKinematics(model, q).world_T_tool;
}

Eigen::Vector3d toolPosition(const RobotModel& model, const JointVector& q) {
  // Back to front: p = A_1(A_2(…A_6(t))) needs only matrix–vector products.
  Eigen::Vector3d p = model.flange_T_tool.translation();
  for (int i = kNumJoints - 1; i >= 0; --i) {
    p = jointTransform(model.joints[static_cast<std::size_t>(i)], q[i]) * p;
  }
  return model.world_T_base * p;
}

std::array<Pose, kNumJoints + 1> jointFrames(const RobotModel& model, const JointVector& q) {
  std::array<Pose, kNumJoints + 1> frames;
  frames[0] = Pose::Identity();
  for (std::size_t i = 0; i < kNumJoints; ++i) {
    frames[i + 1] = frames[i] * jointTransform(model.joints[i], q[static_cast<int>(i)]);
  }
  return frames;
}

std::array<Pose, kNumJoints + 1> worldJointFrames(const RobotModel& model, const JointVector& q) {
  std::array<Pose, kNumJoints + 1> frames = jointFrames(model, q);
  for (Pose& f : frames) f = model.world_T_base * f;
  return frames;
}

}  // namespace smoothsim::kinematics

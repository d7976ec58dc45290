#pragma once
// Forward kinematics of the generalised DH chain (paper eq. 3–4 with the Hayati extension).

#include "kinematics/robot_model.hpp"

#include <array>

namespace smoothsim::kinematics {

/// A_i(q) of one joint: Rz(q + θ0)·Tz(d)·Tx(a)·Rx(α)·Ry(β).
Pose jointTransform(const Joint& joint, double q_rad);

struct ForwardKinematics {
  Pose base_T_flange;  ///< A_1 ··· A_6
  Pose world_T_tool;   ///< world_T_base · base_T_flange · flange_T_tool
};

/// Both poses at joint angles q [rad]. Does not check joint limits.
ForwardKinematics forwardKinematics(const RobotModel& model, const JointVector& q);

/// world_T_tool only (the common case).
Pose toolPose(const RobotModel& model, const JointVector& q);

/// world_T_tool · 0, the tool-point position [m] only (cheaper: matrix–vector products).
Eigen::Vector3d toolPosition(const RobotModel& model, const JointVector& q);

/// base_T_i for i = 0..6 (frame 0 = base = identity, frame 6 = flange), for Jacobians and
/// gravity torques.
std::array<Pose, kNumJoints + 1> jointFrames(const RobotModel& model, const JointVector& q);

/// world_T_i = world_T_base · base_T_i for i = 0..6 (frame 0 = world_T_base).
std::array<Pose, kNumJoints + 1> worldJointFrames(const RobotModel& model, const JointVector& q);

}  // namespace smoothsim::kinematics

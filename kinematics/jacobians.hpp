#pragma once
// Analytic Jacobians (not finite differences). Tests compare them against central differences.

#include "kinematics/parameters.hpp"
#include "kinematics/robot_model.hpp"

namespace smoothsim::kinematics {

using JointJacobian = Eigen::Matrix<double, 6, kNumJoints>;
using PositionParamJacobian = Eigen::Matrix<double, 3, kNumParams>;

/// Geometric Jacobian of world_T_tool w.r.t. q: rows [v (3); ω (3)] in the world frame, v the
/// velocity of the tool origin [m/rad], ω the angular velocity [rad/rad].
JointJacobian jointJacobian(const RobotModel& model, const JointVector& q);

/// J_position_params: ∂p/∂δ at δ = 0 of the tool position p = world_T_tool(perturbed(model, δ), q)
/// · 0, for every entry of the parameter layout of parameters.hpp (3 × 39) [m/rad or m/m].
PositionParamJacobian positionParameterJacobian(const RobotModel& model, const JointVector& q);

}  // namespace smoothsim::kinematics

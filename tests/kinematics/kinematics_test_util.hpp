#pragma once
// Shared helpers of the kinematics tests: seeded random configurations and perturbed models.

#include "kinematics/parameters.hpp"
#include "kinematics/robot_model.hpp"

#include <random>

namespace smoothsim::kinematics::testing {

/// Uniform joint angles inside the model's limits, shrunk by `margin_rad` on each side.
inline JointVector randomJoints(const RobotModel& model, std::mt19937& rng, double margin_rad = 0.0) {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint& j = model.joints[static_cast<std::size_t>(i)];
    std::uniform_real_distribution<double> u(j.q_min_rad + margin_rad, j.q_max_rad - margin_rad);
    q[i] = u(rng);
  }
  return q;
}

/// Geometric errors of calibration size (≈ 1 mm, ≈ 0.1°) on every DH entry, β on the Hayati joint,
/// a base offset of ~ 0.1 m / a few degrees, a tool offset of ~ 0.1 m.
inline ParamVector randomErrors(const RobotModel& model, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  ParamVector delta = ParamVector::Zero();
  for (int i = 0; i < kNumJoints; ++i) {
    delta[param::kAlpha + i] = 2e-3 * n(rng);
    delta[param::kA + i] = 1e-3 * n(rng);
    delta[param::kD + i] = 1e-3 * n(rng);
    delta[param::kTheta + i] = 2e-3 * n(rng);
    if (model.joints[static_cast<std::size_t>(i)].hayati) delta[param::kBeta + i] = 2e-3 * n(rng);
  }
  for (int k = 0; k < 3; ++k) {
    delta[param::kBaseTranslation + k] = 0.1 * n(rng);
    delta[param::kBaseRotation + k] = 0.05 * n(rng);
    delta[param::kToolTranslation + k] = 0.05 * n(rng);
  }
  return delta;
}

/// A perturbed TX200-like model with nonzero β, a moved base and an offset, tilted tool.
inline RobotModel perturbedModel(const RobotModel& nominal, std::mt19937& rng) {
  RobotModel model = perturbed(nominal, randomErrors(nominal, rng));
  model.flange_T_tool.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).matrix();
  return model;
}

/// Rotation vector of a·bᵀ (the rotation taking b to a, world frame) [rad].
inline Eigen::Vector3d rotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::AngleAxisd aa(a * b.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace smoothsim::kinematics::testing

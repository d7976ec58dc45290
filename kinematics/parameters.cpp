#include "kinematics/parameters.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::kinematics {

std::string parameterName(int i) {
  if (i < 0 || i >= kNumParams) {
    throw std::invalid_argument(
        fmt::format("parameterName: index {} outside [0, {})", i, kNumParams));
  }
  static constexpr const char* kJointGroups[] = {"dalpha", "da", "dd", "dtheta", "dbeta"};
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  if (i < param::kBaseTranslation) {
    const int group = i / kNumJoints;
    return fmt::format("{}{}_{}", kJointGroups[group], i % kNumJoints + 1,
                       isLengthParameter(i) ? "m" : "rad");
  }
  if (i < param::kBaseRotation) return fmt::format("base_t{}_m", kAxes[i - param::kBaseTranslation]);
  if (i < param::kToolTranslation) {
    return fmt::format("base_r{}_rad", kAxes[i - param::kBaseRotation]);
  }
  return fmt::format("tool_t{}_m", kAxes[i - param::kToolTranslation]);
}

bool isLengthParameter(int i) {
  if (i < 0 || i >= kNumParams) {
    throw std::invalid_argument(
        fmt::format("isLengthParameter: index {} outside [0, {})", i, kNumParams));
  }
  return (i >= param::kA && i < param::kTheta) ||
         (i >= param::kBaseTranslation && i < param::kBaseRotation) ||
         i >= param::kToolTranslation;
}

RobotModel perturbed(const RobotModel& model, const ParamVector& delta) {
  RobotModel out = model;
  for (int i = 0; i < kNumJoints; ++i) {
    Joint& j = out.joints[static_cast<std::size_t>(i)];
    j.alpha_rad += delta[param::kAlpha + i];
    j.a_m += delta[param::kA + i];
    j.d_m += delta[param::kD + i];
    j.theta0_rad += delta[param::kTheta + i];
    j.beta_rad += delta[param::kBeta + i];
  }
  const Eigen::Vector3d dp = delta.segment<3>(param::kBaseTranslation);
  const Eigen::Vector3d dphi = delta.segment<3>(param::kBaseRotation);
  const double angle = dphi.norm();
  Pose base_correction = Pose::Identity();
  base_correction.translation() = dp;
  if (angle > 0.0) base_correction.linear() = Eigen::AngleAxisd(angle, dphi / angle).matrix();
  out.world_T_base = model.world_T_base * base_correction;
  out.flange_T_tool.translation() += delta.segment<3>(param::kToolTranslation);
  return out;
}

}  // namespace smoothsim::kinematics

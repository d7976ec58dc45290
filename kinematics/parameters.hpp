#pragma once
// The geometric parameter-deviation vector δ shared by kinematics, calibration and toolpath.

#include "kinematics/robot_model.hpp"

#include <string>

namespace smoothsim::kinematics {

/// Layout of δ (39 entries). The first 24 follow paper eq. 5:
///   [ 0, 6)  Δα_1..6 [rad]     [ 6,12)  Δa_1..6 [m]     [12,18)  Δd_1..6 [m]
///   [18,24)  Δθ_1..6 [rad]  (added to θ0_i)
///   [24,30)  Δβ_1..6 [rad]  (Hayati tilts; only meaningful where Joint::hayati)
///   [30,33)  base translation δp [m] and [33,36) base rotation vector δφ [rad]:
///            world_T_base' = world_T_base · Translation(δp) · AngleAxis(δφ)
///   [36,39)  tool translation δt [m]: flange_T_tool'.translation() += δt (flange frame)
inline constexpr int kNumParams = 39;
using ParamVector = Eigen::Matrix<double, kNumParams, 1>;

namespace param {
inline constexpr int kAlpha = 0;
inline constexpr int kA = 6;
inline constexpr int kD = 12;
inline constexpr int kTheta = 18;
inline constexpr int kBeta = 24;
inline constexpr int kBaseTranslation = 30;
inline constexpr int kBaseRotation = 33;
inline constexpr int kToolTranslation = 36;
}  // namespace param

/// Short name of entry i with its unit, e.g. "dalpha1_rad", "da2_m", "base_tx_m", "tool_tz_m".
std::string parameterName(int i);

/// True for entries measured in metres (a, d, base/tool translations); false for radians.
bool isLengthParameter(int i);

/// The model with every parameter moved by δ: G' = G + δ (DH values, β, base, tool as above).
/// Note the paper's eq. 13 writes the identified model as G* = G − x with x = G − G_true; the
/// calibration module applies that sign when it builds identified models.
RobotModel perturbed(const RobotModel& model, const ParamVector& delta);

}  // namespace smoothsim::kinematics

#pragma once
// The 6R robot model value type (DESIGN.md §4.1). Immutable by convention: algorithms take it by
// const reference; an identified or perturbed model is a new value (see parameters.hpp).

#include <Eigen/Geometry>

#include <array>
#include <string>

namespace smoothsim::kinematics {

inline constexpr int kNumJoints = 6;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;  ///< joint angles q [rad]
using Pose = Eigen::Isometry3d;                             ///< rigid transform a_T_b [m]

/// One revolute joint in generalised standard DH with an optional Hayati tilt:
///   A_i(q_i) = Rz(q_i + θ0_i) · Tz(d_i) · Tx(a_i) · Rx(α_i) · Ry(β_i)      (paper eq. 4 when β = 0)
/// `hayati` marks the joint whose axis is nearly parallel to the next one (TX200/IRB120 joint 2):
/// there β is a meaningful parameter and d is not (Hayati & Mirmirani 1985); elsewhere β stays 0.
struct Joint {
  double a_m = 0.0;          ///< link length a_i [m]
  double alpha_rad = 0.0;    ///< link twist α_i [rad]
  double d_m = 0.0;          ///< link offset d_i [m]
  double theta0_rad = 0.0;   ///< joint-angle offset θ0_i [rad] (DH θ_i = q_i + θ0_i)
  double beta_rad = 0.0;     ///< Hayati tilt β_i about the new y axis [rad]
  bool hayati = false;       ///< β is the parameter of this joint instead of d (parallel axes)
  double q_min_rad = -M_PI;  ///< lower joint limit [rad]
  double q_max_rad = M_PI;   ///< upper joint limit [rad]
};

/// A serial 6R arm: joints, the base in the world (or tracker) frame, the tool on the flange.
struct RobotModel {
  std::string name;                                ///< e.g. "tx200"
  std::array<Joint, kNumJoints> joints;            ///< joint 1 (base) .. joint 6 (flange)
  Pose world_T_base = Pose::Identity();            ///< robot base in the world frame
  Pose flange_T_tool = Pose::Identity();           ///< tool centre point on the flange

  /// True when every q_i lies in [q_min_rad, q_max_rad] (inclusive, with `tolerance_rad`).
  [[nodiscard]] bool withinLimits(const JointVector& q, double tolerance_rad = 1e-12) const;
};

/// Stäubli TX200, nominal (DESIGN.md §4.1): a = (250, 950, 0, 0, 0, 0) mm,
/// α = (−90, 0, 90, −90, 90, 0)°, d = (642, 0, 0, 800, 0, 194) mm, θ0 = (0, −90, 90, 0, 0, 0)°;
/// limits J1 ±180, J2 ±120, J3 −140/+145, J4 ±270, J5 ±120, J6 ±270 °. Joint 2 is Hayati.
/// world_T_base and flange_T_tool are identities. Zero pose: flange at (250, 0, 2586) mm.
RobotModel tx200();

/// ABB IRB120, nominal (DESIGN.md §4.1): a = (0, 270, 70, 0, 0, 0) mm,
/// α = (−90, 0, −90, 90, −90, 0)°, d = (290, 0, 0, 302, 0, 72) mm, θ0 = (0, −90, 0, 0, 0, 180)°;
/// limits from the ABB product specification. Joint 2 is Hayati. Identity frames.
RobotModel irb120();

/// Preset by name ("tx200", "irb120"); throws std::invalid_argument listing the known names.
RobotModel robotByName(const std::string& name);

}  // namespace smoothsim::kinematics

#pragma once
// The error-perturbed "true" robot (DESIGN.md §1, §4.1): geometric errors (a RobotModel) plus
// non-geometric effects DH cannot absorb. Toolpath executes on it; calibration fills it.

#include "kinematics/robot_model.hpp"

#include <array>
#include <functional>
#include <vector>

namespace smoothsim::kinematics {

/// Lumped-mass gravity model and joint compliance: each joint j deflects by
/// Δq_j = compliance_j · τ_j(q), τ_j the gravity torque about axis j of every mass distal to it.
struct GravityCompliance {
  std::array<double, kNumJoints> link_mass_kg{};         ///< mass of link i (moves with joint i)
  /// centre of mass of link i in frame i [m]; explicitly zeroed (Eigen leaves vectors unset)
  std::array<Eigen::Vector3d, kNumJoints> link_com_m{
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double payload_kg = 0.0;                               ///< mass at the tool point
  Eigen::Vector3d gravity_base_m_s2{0.0, 0.0, -9.80665};  ///< gravity in the base frame
  std::array<double, kNumJoints> compliance_rad_per_Nm{};  ///< 0 = rigid joint
};

/// One harmonic of a periodic transmission (gear) error: Δq_j += amplitude·sin(harmonic·q_j + phase).
struct GearHarmonic {
  double amplitude_rad = 0.0;
  double harmonic = 1.0;  ///< cycles per joint revolution
  double phase_rad = 0.0;
};

struct PerturbedRobot {
  RobotModel geometric;                                    ///< nominal + geometric errors
  GravityCompliance compliance;                            ///< gravity-driven joint deflection
  std::array<std::vector<GearHarmonic>, kNumJoints> gear;  ///< per-joint periodic errors
  /// Any further joint-space deflection Δq(q) of the commanded angles q, added after the gear and
  /// compliance terms, e.g. the compliance and joint-gain terms of an identified model file
  /// (calibration::deflectedJoints(model, q) − q, experiments/lib/robot_setup.hpp). Empty
  /// (default): none.
  std::function<JointVector(const JointVector&)> joint_deflection;
};

/// True when `robot` has a non-geometric term (gear, compliance or joint_deflection), i.e.
/// effectiveJointAngles() may differ from the commanded angles.
bool hasJointErrors(const PerturbedRobot& robot);

/// The commanded angles q whose effective angles effectiveJointAngles(robot, q) are `q_effective`:
/// the fixed point of q ← q_effective − Δq(q), from q = q_effective, until the step is below
/// `tolerance_rad` (∞-norm) or after `max_iterations`; it converges when the deflection's
/// joint-space Jacobian has a norm below 1 (compliance, gains and gear errors of a real arm: ~1e-3).
/// `q_effective` itself when the robot has no joint errors. The caller checks the residual.
JointVector commandedJointAngles(const PerturbedRobot& robot, const JointVector& q_effective,
                                 double tolerance_rad = 1e-15, int max_iterations = 100);

/// Gravity torque τ_j [N·m] about each joint axis at q for the lumped masses (geometric model).
JointVector gravityTorques(const RobotModel& model,
                           const GravityCompliance& compliance,
                           const JointVector& q);

/// The joint angles the arm really has when commanded q: q + gear(q) + compliance·τ(q).
JointVector effectiveJointAngles(const PerturbedRobot& robot, const JointVector& q);

/// world_T_tool the true robot reaches when commanded q.
Pose toolPose(const PerturbedRobot& robot, const JointVector& q);

/// A PerturbedRobot without errors: geometric = model, no compliance, no gear errors.
PerturbedRobot exactRobot(const RobotModel& model);

}  // namespace smoothsim::kinematics

#include "kinematics/perturbed_robot.hpp"

#include "kinematics/forward_kinematics.hpp"

#include <cmath>

namespace smoothsim::kinematics {

JointVector gravityTorques(const RobotModel& model,
                           const GravityCompliance& compliance,
                           const JointVector& q) {
  // τ_j = z_{j-1} · Σ_{i ≥ j} (c_i − o_{j-1}) × m_i·g   (base frame; link i moves with joint i,
  // the payload with the tool point). Positive τ_j turns joint j in its positive sense.
  const auto frames = jointFrames(model, q);
  std::array<Eigen::Vector3d, kNumJoints> com_base;
  for (std::size_t i = 0; i < kNumJoints; ++i) com_base[i] = frames[i + 1] * compliance.link_com_m[i];
  const Eigen::Vector3d payload_base = frames[kNumJoints] * model.flange_T_tool.translation();
  const Eigen::Vector3d& g = compliance.gravity_base_m_s2;

  JointVector tau = JointVector::Zero();
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d& o = frames[j].translation();
    Eigen::Vector3d moment = (payload_base - o).cross(compliance.payload_kg * g);
    for (std::size_t i = j; i < kNumJoints; ++i) {
      moment += (com_base[i] - o).cross(compliance.link_mass_kg[i] * g);
    }
    tau[static_cast<int>(j)] = frames[j].linear().col(2).dot(moment);
  }
  return tau;
}

JointVector effectiveJointAngles(const PerturbedRobot& robot, const JointVector& q) {
  JointVector q_eff = q;
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int jj = static_cast<int>(j);
    for (const GearHarmonic& h : robot.gear[j]) {
      q_eff[jj] += h.amplitude_rad * std::sin(h.harmonic * q[jj] + h.phase_rad);
    }
  }
  bool compliant = false;
  for (double c : robot.compliance.compliance_rad_per_Nm) compliant = compliant || c != 0.0;
  if (compliant) {
    const JointVector tau = gravityTorques(robot.geometric, robot.compliance, q);
    for (std::size_t j = 0; j < kNumJoints; ++j) {
      const int jj = static_cast<int>(j);
      q_eff[jj] += robot.compliance.compliance_rad_per_Nm[j] * tau[jj];
    }
  }
  if (robot.joint_deflection) q_eff += robot.joint_deflection(q);
  return q_eff;
}

bool hasJointErrors(const PerturbedRobot& robot) {
  bool any = static_cast<bool>(robot.joint_deflection);
  for (const auto& harmonics : robot.gear) any = any || !harmonics.empty();
  for (double c : robot.compliance.compliance_rad_per_Nm) any = any || c != 0.0;
  return any;
}

JointVector commandedJointAngles(const PerturbedRobot& robot, const JointVector& q_effective,
                                 double tolerance_rad, int max_iterations) {
  JointVector q = q_effective;
  if (!hasJointErrors(robot)) return q;
  for (int k = 0; k < max_iterations; ++k) {
    const JointVector next = q_effective - (effectiveJointAngles(robot, q) - q);
    const double step = (next - q).cwiseAbs().maxCoeff();
    q = next;
    if (!(step > tolerance_rad)) break;
  }
  return q;
}

Pose toolPose(const PerturbedRobot& robot, const JointVector& q) {
  return toolPose(robot.geometric, effectiveJointAngles(robot, q));
}

PerturbedRobot exactRobot(const RobotModel& model) {
  PerturbedRobot robot;
  robot.geometric = model;
  return robot;
}

}  // namespace smoothsim::kinematics

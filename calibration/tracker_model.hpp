#pragma once
// The identified model of a robot measured by a laser tracker (DESIGN.md §6): the kinematics in the
// tracker frame, one centre per reflector (SMR) on the flange, and optional gravity-driven joint
// compliance. This is what `smoothsim calibrate` writes and every other command reads
// (calibration/io/model_file.hpp), and what evaluation predicts from.
//
// Compliance model (non-geometric, DESIGN.md §4.1): joints 2 and 3 of a vertical 6R arm carry the
// gravity torque of everything distal; with joint stiffness k_j the joint deflects by
// Δq_j = τ_j(q)/k_j. We lump the distal masses at the elbow (origin of frame 2, the end of the
// upper arm) and at the wrist centre (origin of frame 4) and absorb the unknown masses and
// stiffnesses into three coefficients [rad/m]:
//   Δq_2 = c_0·h_2(o_2) + c_1·h_2(o_4),      Δq_3 = c_2·h_3(o_4),
//   h_j(c) = z_{j−1} · ((c − o_{j−1}) × ĝ)    (the moment arm [m] about joint axis j of a unit
//                                              weight at c; ĝ = −z of the robot base)
// evaluated on the nominal kinematics at the commanded joints. The upper-arm mass and the forearm
// mass in front of the elbow both fall on these shapes (h_2 at the middle of the upper arm is half
// h_2(o_2)), so the three terms span the lumped-mass gravity torques of J2 and J3 of any mass
// distribution along the arm, up to the small wrist/tool offsets. Positive Δq is the positive
// joint sense, as kinematics::GravityCompliance (Δq_j = compliance_j·τ_j).
//
// Joint gains (non-geometric, optional): a transmission-ratio / encoder-scale error makes the real
// joint angle (1 + g_j)·q_j, i.e. Δq_j = g_j·q_j (dimensionless g_j, q_j the controller's angle
// from its zero). On the IRB120 data set the J1 gain is the largest non-gravity effect.

#include "calibration/measurement.hpp"
#include "kinematics/robot_model.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace smoothsim::calibration {

inline constexpr int kNumComplianceTerms = 3;
using ComplianceCoefficients = std::array<double, kNumComplianceTerms>;  ///< c_0..c_2 [rad/m]

inline constexpr int kNumGainTerms = kinematics::kNumJoints;

/// "c2_elbow_rad_per_m", "c2_wrist_rad_per_m", "c3_wrist_rad_per_m".
std::string complianceTermName(int k);

/// "gain1", …, "gain6" (dimensionless, Δq_j = g_j·q_j).
std::string gainTermName(int j);

/// ∂Δq/∂c at commanded q (6 × 3) [m]: column k is the joint-space shape of term k (rows 1 and 2,
/// i.e. joints 2 and 3, are the only non-zero ones). Uses `nominal`'s joints only.
Eigen::Matrix<double, kinematics::kNumJoints, kNumComplianceTerms> complianceBasis(
    const kinematics::RobotModel& nominal, const kinematics::JointVector& q);

struct TrackerModel {
  /// The nominal robot (preset), identity frames: defines the compliance basis and what the
  /// identified errors are relative to.
  kinematics::RobotModel nominal;
  /// Identified kinematics: DH (+ Hayati β) with world_T_base = tracker_T_base and
  /// flange_T_tool = reflector 0.
  kinematics::RobotModel identified;
  /// Reflector centres in the flange frame [m]; entry 0 equals identified.flange_T_tool.translation().
  std::vector<Eigen::Vector3d> flange_p_smr_m;
  bool has_compliance = false;
  ComplianceCoefficients compliance_rad_per_m{};  ///< zero without compliance
  bool has_joint_gain = false;
  kinematics::JointVector joint_gain = kinematics::JointVector::Zero();  ///< g_j, zero without
};

/// The joint angles the arm really has at commanded q: q + B(q)·c + g∘q (q without terms).
kinematics::JointVector deflectedJoints(const TrackerModel& model, const kinematics::JointVector& q);

/// Predicted centre of reflector `reflector` in the tracker frame at commanded q [m]. Throws
/// std::invalid_argument for a reflector index the model does not have.
Eigen::Vector3d predictReflector(const TrackerModel& model, const kinematics::JointVector& q,
                                 int reflector);

/// ‖prediction − measurement‖ per measurement [m].
std::vector<double> predictionErrors(const TrackerModel& model, const MeasurementSet& measurements);

}  // namespace smoothsim::calibration

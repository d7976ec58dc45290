#include "calibration/tracker_model.hpp"

#include "kinematics/forward_kinematics.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::calibration {
namespace km = kinematics;

std::string complianceTermName(int k) {
  static constexpr const char* kNames[kNumComplianceTerms] = {
      "c2_elbow_rad_per_m", "c2_wrist_rad_per_m", "c3_wrist_rad_per_m"};
  if (k < 0 || k >= kNumComplianceTerms) {
    throw std::invalid_argument(
        fmt::format("complianceTermName: index {} outside [0, {})", k, kNumComplianceTerms));
  }
  return kNames[k];
}

std::string gainTermName(int j) {
  if (j < 0 || j >= kNumGainTerms) {
    throw std::invalid_argument(fmt::format("gainTermName: index {} outside [0, {})", j, kNumGainTerms));
  }
  return fmt::format("gain{}", j + 1);
}

Eigen::Matrix<double, km::kNumJoints, kNumComplianceTerms> complianceBasis(
    const km::RobotModel& nominal, const km::JointVector& q) {
  km::RobotModel chain = nominal;
  chain.world_T_base = km::Pose::Identity();
  const auto frames = km::jointFrames(chain, q);
  const Eigen::Vector3d down(0.0, 0.0, -1.0);
  // h_j(c) = z_{j−1}·((c − o_{j−1}) × ĝ); joint j (1-based) turns about frame j−1.
  auto arm = [&](int joint, const Eigen::Vector3d& c) {
    const km::Pose& f = frames[static_cast<std::size_t>(joint - 1)];
    return f.linear().col(2).dot((c - f.translation()).cross(down));
  };
  const Eigen::Vector3d elbow = frames[2].translation();
  const Eigen::Vector3d wrist = frames[4].translation();
  Eigen::Matrix<double, km::kNumJoints, kNumComplianceTerms> B =
      Eigen::Matrix<double, km::kNumJoints, kNumComplianceTerms>::Zero();
  B(1, 0) = arm(2, elbow);
  B(1, 1) = arm(2, wrist);
  B(2, 2) = arm(3, wrist);
  return B;
}

km::JointVector deflectedJoints(const TrackerModel& model, const km::JointVector& q) {
  km::JointVector out = q;
  if (model.has_compliance) {
    const Eigen::Map<const Eigen::Vector3d> c(model.compliance_rad_per_m.data());
    out += complianceBasis(model.nominal, q) * c;
  }
  if (model.has_joint_gain) out += model.joint_gain.cwiseProduct(q);
  return out;
}

Eigen::Vector3d predictReflector(const TrackerModel& model, const km::JointVector& q, int reflector) {
  if (reflector < 0 || reflector >= static_cast<int>(model.flange_p_smr_m.size())) {
    throw std::invalid_argument(fmt::format(
        "predictReflector: reflector index {} but the model has {} reflector(s)", reflector,
        model.flange_p_smr_m.size()));
  }
  const km::ForwardKinematics fk = km::forwardKinematics(model.identified, deflectedJoints(model, q));
  return model.identified.world_T_base *
         (fk.base_T_flange * model.flange_p_smr_m[static_cast<std::size_t>(reflector)]);
}

std::vector<double> predictionErrors(const TrackerModel& model, const MeasurementSet& measurements) {
  std::vector<double> e(measurements.size());
  for (std::size_t i = 0; i < measurements.size(); ++i) {
    e[i] = (predictReflector(model, measurements[i].q_rad, measurements[i].reflector) -
            measurements[i].tracker_p_smr_m)
               .norm();
  }
  return e;
}

}  // namespace smoothsim::calibration

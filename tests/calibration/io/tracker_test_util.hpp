#pragma once
// Synthetic tracker data generated through a known model (tests only).
#include "common/random.hpp"
#include "calibration/tracker_model.hpp"
#include "kinematics/parameters.hpp"

#include <vector>

namespace smoothsim::calibration::test {

/// DESIGN.md §6 frames: base at (3002, 349, −616) mm, xyz Euler (−148.4, 0.6, −0.19)°; reflectors
/// near the real ones.
inline TrackerModel trueModel(int reflectors, bool dh_errors, bool joint_terms) {
  TrackerModel m;
  m.nominal = kinematics::irb120();
  kinematics::ParamVector delta = kinematics::ParamVector::Zero();
  if (dh_errors) {
    common::Rng rng(7);
    for (int i = 0; i < 30; ++i) delta[i] = (kinematics::isLengthParameter(i) ? 0.3e-3 : 0.6e-3) * rng.normal();
  }
  m.identified = kinematics::perturbed(m.nominal, delta);
  const double d = M_PI / 180.0;
  m.identified.world_T_base = kinematics::Pose::Identity();
  m.identified.world_T_base.translation() = Eigen::Vector3d(3.002, 0.349, -0.616);
  m.identified.world_T_base.linear() = (Eigen::AngleAxisd(-148.4 * d, Eigen::Vector3d::UnitX()) *
                                        Eigen::AngleAxisd(0.6 * d, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(-0.19 * d, Eigen::Vector3d::UnitZ())).matrix();
  const std::vector<Eigen::Vector3d> smr = {{-0.31e-3, -2.86e-3, 123.9e-3}, {75e-3, 92e-3, 212e-3}, {150e-3, 0.0, 120e-3}};
  m.flange_p_smr_m.assign(smr.begin(), smr.begin() + reflectors);
  m.identified.flange_T_tool.translation() = m.flange_p_smr_m[0];
  if (joint_terms) {
    m.has_compliance = true;
    m.compliance_rad_per_m = {2e-3, 4e-3, 6e-3};
    m.has_joint_gain = true;
    m.joint_gain << 3e-4, -2e-4, 1e-4, 2e-4, -3e-4, 1e-4;
  }
  return m;
}

/// `poses` random joint vectors (inside ±limits·0.8), every reflector measured at each, noise
/// σ [m] per coordinate.
inline MeasurementSet measure(const TrackerModel& m, int poses, std::uint64_t seed, double sigma_m = 0.0) {
  common::Rng rng(seed);
  MeasurementSet out;
  for (int p = 0; p < poses; ++p) {
    kinematics::JointVector q;
    for (int j = 0; j < kinematics::kNumJoints; ++j) {
      const auto& joint = m.nominal.joints[static_cast<std::size_t>(j)];
      q[j] = 0.8 * rng.uniform(std::max(joint.q_min_rad, -2.5), std::min(joint.q_max_rad, 2.5));
    }
    for (int r = 0; r < static_cast<int>(m.flange_p_smr_m.size()); ++r) {
      Measurement meas;
      meas.q_rad = q;
      meas.reflector = r;
      meas.tracker_p_smr_m = predictReflector(m, q, r);
      for (int k = 0; k < 3; ++k) meas.tracker_p_smr_m[k] += sigma_m * rng.normal();
      out.push_back(meas);
    }
  }
  return out;
}

}  // namespace smoothsim::calibration::test

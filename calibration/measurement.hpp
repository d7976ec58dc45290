#pragma once
// Laser-tracker measurements of a robot (paper §2, eq. 2): commanded joints and the measured
// reflector (SMR) centre in the tracker frame.

#include "kinematics/robot_model.hpp"

#include <vector>

namespace smoothsim::calibration {

/// One pose: the joint angles the controller reports (teach pendant, Q_n of the paper) and the
/// SMR centre the tracker measured there (P_LT of the paper, tracker frame {L}).
struct Measurement {
  kinematics::JointVector q_rad = kinematics::JointVector::Zero();  ///< commanded joints [rad]
  Eigen::Vector3d tracker_p_smr_m = Eigen::Vector3d::Zero();         ///< measured SMR centre [m]
  int reflector = 0;  ///< index of the SMR (into TrackerModel::flange_p_smr_m); 0 with one SMR
};

using MeasurementSet = std::vector<Measurement>;

}  // namespace smoothsim::calibration

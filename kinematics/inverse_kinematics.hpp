#pragma once
// Inverse kinematics: closed form for spherical-wrist models (all branches), damped least squares
// for any model (perturbed or identified), seeded from the closed form. Failures are results.

#include "kinematics/robot_model.hpp"

#include <string>
#include <vector>

namespace smoothsim::kinematics {

/// True when axes 4, 5, 6 meet in one point and the model is the closed-form family this file
/// solves (α of a standard 6R arm with a_4 = a_5 = a_6 = 0, d_5 = 0, β = 0), within `tolerance`.
bool hasSphericalWrist(const RobotModel& model, double tolerance = 1e-12);

/// Every closed-form solution (up to 8: shoulder × elbow × wrist) of world_T_tool(q) = target,
/// each mapped into the joint limits where a 2π shift allows; solutions outside the limits are
/// dropped. Empty when unreachable. Throws std::invalid_argument if !hasSphericalWrist(model).
std::vector<JointVector> closedFormIk(const RobotModel& model, const Pose& world_T_tool);

struct IkOptions {
  int max_iterations = 100;              ///< DLS iterations, ≥ 1 (our choice: converges in < 10)
  double position_tolerance_m = 1e-12;   ///< stop when ‖Δp‖ below [m], > 0
  double orientation_tolerance_rad = 1e-12;  ///< stop when ‖Δφ‖ below [rad], > 0
  /// DLS damping λ² [m²], ≥ 0 (Wampler 1986 style): the initial value, then Levenberg's rule
  /// (×10 after a rejected step, ÷10 after an accepted one).
  double damping = 1e-6;
  /// Accepted final residuals: the result is kSuccess only below these (FK(IK(X)) = X checks).
  double accept_position_m = 1e-9;
  double accept_orientation_rad = 1e-9;
  bool IsValid(std::string* error) const;
};

enum class IkStatus { kSuccess, kUnreachable, kJointLimits, kNotConverged };

struct IkResult {
  IkStatus status = IkStatus::kNotConverged;
  std::string message;            ///< why, when not kSuccess
  JointVector q = JointVector::Zero();
  int iterations = 0;             ///< DLS iterations used, all seeds (0: pure closed form)
  double position_error_m = 0;    ///< ‖p(q) − p_target‖
  double orientation_error_rad = 0;
  [[nodiscard]] bool ok() const { return status == IkStatus::kSuccess; }
};

/// The solution nearest to q_reference (joint-space distance) that respects the limits. Exact
/// closed form for spherical-wrist models; otherwise DLS from the closed form of the model's
/// nearest spherical-wrist approximation. Limits are never silently clamped: a target reachable
/// only outside them is kJointLimits.
IkResult inverseKinematics(const RobotModel& model,
                           const Pose& world_T_tool,
                           const JointVector& q_reference,
                           const IkOptions& options = {});

}  // namespace smoothsim::kinematics

#pragma once
// Execution of a path through the robot, with and without compensation (paper §4.1, DESIGN.md
// §4.1 and §4.3). The controller cannot be changed: it always solves IK on its own (nominal)
// model. The true robot (a kinematics::PerturbedRobot) moves by its own geometry, compliance and
// gear errors when given those joint angles.
//
//   before compensation (BC):  q = IK_nominal(X_target)              → X_actual = FK_true(q)
//   compensated with model M:  q* = IK_M(X_target), X_c = FK_nominal(q*),
//                              q = IK_nominal(X_c)  (= q* up to IK precision) → FK_true(q)
//
// Each IK starts from the previous point's solution (continuity along the path). All models share
// one world frame; toolpath never sees how M was identified (DESIGN.md §1).

#include "kinematics/inverse_kinematics.hpp"
#include "kinematics/perturbed_robot.hpp"
#include "kinematics/robot_model.hpp"
#include "toolpath/path.hpp"
#include "toolpath/placement.hpp"

#include <string>
#include <vector>

namespace smoothsim::toolpath {

struct ExecutionOptions {
  /// Settings of every IK solve (controller and identified model); kinematics defaults.
  kinematics::IkOptions ik;
  /// Reference posture for the first dwell point [rad]: the IK solution nearest to it is taken.
  /// Default (0, 30, 90, 0, 60, 0)°: TX200 elbow up, wrist not flipped, tool down in front of the
  /// robot (the posture a programmer teaches for a bench part).
  kinematics::JointVector q_reference_start = defaultReferencePosture();
  bool IsValid(std::string* error) const;
  static kinematics::JointVector defaultReferencePosture();
};

/// One dwell point as executed.
struct ExecutedPoint {
  kinematics::Pose world_T_target = kinematics::Pose::Identity();     ///< what the path asks for
  kinematics::Pose world_T_commanded = kinematics::Pose::Identity();  ///< sent to the controller
  kinematics::Pose world_T_actual = kinematics::Pose::Identity();     ///< reached by the true robot
  kinematics::JointVector q = kinematics::JointVector::Zero();        ///< joints run [rad]
  /// kSuccess, or the status of the first IK that failed (then the pose fields after the failed
  /// step and `error` are meaningless; the point is excluded from statistics and counted).
  kinematics::IkStatus status = kinematics::IkStatus::kSuccess;
  std::string message;  ///< which IK failed and why (empty on success)
  PathError error;      ///< actual vs the dwell point, local surface frame (pathError())
  [[nodiscard]] bool ok() const { return status == kinematics::IkStatus::kSuccess; }
};

struct ExecutionSummary {
  bool compensated = false;
  int n_points = 0;
  int n_failed = 0;           ///< points where an IK failed
  int first_failure = -1;     ///< index of the first failed point, −1 if none
  std::string message;        ///< "all N points reached" or the first failure
  long ik_iterations = 0;     ///< DLS iterations of every IK solve
  /// max over points of ‖q − q*‖∞ [rad]: how exactly the controller's IK reproduced q* (≈ 1e-12).
  double max_command_mismatch_rad = 0.0;
  double time_s = 0.0;        ///< wall time of the execution
};

struct Execution {
  std::vector<ExecutedPoint> points;  ///< one per path point, same order
  ExecutionSummary summary;
};

/// Before compensation: the controller drives the nominal-model IK of every target.
/// `controller` and `robot.geometric` carry the smoothing tool (mountTool()).
Execution executePath(const Path& path, const Placement& placement,
                      const kinematics::RobotModel& controller,
                      const kinematics::PerturbedRobot& robot,
                      const ExecutionOptions& options = {});

/// Compensated with the identified model `identified` (same world frame and tool as the others).
Execution executeCompensatedPath(const Path& path, const Placement& placement,
                                 const kinematics::RobotModel& controller,
                                 const kinematics::RobotModel& identified,
                                 const kinematics::PerturbedRobot& robot,
                                 const ExecutionOptions& options = {});

/// Compensated with a model that also has joint-space terms (e.g. an identified model file's
/// compliance and joint gains as PerturbedRobot::joint_deflection): q_e = IK of
/// identified.geometric, q* = kinematics::commandedJointAngles(identified, q_e) (the commanded
/// angles the model deflects onto q_e), then as above. A point whose q* does not reproduce q_e
/// to 1e-12 rad fails (kNotConverged). Without joint terms this is the RobotModel overload.
Execution executeCompensatedPath(const Path& path, const Placement& placement,
                                 const kinematics::RobotModel& controller,
                                 const kinematics::PerturbedRobot& identified,
                                 const kinematics::PerturbedRobot& robot,
                                 const ExecutionOptions& options = {});

/// The error of `world_T_actual` against the dwell point (contact point, tool axis −n), in the
/// local surface frame n, t_along = feed direction, t_across = n × t_along (toolpath/path.hpp):
/// Δp = p_actual − p_point; normal_m = Δp·n (+ = away from the material), along_m, across_m;
/// tilts: the right-hand rotation taking −n to the actual tool axis, split about t_across
/// (tilt_along_rad) and about t_along (tilt_across_rad); exact angles, not small-angle.
PathError pathError(const DwellPoint& point, const kinematics::Pose& world_T_part,
                    const kinematics::Pose& world_T_actual);

/// Error statistics over the executed points that succeeded (and, if aperture_only, lie in the
/// aperture). rms = √(mean of squares) (not about the mean); max of absolute values.
struct PathErrorStatistics {
  int n_points = 0;            ///< points included
  int n_failed = 0;            ///< selected points excluded because an IK failed
  double en_mean_m = 0.0;      ///< mean e_n [m] (the offset over the part)
  double en_std_m = 0.0;       ///< standard deviation of e_n about its mean [m] (the variation)
  double en_rms_m = 0.0;       ///< rms e_n [m]
  double en_max_m = 0.0;       ///< max |e_n| [m]
  double et_rms_m = 0.0;       ///< rms of |e_t| = √(along² + across²) [m]
  double et_max_m = 0.0;       ///< max |e_t| [m]
  double along_mean_m = 0.0;   ///< mean along-line error [m]
  double across_mean_m = 0.0;  ///< mean across-line error [m]
  double tilt_rms_rad = 0.0;   ///< rms tilt angle √(tilt_along² + tilt_across²) [rad]
  double tilt_max_rad = 0.0;   ///< max tilt angle [rad]
  double position_rms_m = 0.0; ///< rms ‖Δp‖ [m]
  double position_max_m = 0.0; ///< max ‖Δp‖ [m]
};

PathErrorStatistics pathErrorStatistics(const Path& path, const Execution& execution,
                                        bool aperture_only = true);

}  // namespace smoothsim::toolpath

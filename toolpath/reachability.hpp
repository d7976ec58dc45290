#pragma once
// Reachability of a path before anything runs (issue 17 item 3): every dwell point is solved by
// the controller's IK (the nominal model, as executePath does: from the reference posture, then
// from the previous solution) within the joint limits. The first failure names the dwell point
// on the part, the joint and its limit, so a part placed out of reach is one clear error instead
// of points silently skipped later.

#include <cstddef>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "kinematics/inverse_kinematics.hpp"
#include "kinematics/robot_model.hpp"
#include "toolpath/execution.hpp"
#include "toolpath/path.hpp"
#include "toolpath/placement.hpp"

namespace smoothsim::toolpath {

/// The first dwell point the controller cannot reach.
struct Unreachable {
  std::size_t index = 0;                          ///< in Path::points
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  ///< on the part [m]
  kinematics::IkStatus status = kinematics::IkStatus::kUnreachable;
  int joint = -1;             ///< 0-based joint beyond its limit (kJointLimits with a closed-form
                              ///< solution), else −1
  double q_rad = 0.0;         ///< that joint's angle in the nearest solution [rad]
  double q_min_rad = 0.0, q_max_rad = 0.0;  ///< its limits [rad]
  std::string message;        ///< the IK's own message
};

/// nullopt when every point is reached within the limits.
std::optional<Unreachable> firstUnreachable(const Path& path, const Placement& placement,
                                            const kinematics::RobotModel& controller,
                                            const ExecutionOptions& options = {});

/// One line: "dwell point 17 at (x, y) = (12.000, -40.000) mm on the part: joint 5 at 131.20°
/// is beyond its limits [-120, 120]°" (joints 1-based), or the IK's reason.
std::string describeUnreachable(const Unreachable& u);

}  // namespace smoothsim::toolpath

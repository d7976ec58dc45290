#include "toolpath/reachability.hpp"

#include <numbers>

#include <fmt/format.h>

namespace smoothsim::toolpath {

std::optional<Unreachable> firstUnreachable(const Path& path, const Placement& placement,
                                            const kinematics::RobotModel& controller,
                                            const ExecutionOptions& options) {
  const kinematics::Pose world_T_part = worldTPart(controller, placement);
  kinematics::JointVector q = options.q_reference_start;
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const DwellPoint& p = path.points[i];
    const kinematics::IkResult ik = kinematics::inverseKinematics(
        controller, world_T_part * partTTool(p, placement), q, options.ik);
    if (ik.ok()) {
      q = ik.q;
      continue;
    }
    Unreachable u;
    u.index = i;
    u.xy_m = p.position_m.head<2>();
    u.status = ik.status;
    u.message = ik.message;
    if (ik.status == kinematics::IkStatus::kJointLimits) {
      for (int j = 0; j < 6; ++j) {
        const kinematics::Joint& joint = controller.joints[static_cast<std::size_t>(j)];
        if (ik.q(j) < joint.q_min_rad || ik.q(j) > joint.q_max_rad) {
          u.joint = j;
          u.q_rad = ik.q(j);
          u.q_min_rad = joint.q_min_rad;
          u.q_max_rad = joint.q_max_rad;
          break;
        }
      }
    }
    return u;
  }
  return std::nullopt;
}

std::string describeUnreachable(const Unreachable& u) {
  constexpr double kToDeg = 180.0 / std::numbers::pi;
  const std::string where = fmt::format("dwell point {} at (x, y) = ({:.3f}, {:.3f}) mm on the part",
                                        u.index, u.xy_m.x() * 1e3, u.xy_m.y() * 1e3);
  if (u.joint >= 0) {
    return fmt::format("{}: joint {} at {:.2f}° is beyond its limits [{:g}, {:g}]°", where,
                       u.joint + 1, u.q_rad * kToDeg, u.q_min_rad * kToDeg, u.q_max_rad * kToDeg);
  }
  return fmt::format("{}: not reachable ({})", where, u.message);
}

}  // namespace smoothsim::toolpath

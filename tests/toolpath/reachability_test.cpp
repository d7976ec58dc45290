// Reachability before execution (reachability.hpp): the default bench part is reached at every
// dwell point; a part beyond the TX200's reach and a joint limit the path needs are the first
// failing dwell point, named with its (x, y), the joint and its limit.
#include "toolpath/reachability.hpp"

#include <catch2/catch.hpp>

#include <numbers>

#include "kinematics/robot_model.hpp"
#include "toolpath/smoothing_path.hpp"

using namespace smoothsim;

namespace {

toolpath::Path benchPath() {
  toolpath::PathOptions o;
  o.pitch_m = 10e-3;
  o.step_m = 5e-3;
  o.overrun_m = 5e-3;
  return toolpath::planarPath(80e-3, o);
}

kinematics::RobotModel controller() {
  return toolpath::mountTool(kinematics::tx200(), kinematics::Pose::Identity(),
                             toolpath::Placement::defaultFlangeTTool());
}

}  // namespace

TEST_CASE("reachability: the default bench part is reached at every dwell point") {
  CHECK_FALSE(toolpath::firstUnreachable(benchPath(), toolpath::Placement{}, controller()));
}

TEST_CASE("reachability: a part beyond the reach fails at its first dwell point") {
  toolpath::Placement far;
  far.base_T_part.translation() = Eigen::Vector3d(3.0, 0.0, 0.6);  // reach 2.194 m
  const toolpath::Path path = benchPath();
  const auto u = toolpath::firstUnreachable(path, far, controller());
  REQUIRE(u);
  CHECK(u->index == 0);
  CHECK(u->status == kinematics::IkStatus::kUnreachable);
  CHECK(u->xy_m == path.points[0].position_m.head<2>());
  CHECK_THAT(toolpath::describeUnreachable(*u),
             Catch::Matches("dwell point 0 at \\(x, y\\) = \\(-?[0-9]+\\.[0-9]{3}, -?[0-9]+\\.[0-9]{3}\\) mm on the "
                            "part: not reachable \\(.+\\)"));
}

TEST_CASE("reachability: a joint limit the path needs names the joint and its limits") {
  // The part 0.3 m to the side: J1 ≈ atan(0.3/1.2) ≈ 14°, beyond limits narrowed to ±10°.
  toolpath::Placement side;
  side.base_T_part.translation() = Eigen::Vector3d(1.2, 0.3, 0.6);
  kinematics::RobotModel narrow = controller();
  narrow.joints[0].q_min_rad = -10.0 * std::numbers::pi / 180.0;
  narrow.joints[0].q_max_rad = 10.0 * std::numbers::pi / 180.0;
  CHECK_FALSE(toolpath::firstUnreachable(benchPath(), side, controller()));
  const auto u = toolpath::firstUnreachable(benchPath(), side, narrow);
  REQUIRE(u);
  CHECK(u->status == kinematics::IkStatus::kJointLimits);
  CHECK(u->joint == 0);
  CHECK(u->q_rad > narrow.joints[0].q_max_rad);
  CHECK_THAT(toolpath::describeUnreachable(*u),
             Catch::Matches("dwell point 0 at \\(x, y\\) = \\(-?[0-9.]+, -?[0-9.]+\\) mm on the part: "
                            "joint 1 at 1[0-9]\\.[0-9]{2}° is beyond its limits \\[-10, 10\\]°"));
}

#include <catch2/catch.hpp>

#include "kinematics/forward_kinematics.hpp"

#include <cmath>
#include <random>

using namespace smoothsim::kinematics;

TEST_CASE("TX200 zero configuration puts the flange at (250, 0, 2586) mm", "[kinematics][fk]") {
  const RobotModel model = tx200();
  const ForwardKinematics fk = forwardKinematics(model, JointVector::Zero());
  const Eigen::Vector3d p = fk.base_T_flange.translation();
  CHECK(p.x() == Approx(0.250).margin(1e-12));
  CHECK(p.y() == Approx(0.0).margin(1e-12));
  CHECK(p.z() == Approx(2.586).margin(1e-12));
  // The flange points straight up at the zero pose (axes 4 and 6 vertical).
  CHECK(fk.base_T_flange.linear().col(2).z() == Approx(1.0).margin(1e-12));
  CHECK((fk.world_T_tool.matrix() - fk.base_T_flange.matrix()).norm() < 1e-15);
}

TEST_CASE("IRB120 zero configuration puts the flange at (374, 0, 630) mm", "[kinematics][fk]") {
  // ABB product specification: wrist centre 302 mm ahead and 630 mm (290 + 270 + 70) above the
  // base at the calibration position, flange 72 mm further along x.
  const Pose f = toolPose(irb120(), JointVector::Zero());
  CHECK(f.translation().x() == Approx(0.374).margin(1e-12));
  CHECK(f.translation().y() == Approx(0.0).margin(1e-12));
  CHECK(f.translation().z() == Approx(0.630).margin(1e-12));
  CHECK(f.linear().col(2).x() == Approx(1.0).margin(1e-12));
}

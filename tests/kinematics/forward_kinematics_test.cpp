#include <catch2/catch.hpp>

#include "kinematics/forward_kinematics.hpp"
#include "kinematics/parameters.hpp"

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

TEST_CASE("Presets: limits, Hayati joint, lookup by name", "[kinematics][model]") {
  const double deg = M_PI / 180.0;
  const RobotModel irb = irb120();
  CHECK(irb.joints[2].q_min_rad == Approx(-110 * deg));
  CHECK(irb.joints[2].q_max_rad == Approx(70 * deg));
  CHECK(irb.joints[5].q_max_rad == Approx(400 * deg));
  CHECK(irb.joints[1].hayati);
  CHECK_FALSE(irb.joints[2].hayati);
  CHECK(tx200().joints[1].hayati);
  CHECK(robotByName("tx200").name == "tx200");
  CHECK(robotByName("irb120").joints[3].d_m == Approx(0.302));
  CHECK_THROWS_AS(robotByName("ur5"), std::invalid_argument);
  JointVector q = JointVector::Zero();
  CHECK(irb.withinLimits(q));
  q[2] = 71 * deg;
  CHECK_FALSE(irb.withinLimits(q));
}

TEST_CASE("jointFrames and toolPosition agree with forwardKinematics", "[kinematics][fk]") {
  std::mt19937 rng(3);
  RobotModel model = tx200();
  model.world_T_base = Pose(Eigen::Translation3d(0.5, 0.2, -0.1) *
                            Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  model.flange_T_tool.translation() << 0.01, 0.02, 0.15;
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q;
    for (int i = 0; i < kNumJoints; ++i) q[i] = u(rng);
    const ForwardKinematics fk = forwardKinematics(model, q);
    const auto frames = jointFrames(model, q);
    CHECK(frames[0].isApprox(Pose::Identity()));
    CHECK(frames[kNumJoints].isApprox(fk.base_T_flange, 1e-14));
    CHECK(worldJointFrames(model, q)[3].isApprox(model.world_T_base * frames[3], 1e-14));
    CHECK((toolPosition(model, q) - fk.world_T_tool.translation()).norm() < 1e-14);
  }
}

TEST_CASE("Parameter layout: names, units and perturbed()", "[kinematics][parameters]") {
  CHECK(parameterName(0) == "dalpha1_rad");
  CHECK(parameterName(param::kA + 1) == "da2_m");
  CHECK(parameterName(param::kD + 5) == "dd6_m");
  CHECK(parameterName(param::kTheta + 3) == "dtheta4_rad");
  CHECK(parameterName(param::kBeta + 1) == "dbeta2_rad");
  CHECK(parameterName(param::kBaseTranslation) == "base_tx_m");
  CHECK(parameterName(param::kBaseRotation + 2) == "base_rz_rad");
  CHECK(parameterName(param::kToolTranslation + 2) == "tool_tz_m");
  CHECK_THROWS_AS(parameterName(kNumParams), std::invalid_argument);
  int lengths = 0;
  for (int i = 0; i < kNumParams; ++i) lengths += isLengthParameter(i) ? 1 : 0;
  CHECK(lengths == 6 + 6 + 3 + 3);

  const RobotModel nominal = tx200();
  ParamVector delta = ParamVector::Zero();
  delta[param::kA + 1] = 1e-3;
  delta[param::kBeta + 1] = 2e-3;
  delta[param::kBaseRotation + 2] = 0.1;
  delta[param::kToolTranslation + 2] = 0.2;
  const RobotModel p = perturbed(nominal, delta);
  CHECK(p.joints[1].a_m == Approx(0.951));
  CHECK(p.joints[1].beta_rad == Approx(2e-3));
  CHECK(p.world_T_base.isApprox(Pose(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()))));
  CHECK(p.flange_T_tool.translation().z() == Approx(0.2));
  // A rotation of the base about its z axis turns the zero-pose flange about z.
  ParamVector base_turn = ParamVector::Zero();
  base_turn[param::kBaseRotation + 2] = 0.1;
  const Eigen::Vector3d f = toolPosition(perturbed(nominal, base_turn), JointVector::Zero());
  CHECK(std::atan2(f.y(), f.x()) == Approx(0.1).epsilon(1e-12));
  CHECK(perturbed(nominal, ParamVector::Zero()).world_T_base.isApprox(nominal.world_T_base));
}

#include <catch2/catch.hpp>

#include "kinematics/forward_kinematics.hpp"
#include "kinematics/jacobians.hpp"
#include "tests/kinematics/kinematics_test_util.hpp"

#include <random>

using namespace smoothsim::kinematics;
using smoothsim::kinematics::testing::perturbedModel;
using smoothsim::kinematics::testing::randomJoints;
using smoothsim::kinematics::testing::rotationError;

namespace {

// Central differences: v from the tool position, ω from R(q+h)·R(q−h)ᵀ = exp(2h[ω]×).
JointJacobian finiteDifferenceJointJacobian(const RobotModel& model, const JointVector& q) {
  constexpr double h = 1e-6;
  JointJacobian J;
  for (int i = 0; i < kNumJoints; ++i) {
    JointVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Pose tp = toolPose(model, qp), tm = toolPose(model, qm);
    J.block<3, 1>(0, i) = (tp.translation() - tm.translation()) / (2 * h);
    J.block<3, 1>(3, i) = rotationError(tp.linear(), tm.linear()) / (2 * h);
  }
  return J;
}

PositionParamJacobian finiteDifferenceParamJacobian(const RobotModel& model, const JointVector& q) {
  constexpr double h = 1e-6;
  PositionParamJacobian J;
  for (int k = 0; k < kNumParams; ++k) {
    ParamVector d = ParamVector::Zero();
    d[k] = h;
    J.col(k) = (toolPosition(perturbed(model, d), q) - toolPosition(perturbed(model, -d), q)) / (2 * h);
  }
  return J;
}

void checkJacobians(const RobotModel& model, std::mt19937& rng) {
  double worst_joint = 0.0, worst_param = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q = randomJoints(model, rng);
    const JointJacobian J = jointJacobian(model, q);
    const JointJacobian J_fd = finiteDifferenceJointJacobian(model, q);
    worst_joint = std::max(worst_joint, (J - J_fd).norm() / J_fd.norm());
    const PositionParamJacobian P = positionParameterJacobian(model, q);
    const PositionParamJacobian P_fd = finiteDifferenceParamJacobian(model, q);
    worst_param = std::max(worst_param, (P - P_fd).norm() / P_fd.norm());
  }
  INFO("worst relative error: joint " << worst_joint << ", parameter " << worst_param);
  CHECK(worst_joint < 1e-7);
  CHECK(worst_param < 1e-7);
}

}  // namespace

TEST_CASE("Joint and parameter Jacobians equal central differences (nominal)",
          "[kinematics][jacobian]") {
  std::mt19937 rng(20230919);
  SECTION("tx200") { checkJacobians(tx200(), rng); }
  SECTION("irb120") { checkJacobians(irb120(), rng); }
}

TEST_CASE("Joint and parameter Jacobians equal central differences (perturbed, beta, frames)",
          "[kinematics][jacobian]") {
  std::mt19937 rng(7);
  const RobotModel model = perturbedModel(tx200(), rng);
  REQUIRE(model.joints[1].beta_rad != 0.0);
  REQUIRE(!model.world_T_base.isApprox(Pose::Identity()));
  // Every one of the 39 columns is exercised: a nonzero β on every joint, not only the Hayati one.
  RobotModel all_beta = model;
  for (auto& j : all_beta.joints) j.beta_rad += 0.01;
  checkJacobians(model, rng);
  checkJacobians(all_beta, rng);
}

TEST_CASE("Per-column check: every parameter column matches (no cancellation in the norm)",
          "[kinematics][jacobian]") {
  std::mt19937 rng(11);
  const RobotModel model = perturbedModel(tx200(), rng);
  for (int trial = 0; trial < 10; ++trial) {
    const JointVector q = randomJoints(model, rng);
    const PositionParamJacobian P = positionParameterJacobian(model, q);
    const PositionParamJacobian P_fd = finiteDifferenceParamJacobian(model, q);
    for (int k = 0; k < kNumParams; ++k) {
      INFO(parameterName(k));
      CHECK((P.col(k) - P_fd.col(k)).norm() <= 1e-7 * std::max(1.0, P_fd.col(k).norm()));
    }
  }
}

#include <catch2/catch.hpp>

#include "kinematics/jacobians.hpp"
#include "tests/kinematics/kinematics_test_util.hpp"

#include <Eigen/SVD>

#include <random>

using namespace smoothsim::kinematics;
using smoothsim::kinematics::testing::randomJoints;

// DESIGN.md §4.1: with position-only data, base and tool known and the tool on axis 6, only 19 of
// the 24 DH errors (Δα, Δa, Δd, Δθ) of the TX200 are identifiable. The five null directions are
// Δd2 ≡ Δd3 (parallel axes 2 and 3), Δθ6 and Δα6 (they only turn the tool point about itself),
// Δa5/Δθ5 (both move the tool along x5) and Δα5/Δd5 (both along z4 = ±y5).
TEST_CASE("TX200 position Jacobian over 80 poses has rank 19 with the known null directions",
          "[kinematics][identifiability]") {
  const RobotModel model = tx200();  // flange_T_tool = identity: the tool point is on axis 6
  REQUIRE(model.flange_T_tool.isApprox(Pose::Identity()));
  constexpr int kPoses = 80, kCols = 24;
  std::mt19937 rng(19);
  Eigen::MatrixXd J(3 * kPoses, kCols);
  for (int k = 0; k < kPoses; ++k) {
    J.middleRows<3>(3 * k) = positionParameterJacobian(model, randomJoints(model, rng)).leftCols<kCols>();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const Eigen::VectorXd sigma = svd.singularValues();
  INFO("singular values: " << sigma.transpose());
  const double tol = 1e-10 * sigma[0];
  int rank = 0;
  for (int i = 0; i < kCols; ++i) rank += sigma[i] > tol ? 1 : 0;
  CHECK(rank == 19);
  CHECK(sigma[18] > 1e-4 * sigma[0]);  // a clear gap, not a tolerance artefact

  // The computed null space (5 right singular vectors) must be spanned by the five expected
  // relations. Each relation is a vector v supported on its group with J·v = 0.
  const Eigen::MatrixXd N = svd.matrixV().rightCols(kCols - 19);
  const auto col = [&](int i) { return J.col(i); };
  const int d2 = param::kD + 1, d3 = param::kD + 2, theta6 = param::kTheta + 5,
            alpha6 = param::kAlpha + 5, a5 = param::kA + 4, theta5 = param::kTheta + 4,
            alpha5 = param::kAlpha + 4, d5 = param::kD + 4;
  CHECK(std::min((col(d2) - col(d3)).norm(), (col(d2) + col(d3)).norm()) < 1e-12 * col(d2).norm());
  CHECK(col(theta6).norm() < 1e-12);
  CHECK(col(alpha6).norm() < 1e-12);
  // Collinear pairs: Δθ5 = k·Δa5 with |k| = d6 (the lever of axis 5), Δα5 = k·Δd5, |k| = d6.
  const double d6 = model.joints[5].d_m;
  const double k_a5 = col(theta5).dot(col(a5)) / col(a5).squaredNorm();
  const double k_d5 = col(alpha5).dot(col(d5)) / col(d5).squaredNorm();
  CHECK(std::abs(k_a5) == Approx(d6).epsilon(1e-12));
  CHECK(std::abs(k_d5) == Approx(d6).epsilon(1e-12));

  std::vector<Eigen::VectorXd> relations(5, Eigen::VectorXd::Zero(kCols));
  relations[0][d2] = 1.0;
  relations[0][d3] = col(d2).dot(col(d3)) > 0 ? -1.0 : 1.0;
  relations[1][theta6] = 1.0;
  relations[2][alpha6] = 1.0;
  relations[3][theta5] = 1.0;
  relations[3][a5] = -k_a5;
  relations[4][alpha5] = 1.0;
  relations[4][d5] = -k_d5;
  Eigen::MatrixXd R(kCols, 5);
  for (int i = 0; i < 5; ++i) {
    const Eigen::VectorXd v = relations[static_cast<std::size_t>(i)].normalized();
    INFO("relation " << i);
    CHECK((J * v).norm() < 1e-10 * sigma[0]);
    CHECK((v - N * (N.transpose() * v)).norm() < 1e-8);  // inside the computed null space
    R.col(i) = v;
  }
  // ... and together they span all of it.
  CHECK(Eigen::JacobiSVD<Eigen::MatrixXd>(N.transpose() * R).singularValues().minCoeff() > 0.5);
}

TEST_CASE("Hayati beta2 is identifiable where d2 is not", "[kinematics][identifiability]") {
  // Replacing Δd2 by Δβ2 (the Hayati parameter of the parallel pair) removes one null direction.
  const RobotModel model = tx200();
  std::mt19937 rng(23);
  Eigen::MatrixXd J(3 * 80, 24);
  for (int k = 0; k < 80; ++k) {
    const PositionParamJacobian P = positionParameterJacobian(model, randomJoints(model, rng));
    J.middleRows<3>(3 * k) = P.leftCols<24>();
    J.block<3, 1>(3 * k, param::kD + 1) = P.col(param::kBeta + 1);
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  int rank = 0;
  for (int i = 0; i < 24; ++i) rank += sigma[i] > 1e-10 * sigma[0] ? 1 : 0;
  CHECK(rank == 20);
}

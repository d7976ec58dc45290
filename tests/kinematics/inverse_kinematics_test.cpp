#include <catch2/catch.hpp>

#include "kinematics/forward_kinematics.hpp"
#include "kinematics/inverse_kinematics.hpp"
#include "kinematics/jacobians.hpp"
#include "tests/kinematics/kinematics_test_util.hpp"

#include <cmath>
#include <random>

using namespace smoothsim::kinematics;
using smoothsim::kinematics::testing::perturbedModel;
using smoothsim::kinematics::testing::randomJoints;
using smoothsim::kinematics::testing::rotationError;

namespace {

struct PoseError {
  double position_m;
  double orientation_rad;
};

PoseError poseError(const Pose& a, const Pose& b) {
  return {(a.translation() - b.translation()).norm(), rotationError(a.linear(), b.linear()).norm()};
}

// FK(IK(X)) = X over 1000 poses X = FK(q_true), q_true uniform in the limits, the reference the
// true configuration moved by ~0.1 rad per joint. q_true is one admissible solution, so the answer
// must be at least as near the reference. For the numeric path that is checked where q_true is
// well conditioned (σ_min(J) > 0.01): within ~1e-3 of a singularity DLS may settle on another
// point of the nearly flat solution set, still exact (FK checked) but not the nearest.
void checkRoundTrip(const RobotModel& model, std::uint32_t seed, bool expect_numeric) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.1);
  double worst_p = 0.0, worst_r = 0.0, worst_nearer = 0.0;
  int failures = 0, total_iterations = 0, ill_conditioned = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q_true = randomJoints(model, rng, 0.2);
    const Pose target = toolPose(model, q_true);
    JointVector reference = q_true;
    for (int i = 0; i < kNumJoints; ++i) reference[i] += n(rng);
    const IkResult r = inverseKinematics(model, target, reference);
    if (!r.ok()) {
      ++failures;
      UNSCOPED_INFO("trial " << trial << ": " << r.message);
      continue;
    }
    const PoseError e = poseError(toolPose(model, r.q), target);
    worst_p = std::max(worst_p, e.position_m);
    worst_r = std::max(worst_r, e.orientation_rad);
    const double farther = (r.q - reference).norm() - (q_true - reference).norm();
    if (!expect_numeric) {
      worst_nearer = std::max(worst_nearer, farther);
    } else if (Eigen::JacobiSVD<JointJacobian>(jointJacobian(model, q_true)).singularValues()[5] >
               1e-2) {
      worst_nearer = std::max(worst_nearer, farther);
    } else {
      ++ill_conditioned;
    }
    total_iterations += r.iterations;
    CHECK(model.withinLimits(r.q));
    CHECK(r.position_error_m == Approx(e.position_m).margin(1e-12));
  }
  const double mean_iterations = total_iterations / 1000.0;
  INFO("worst FK(IK(X)) error " << worst_p << " m, " << worst_r << " rad; answer farther from the "
                                << "reference than q_true by up to " << worst_nearer
                                << " rad; mean DLS iterations " << mean_iterations << "; "
                                << ill_conditioned << " ill-conditioned poses");
  CHECK(failures == 0);
  CHECK(worst_p < 1e-9);
  CHECK(worst_r < 1e-9);
  CHECK(worst_nearer <= 1e-9);
  CHECK(ill_conditioned < 200);  // the nearest check covers at least 80 % of the poses
  // Closed form: exact, no DLS. Numeric: the refined seed is usually already exact.
  CHECK(mean_iterations < (expect_numeric ? 3.0 : 0.01));
}

}  // namespace

TEST_CASE("Closed-form IK: FK(IK(X)) = X over 1000 random poses (TX200, IRB120)",
          "[kinematics][ik]") {
  REQUIRE(hasSphericalWrist(tx200()));
  REQUIRE(hasSphericalWrist(irb120()));
  checkRoundTrip(tx200(), 1, false);
  checkRoundTrip(irb120(), 2, false);
}

TEST_CASE("Closed-form IK with base and tool frames", "[kinematics][ik]") {
  RobotModel model = tx200();
  model.world_T_base = Pose(Eigen::Translation3d(1.0, -0.5, 0.2) *
                            Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
  model.flange_T_tool = Pose(Eigen::Translation3d(0.05, 0.0, 0.25) *
                             Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()));
  REQUIRE(hasSphericalWrist(model));
  checkRoundTrip(model, 3, false);
}

TEST_CASE("Numeric IK: FK(IK(X)) = X over 1000 random poses of perturbed models",
          "[kinematics][ik]") {
  std::mt19937 rng(4);
  const RobotModel tx = perturbedModel(tx200(), rng);
  const RobotModel irb = perturbedModel(irb120(), rng);
  REQUIRE_FALSE(hasSphericalWrist(tx));
  REQUIRE(tx.joints[1].beta_rad != 0.0);
  checkRoundTrip(tx, 5, true);
  checkRoundTrip(irb, 6, true);
}

// Checks every returned branch against the target and returns how many there were. The branches
// must be distinct and include the configuration that produced the target.
std::size_t checkBranches(const RobotModel& model, const JointVector& q_true) {
  const Pose target = toolPose(model, q_true);
  const std::vector<JointVector> solutions = closedFormIk(model, target);
  bool found_true = false;
  for (std::size_t a = 0; a < solutions.size(); ++a) {
    const PoseError e = poseError(toolPose(model, solutions[a]), target);
    CHECK(e.position_m < 1e-9);
    CHECK(e.orientation_rad < 1e-9);
    found_true = found_true || (solutions[a] - q_true).norm() < 1e-7;
    for (std::size_t b = 0; b < a; ++b) CHECK((solutions[a] - solutions[b]).norm() > 1e-3);
  }
  CHECK(found_true);
  return solutions.size();
}

RobotModel withoutLimits(RobotModel model) {
  for (Joint& j : model.joints) {
    j.q_min_rad = -M_PI;
    j.q_max_rad = M_PI;
  }
  return model;
}

TEST_CASE("All 8 closed-form branches reproduce the target", "[kinematics][ik]") {
  std::mt19937 rng(8);
  // Away from the singularities, where branches merge: wrist (sin θ5 = 0), stretched elbow.
  const auto generic = [](const JointVector& q, double stretched_q3) {
    return std::abs(std::sin(q[4])) > 0.1 && std::abs(std::sin(q[2] - stretched_q3)) > 0.1;
  };
  SECTION("IRB120 (a1 = 0): both shoulder branches always exist, so always 8") {
    const RobotModel model = withoutLimits(irb120());
    const double stretched_q3 = std::atan2(0.302, 0.070);  // forearm (a3, d4) in line with a2
    for (int poses = 0; poses < 50;) {
      const JointVector q = randomJoints(model, rng);
      if (!generic(q, -stretched_q3) || !generic(q, M_PI - stretched_q3)) continue;
      ++poses;
      CHECK(checkBranches(model, q) == 8);
    }
  }
  SECTION("TX200 (a1 = 250 mm): 8 where the target is also reachable over the back, else 4") {
    const RobotModel model = withoutLimits(tx200());
    int eight = 0, four = 0;
    for (int poses = 0; poses < 100;) {
      const JointVector q = randomJoints(model, rng);
      if (!generic(q, 0.0) || !generic(q, M_PI)) continue;
      ++poses;
      const std::size_t n = checkBranches(model, q);
      CHECK((n == 8 || n == 4));
      (n == 8 ? eight : four) += 1;
    }
    CHECK(eight > 10);
    CHECK(four > 10);
  }
}

TEST_CASE("Unreachable targets are reported, not approximated", "[kinematics][ik]") {
  std::mt19937 rng(9);
  const RobotModel nominal = tx200();
  const RobotModel perturbed_tx = perturbedModel(nominal, rng);
  Pose far = Pose::Identity();
  far.translation() << 3.0, 0.5, 1.0;  // 3 m from axis 1: beyond the 2.194 m reach
  CHECK(closedFormIk(nominal, far).empty());
  for (const RobotModel* model : {&nominal, &perturbed_tx}) {
    const IkResult r = inverseKinematics(*model, far, JointVector::Zero());
    CHECK(r.status == IkStatus::kUnreachable);
    CHECK_FALSE(r.ok());
    CHECK_FALSE(r.message.empty());
    CHECK(r.position_error_m > 0.1);
  }
}

TEST_CASE("Joint limits: never clamped, 2π shifts used where they fit", "[kinematics][ik]") {
  SECTION("a target reachable only outside the limits is kJointLimits") {
    RobotModel model = tx200();
    const JointVector q_true = (JointVector() << 1.0, 0.3, 0.4, 0.5, 0.6, 0.7).finished();
    const Pose target = toolPose(model, q_true);
    model.joints[0].q_min_rad = -0.2;  // both shoulder branches (q1 ≈ 1.0 and ≈ −2.1) excluded
    model.joints[0].q_max_rad = 0.2;
    CHECK(closedFormIk(model, target).empty());
    const IkResult r = inverseKinematics(model, target, JointVector::Zero());
    CHECK(r.status == IkStatus::kJointLimits);
    CHECK_FALSE(model.withinLimits(r.q));  // the reported q is the unclamped solution
    // The same on a perturbed model (numeric path).
    std::mt19937 rng(10);
    RobotModel p = perturbedModel(tx200(), rng);
    const Pose target_p = toolPose(p, q_true);
    p.joints[0].q_min_rad = -0.2;
    p.joints[0].q_max_rad = 0.2;
    CHECK(inverseKinematics(p, target_p, JointVector::Zero()).status == IkStatus::kJointLimits);
  }
  SECTION("IRB120 joint 6 (±400°): the 2π shift nearest the reference is chosen") {
    const RobotModel model = irb120();
    const double deg = M_PI / 180.0;
    const JointVector q_true = (JointVector() << 10, 20, -30, 40, 50, 350).finished() * deg;
    const Pose target = toolPose(model, q_true);
    const IkResult near_plus = inverseKinematics(model, target, q_true);
    REQUIRE(near_plus.ok());
    CHECK(near_plus.q[5] == Approx(350 * deg).margin(1e-9));
    JointVector reference = q_true;
    reference[5] = 0.0;
    const IkResult near_zero = inverseKinematics(model, target, reference);
    REQUIRE(near_zero.ok());
    CHECK(near_zero.q[5] == Approx(-10 * deg).margin(1e-9));
    // Without a reference, closedFormIk gives the shift nearest 0.
    bool has_minus_10 = false;
    for (const JointVector& q : closedFormIk(model, target)) {
      has_minus_10 = has_minus_10 || std::abs(q[5] + 10 * deg) < 1e-9;
    }
    CHECK(has_minus_10);
  }
}

TEST_CASE("IK options are validated and closed form refuses other models", "[kinematics][ik]") {
  std::string error;
  CHECK(IkOptions{}.IsValid(&error));
  IkOptions bad;
  bad.max_iterations = 0;
  CHECK_FALSE(bad.IsValid(&error));
  CHECK(error.find("max_iterations") != std::string::npos);
  bad = IkOptions{};
  bad.damping = -1.0;
  CHECK_FALSE(bad.IsValid(&error));
  CHECK_THROWS_AS(inverseKinematics(tx200(), Pose::Identity(), JointVector::Zero(), bad),
                  std::invalid_argument);
  std::mt19937 rng(12);
  CHECK_THROWS_AS(closedFormIk(perturbedModel(tx200(), rng), Pose::Identity()),
                  std::invalid_argument);
}

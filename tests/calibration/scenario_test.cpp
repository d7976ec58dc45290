// The simulated TX200 tracker data: workspace, limits, reproducibility and the paper's regime.
#include "calibration/identifier.hpp"
#include "calibration/protocol.hpp"
#include "calibration/scenario.hpp"
#include "kinematics/forward_kinematics.hpp"

#include <catch2/catch.hpp>

using namespace smoothsim;
using namespace smoothsim::calibration;

TEST_CASE("scenario: poses lie in the workspace box, within the joint limits, tool near down",
          "[calibration][scenario]") {
  ScenarioOptions o;
  o.num_poses = 300;
  const PaperScenario s = makeScenario(o);
  REQUIRE(s.measurements.size() == 300);
  for (const Measurement& m : s.measurements) {
    REQUIRE(s.nominal.withinLimits(m.q_rad));
    const kinematics::Pose tool = kinematics::toolPose(s.nominal, m.q_rad);
    CHECK(s.workspace.contains(tool.translation()));
    // Tool z within max_tilt of −z_world.
    CHECK(-tool.linear().col(2).z() >= std::cos(o.max_tilt_rad) - 1e-9);
  }
}

TEST_CASE("scenario: bit-reproducible for a seed, different for another", "[calibration][scenario]") {
  ScenarioOptions o;
  o.num_poses = 50;
  const PaperScenario a = makeScenario(o), b = makeScenario(o);
  o.seed += 1;
  const PaperScenario c = makeScenario(o);
  for (std::size_t i = 0; i < a.measurements.size(); ++i) {
    REQUIRE(a.measurements[i].q_rad == b.measurements[i].q_rad);
    REQUIRE(a.measurements[i].tracker_p_smr_m == b.measurements[i].tracker_p_smr_m);
  }
  CHECK(a.true_delta == b.true_delta);
  CHECK(a.true_delta != c.true_delta);
  CHECK(a.measurements[0].q_rad != c.measurements[0].q_rad);
}

TEST_CASE("scenario: geometric_only measurements are the exact FK of the perturbed model",
          "[calibration][scenario]") {
  ScenarioOptions o;
  o.name = "geometric_only";
  o.num_poses = 40;
  const PaperScenario s = makeScenario(o);
  const kinematics::RobotModel truth_tracker = [&] {
    kinematics::RobotModel m = s.truth.geometric;
    m.world_T_base = s.world_T_tracker.inverse() * m.world_T_base;
    return m;
  }();
  for (const Measurement& m : s.measurements) {
    CHECK((kinematics::toolPosition(truth_tracker, m.q_rad) - m.tracker_p_smr_m).norm() < 1e-12);
  }
  // Only the identifiable parameterisation carries errors: Δd2 (Hayati) and Δθ6 (invisible) are 0.
  CHECK(s.true_delta[kinematics::param::kD + 1] == 0.0);
  CHECK(s.true_delta[kinematics::param::kTheta + 5] == 0.0);
  CHECK(s.true_delta[kinematics::param::kBeta + 1] != 0.0);
}

TEST_CASE("scenario: paper_tx200 hits the paper's regime (BC 0.98 mm ± 10 %, DH calibration "
          "0.33 mm ± 15 %)",
          "[calibration][scenario]") {
  const PaperScenario s = makeScenario();
  REQUIRE(s.measurements.size() == 1500);
  // BC over all 1500 poses.
  const CalibrationProblem all(s.trackerNominal(), s.measurements, {});
  const double bc = all.cost(Eigen::VectorXd::Zero(all.numParameters()));
  INFO("BC RMSE over 1500 poses: " << bc * 1e3 << " mm");
  CHECK(bc == Approx(0.98e-3).epsilon(0.10));
  // Best geometric calibration: LM on the paper's protocol (3 of the 10 cases keep this quick).
  ProtocolOptions p;
  p.cases = 3;
  p.methods = {LmOptions{}};
  const ComparisonResult r = runComparison(s.trackerNominal(), s.measurements, p);
  INFO("LM test RMSE over 3 cases: " << r.methods[0].rmse_m.mean * 1e3 << " mm");
  CHECK(r.methods[0].rmse_m.mean == Approx(0.33e-3).epsilon(0.15));
}

TEST_CASE("scenario: bad options are rejected naming the field", "[calibration][scenario]") {
  ScenarioOptions o;
  o.name = "nope";
  CHECK_THROWS_WITH(makeScenario(o), Catch::Contains("ScenarioOptions.name"));
  o = {};
  o.num_poses = 0;
  CHECK_THROWS_WITH(makeScenario(o), Catch::Contains("ScenarioOptions.num_poses"));
}

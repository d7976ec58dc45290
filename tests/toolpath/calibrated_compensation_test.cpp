// Compensation with models identified by the calibration module from the paper_tx200 scenario's
// tracker data (the toolpath library itself never sees calibration; only this test links it).
//
// Where the reflector sits matters. Position-only data of one SMR on axis 6 cannot tell Δa5 from
// Δθ5 nor Δd5 from Δα5 (their Jacobian columns are collinear, ratio d6 + L_smr): the calibration
// keeps the angles and folds the offsets into them. The model is right at the SMR but the flange
// orientation is off by ≈ Δa5/(d6 + L), Δd5/(d6 + L), a tilt that a longer tool turns into
// position error. So (paper §2: "the SMR replaces the smoothing tool") the compensation test
// calibrates with the SMR at the tool's contact point, and the tilt test shows that a second SMR
// on the tool observes the orientation.

#include "calibration/identifier.hpp"
#include "calibration/problem.hpp"
#include "common/random.hpp"
#include "calibration/scenario.hpp"
#include "kinematics/forward_kinematics.hpp"
#include "toolpath/execution.hpp"
#include "tests/toolpath/toolpath_test_util.hpp"
#include "toolpath/smoothing_path.hpp"

#include <catch2/catch.hpp>

#include <numeric>

namespace calib = smoothsim::calibration;
namespace kin = smoothsim::kinematics;
namespace tp = smoothsim::toolpath;
using smoothsim::toolpath::test::coarseExpI;

namespace {

calib::PaperScenario scenarioWithSmrAt(double smr_z_m) {
  calib::ScenarioOptions options;
  options.flange_p_smr_m = Eigen::Vector3d(0.0, 0.0, smr_z_m);
  return calib::makeScenario(options);
}

// The paper's case: 120 training poses (80 % of 150), the first 120 of the scenario as in the
// experiments pipeline; the other 1380 poses measure the workspace.
calib::CalibrationProblem paperCase(const calib::PaperScenario& s) {
  const calib::MeasurementSet train(s.measurements.begin(), s.measurements.begin() + 120);
  const calib::MeasurementSet test(s.measurements.begin() + 120, s.measurements.end());
  return calib::CalibrationProblem(s.trackerNominal(), train, test);
}

// 120 random training poses, the rest as test: the draw of `smoothsim toolpath
// --calibration_seed seed` (partial Fisher–Yates with common::Rng).
calib::CalibrationProblem randomCase(const calib::PaperScenario& s, std::uint64_t seed) {
  std::vector<std::size_t> order(s.measurements.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  smoothsim::common::Rng rng(seed);
  for (std::size_t i = 0; i < 120; ++i) {
    std::swap(order[i], order[i + rng.index(order.size() - i)]);
  }
  calib::MeasurementSet train, test;
  for (std::size_t i = 0; i < order.size(); ++i) {
    (i < 120 ? train : test).push_back(s.measurements[order[i]]);
  }
  return calib::CalibrationProblem(s.trackerNominal(), train, test);
}

struct Identified {
  std::string method;
  Eigen::VectorXd x;
  double workspace_gain = 0.0;  // BC test RMSE / identified test RMSE
};

Identified identify(const calib::CalibrationProblem& problem, const std::string& method) {
  Identified out{method, Eigen::VectorXd::Zero(problem.numParameters()), 0.0};
  const calib::Summary summary = calib::solve(calib::defaultOptions(method), problem, &out.x);
  REQUIRE(summary.converged());
  out.workspace_gain =
      problem.testRmse(Eigen::VectorXd::Zero(problem.numParameters())) / problem.testRmse(out.x);
  return out;
}

struct PartErrors {
  tp::PathErrorStatistics bc, comp;
  [[nodiscard]] double gain() const { return bc.position_rms_m / comp.position_rms_m; }
};

// BC and compensated execution of `path` with the smoothing tool `tool_length_m` out on the
// flange; every model calibrated with the scenario's SMR and then given the tool (mountTool).
PartErrors runPart(const tp::Path& path, const calib::PaperScenario& s,
                   const kin::RobotModel& identified_smr, double tool_length_m) {
  tp::Placement placement;
  placement.flange_T_tool.translation().z() = tool_length_m;
  const kin::Pose& smr = s.flange_T_smr;
  const kin::RobotModel controller = tp::mountTool(s.nominal, smr, placement.flange_T_tool);
  kin::PerturbedRobot robot = s.truth;
  robot.geometric = tp::mountTool(robot.geometric, smr, placement.flange_T_tool);
  const kin::RobotModel identified = tp::mountTool(identified_smr, smr, placement.flange_T_tool);
  const tp::Execution bc = tp::executePath(path, placement, controller, robot);
  const tp::Execution comp =
      tp::executeCompensatedPath(path, placement, controller, identified, robot);
  REQUIRE(bc.summary.n_failed == 0);
  REQUIRE(comp.summary.n_failed == 0);
  return {tp::pathErrorStatistics(path, bc), tp::pathErrorStatistics(path, comp)};
}

}  // namespace

TEST_CASE("compensation with the best identified model reduces the rms path error over the part "
          "by at least the calibration's workspace factor",
          "[execution][calibration]") {
  // The SMR replaces the smoothing tool (paper §2): calibrated at the 250 mm contact point.
  constexpr double kTool = 0.25;
  const calib::PaperScenario scenario = scenarioWithSmrAt(kTool);
  const calib::CalibrationProblem problem = paperCase(scenario);
  Identified best{"", {}, 0.0};
  for (const char* method : {"LM", "ILM", "CILM"}) {
    Identified m = identify(problem, method);
    if (m.workspace_gain > best.workspace_gain) best = std::move(m);
  }
  const tp::Path path = coarseExpI();
  const PartErrors part =
      runPart(path, scenario, problem.applyJointErrors(scenario.nominal, best.x), kTool);
  INFO("best " << best.method << ": workspace RMSE gain " << best.workspace_gain
       << ", position rms over the part " << part.bc.position_rms_m * 1e3 << " -> "
       << part.comp.position_rms_m * 1e3 << " mm (gain " << part.gain() << "), e_n rms "
       << part.bc.en_rms_m * 1e3 << " -> " << part.comp.en_rms_m * 1e3 << " mm");
  // Measured (scenario defaults but the SMR at 250 mm, 2026-12-14): best = CILM, workspace test
  // RMSE 0.996 → 0.309 mm (3.23×); over the Exp I aperture the position rms 0.863 → 0.241 mm
  // (3.58×), e_n rms 0.506 → 0.141 mm. This training set (the first 120 poses, as in the
  // experiments pipeline) is a favourable one: over random 120-pose draws the part gains the
  // workspace factor only on average (next test).
  CHECK(part.gain() >= best.workspace_gain);
  CHECK(part.comp.en_rms_m < part.bc.en_rms_m / best.workspace_gain);
}

TEST_CASE("over random training draws the part gains the workspace factor with the SMR at the "
          "tool, and loses the lever arm with the SMR short of it",
          "[execution][calibration]") {
  const tp::Path path = coarseExpI();
  // SMR at the 250 mm contact point, and at the default scenario's 150 mm nest.
  for (const double smr_z : {0.25, 0.15}) {
    const calib::PaperScenario scenario = scenarioWithSmrAt(smr_z);
    double sum_workspace = 0.0, sum_part = 0.0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const calib::CalibrationProblem problem = randomCase(scenario, seed);
      const Identified cilm = identify(problem, "CILM");
      const PartErrors part =
          runPart(path, scenario, problem.applyJointErrors(scenario.nominal, cilm.x), 0.25);
      sum_workspace += cilm.workspace_gain;
      sum_part += part.gain();
    }
    const double ratio = sum_part / sum_workspace;
    INFO("SMR at " << smr_z * 1e3 << " mm: mean workspace gain " << sum_workspace / 8
         << ", mean part gain " << sum_part / 8 << " (ratio " << ratio << ")");
    // Measured (2026-12-14, seeds 1–8, CILM): SMR at 250 mm, workspace 3.14–3.27× (mean 3.22),
    // part 2.56–3.86× (mean 3.19, ratio 0.99): the part gains the workspace factor up to the
    // scatter of a 120-pose draw (with 600 training poses: 3.21–3.41× vs 3.24–3.39×). SMR at
    // 150 mm: workspace 2.98–3.09× (mean 3.04), part at the tool 1.94–2.42× (mean 2.26, 0.74).
    if (smr_z == 0.25) {
      CHECK(ratio > 0.95);
    } else {
      CHECK(ratio < 0.8);
    }
  }
}

TEST_CASE("one SMR leaves the tool tilt unobserved, a second SMR on the tool observes it",
          "[execution][calibration]") {
  constexpr double kTool = 0.25;
  const calib::PaperScenario scenario = scenarioWithSmrAt(kTool);
  const calib::CalibrationProblem problem = paperCase(scenario);
  // The calibration module reports the two collinear pairs and merges the offsets into the angles.
  int merged_wrist_offsets = 0;
  for (const calib::ParameterReport& e : problem.identifiability().parameters) {
    if ((e.index == kin::param::kA + 4 || e.index == kin::param::kD + 4) &&
        e.status == calib::ParameterStatus::kMerged) {
      ++merged_wrist_offsets;
    }
  }
  CHECK(merged_wrist_offsets == 2);
  const tp::Path path = coarseExpI();
  const Identified cilm = identify(problem, "CILM");
  const PartErrors one =
      runPart(path, scenario, problem.applyJointErrors(scenario.nominal, cilm.x), kTool);
  const PartErrors truth = runPart(path, scenario, scenario.truth.geometric, kTool);

  // A second nest on the tool, 100 mm up its axis, measured by the tracker at the same poses
  // (scenario option): the calibration module's multi-reflector problem on the 120 training poses
  // (reflector centres known, ParameterMask::Paper()), identified with CILM.
  calib::ScenarioOptions options;
  options.flange_p_smr_m = Eigen::Vector3d(0.0, 0.0, kTool);
  options.extra_flange_p_smr_m = {Eigen::Vector3d(0.0, 0.0, kTool - 0.1)};
  const calib::PaperScenario with_two = calib::makeScenario(options);
  REQUIRE(with_two.measurements[7].tracker_p_smr_m == scenario.measurements[7].tracker_p_smr_m);
  calib::MeasurementSet train(problem.train());
  const calib::MeasurementSet& second = with_two.extra_measurements.at(0);
  train.insert(train.end(), second.begin(), second.begin() + 120);
  const calib::IdentificationProblem two_smr(with_two.trackerStart(), train, problem.test(),
                                             calib::ParameterMask::Paper());
  Eigen::VectorXd x2 = Eigen::VectorXd::Zero(two_smr.numParameters());
  REQUIRE(calib::solve(calib::defaultOptions("CILM"), two_smr, &x2).converged());
  kin::RobotModel model_two = two_smr.model(x2).identified;
  model_two.world_T_base = scenario.world_T_tracker * model_two.world_T_base;  // tracker → world
  const PartErrors two = runPart(path, scenario, model_two, kTool);
  const int free_one = problem.numParameters();
  const int free_two = two_smr.numParameters();
  INFO("tilt rms over the part [mrad]: BC " << one.bc.tilt_rms_rad * 1e3 << ", CILM one SMR "
       << one.comp.tilt_rms_rad * 1e3 << ", two SMRs " << two.comp.tilt_rms_rad * 1e3
       << ", true geometry " << truth.comp.tilt_rms_rad * 1e3 << "; position gain one SMR "
       << one.gain() << ", two SMRs " << two.gain() << "; free parameters " << free_one << " -> "
       << free_two);
  // Measured (2026-12-14): tilt rms BC 0.94 mrad, CILM with one SMR 1.19 mrad (worse than BC:
  // true Δa5 = 0.19 mm and Δd5 = 0.37 mm become angles, ≈ 0.4 and 0.8 mrad over d6 + L = 444 mm),
  // CILM with two SMRs 0.19 mrad, true geometry 0.16 mrad (the non-geometric part: compliance,
  // gears); free parameters 21 → 23; position gain 3.58× (one SMR) and 3.53× (two SMRs).
  CHECK(free_two == free_one + 2);  // the two wrist pairs separate…
  for (const calib::ParameterReport& e : two_smr.identifiability().parameters) {
    if (e.index == kin::param::kA + 4 || e.index == kin::param::kD + 4) {
      CHECK(e.status == calib::ParameterStatus::kFree);  // …Δa5 and Δd5 are identified
    }
  }
  CHECK(one.comp.tilt_rms_rad > one.bc.tilt_rms_rad);
  CHECK(two.comp.tilt_rms_rad < 0.3 * one.bc.tilt_rms_rad);
  CHECK(two.comp.tilt_rms_rad < 1.5 * truth.comp.tilt_rms_rad);
  CHECK(two.gain() > 3.0);
}

// Compensation with models identified by the calibration module from the paper_tx200 scenario's
// tracker data (the toolpath library itself never sees calibration; only this test links it).

#include "calibration/identifier.hpp"
#include "calibration/problem.hpp"
#include "calibration/scenario.hpp"
#include "toolpath/execution.hpp"
#include "toolpath/raster.hpp"

#include <catch2/catch.hpp>

namespace calib = smoothsim::calibration;
namespace kin = smoothsim::kinematics;
namespace tp = smoothsim::toolpath;

TEST_CASE("compensation with the best identified model: path error over the part vs the "
          "calibration's workspace gain",
          "[execution][calibration]") {
  const calib::PaperScenario scenario = calib::makeScenario();
  // The paper's case: 120 training poses (80 % of 150); every other pose measures the workspace.
  const calib::MeasurementSet train(scenario.measurements.begin(), scenario.measurements.begin() + 120);
  const calib::MeasurementSet test(scenario.measurements.begin() + 120, scenario.measurements.end());
  const calib::CalibrationProblem problem(scenario.trackerNominal(), train, test);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(problem.numParameters());
  const calib::Summary summary = calib::solve(calib::defaultOptions("CILM"), problem, &x);
  REQUIRE(summary.converged());
  const double workspace_gain =
      problem.testRmse(Eigen::VectorXd::Zero(problem.numParameters())) / problem.testRmse(x);

  tp::RasterOptions raster;
  raster.pitch_m = 10e-3;
  raster.step_m = 5e-3;
  const tp::Path path = tp::rasterPath(tp::experimentAsphere("I"), raster);
  const auto run = [&](double tool_length_m) {
    tp::Placement placement;
    placement.flange_T_tool.translation().z() = tool_length_m;
    const kin::Pose& smr = scenario.flange_T_smr;
    const kin::RobotModel controller = tp::mountTool(scenario.nominal, smr, placement.flange_T_tool);
    kin::PerturbedRobot robot = scenario.truth;
    robot.geometric = tp::mountTool(robot.geometric, smr, placement.flange_T_tool);
    const kin::RobotModel identified = tp::mountTool(
        problem.applyJointErrors(scenario.nominal, x), smr, placement.flange_T_tool);
    const tp::Execution bc = tp::executePath(path, placement, controller, robot);
    const tp::Execution comp =
        tp::executeCompensatedPath(path, placement, controller, identified, robot);
    REQUIRE(bc.summary.n_failed == 0);
    REQUIRE(comp.summary.n_failed == 0);
    return std::pair{tp::pathErrorStatistics(path, bc), tp::pathErrorStatistics(path, comp)};
  };
  // The reflector's point (150 mm) and the smoothing tool's contact point (250 mm).
  const auto [bc_smr, comp_smr] = run(scenario.flange_T_smr.translation().z());
  const auto [bc_tool, comp_tool] = run(0.25);
  const double gain_smr = bc_smr.position_rms_m / comp_smr.position_rms_m;
  const double gain_tool = bc_tool.position_rms_m / comp_tool.position_rms_m;
  const double gain_en = bc_tool.en_rms_m / comp_tool.en_rms_m;
  INFO("workspace RMSE gain " << workspace_gain << "; path position-rms gain over the part: "
       << gain_smr << " at the SMR point, " << gain_tool << " at the 250 mm tool (e_n: " << gain_en
       << "); tilt rms BC " << bc_tool.tilt_rms_rad * 1e3 << " mrad, CILM "
       << comp_tool.tilt_rms_rad * 1e3 << " mrad");
  // Measured here (scenario defaults, 2026-12-14): workspace RMSE 3.05× lower after CILM; over the
  // Exp I part the position rms falls 3.05× at the SMR point, the calibrated point, but only
  // 2.33× at the 250 mm tool contact point (e_n alone 3.74×). Position-only identification leaves
  // the tool orientation off (tilt rms 0.94 → 1.48 mrad), invisible at the reflector, and the
  // extra 100 mm of tool turns it into in-plane error. So the part gains the workspace factor only
  // at the calibrated point; the checks encode exactly that.
  CHECK(gain_smr > 0.8 * workspace_gain);
  CHECK(gain_tool > 2.0);
  CHECK(gain_tool < gain_smr);  // the longer lever arm of the orientation error
  CHECK(gain_en > workspace_gain);
  CHECK(comp_tool.tilt_rms_rad > bc_tool.tilt_rms_rad);  // position-only calibration
}

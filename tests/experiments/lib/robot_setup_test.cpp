// Robots from model files (experiments/lib/robot_setup.hpp; issue 17 item 2): [robot] preset /
// true_model and [[group]] model through loadExperimentConfig, prepareExperiment and
// executeGroup. A true model equal to the compensation model gives zero path error; BC under a
// true model errs by FK_true(q) − FK_nominal(q); bad inputs are one-line errors naming the key.
// Model files are written here (calibration::io::writeModelFile) from a perturbed IRB120 in the
// data set's tracker frame (tests/calibration/io/tracker_test_util.hpp), into a temp dir.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "calibration/io/model_file.hpp"
#include "experiments/lib/pipeline.hpp"
#include "experiments/lib/robot_setup.hpp"
#include "kinematics/forward_kinematics.hpp"
#include "tests/calibration/io/tracker_test_util.hpp"

namespace {

using namespace smoothsim::experiments;
namespace fs = std::filesystem;
namespace kin = smoothsim::kinematics;
namespace cal = smoothsim::calibration;
namespace toolpath = smoothsim::toolpath;

const std::string kExp3 =
    std::string(SMOOTHSIM_TEST_DATA_DIR) + "/../../experiments/configs/exp3.toml";

/// A temp dir for the test's files, removed at the end.
struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("smoothsim_robot_setup_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

/// An IRB120 model file with DH errors (+ compliance and joint gains when `joint_terms`).
std::string writeModel(const fs::path& dir, const std::string& name, bool joint_terms) {
  cal::io::ModelFile f;
  f.model = cal::test::trueModel(1, true, joint_terms);
  f.robot = "irb120";
  f.term_set = joint_terms ? "geometric+compliance+gain" : "geometric";
  f.fit = nlohmann::json::object();
  f.provenance = {{"method", "test"}};
  const std::string path = (dir / name).string();
  cal::io::writeModelFile(f, path);
  return path;
}

struct Group {
  std::string name, method, model;
};

/// exp3.toml with [robot] `robot` keys and the given groups, at a coarse path, written to
/// dir/name; returns the path.
std::string writeConfig(const fs::path& dir, const std::string& name,
                        const std::vector<std::pair<std::string, std::string>>& robot,
                        const std::vector<Group>& groups) {
  toml::table root = toml::parse_file(kExp3);
  root.erase("group");
  root.erase("fit");
  toml::table r;
  for (const auto& [k, v] : robot) r.insert(k, v);
  if (!robot.empty()) root.insert("robot", r);
  toml::array gs;
  for (const Group& g : groups) {
    toml::table t;
    t.insert("name", g.name);
    if (!g.method.empty()) t.insert("method", g.method);
    if (!g.model.empty()) t.insert("model", g.model);
    gs.push_back(t);
  }
  root.insert("group", gs);
  toml::table* process = root.get_as<toml::table>("process");
  process->insert_or_assign("step_mm", 2.0);
  process->insert_or_assign("pitch_mm", 6.0);
  const std::string path = (dir / name).string();
  std::ofstream(path) << root << "\n";
  return path;
}

/// The error `e` (local surface frame of `p`) as a world-frame vector.
Eigen::Vector3d worldError(const smoothsim::toolpath::DwellPoint& p, const kin::Pose& world_T_part,
                           const smoothsim::toolpath::PathError& e) {
  const Eigen::Vector3d across = p.normal.cross(p.feed_direction);
  return world_T_part.linear() *
         (e.normal_m * p.normal + e.along_m * p.feed_direction + e.across_m * across);
}

std::string messageOf(const std::string& config) {
  try {
    loadExperimentConfig(config);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("robot: a true model equal to the compensation model gives zero path error",
          "[robot]") {
  TempDir tmp;
  for (const bool joint_terms : {false, true}) {
    CAPTURE(joint_terms);
    writeModel(tmp.dir, "truth.json", joint_terms);
    // Relative to the config's directory.
    const std::string config = writeConfig(tmp.dir, "exp.toml",
                                           {{"preset", "irb120"}, {"true_model", "truth.json"}},
                                           {{"BC", "", ""}, {"SAME", "", "truth.json"}});
    const ExperimentConfig c = loadExperimentConfig(config);
    REQUIRE(c.true_model_file);
    CHECK(c.true_model_file->path == (tmp.dir / "truth.json").lexically_normal().string());
    CHECK(c.true_model_file->term_set ==
          (joint_terms ? "geometric+compliance+gain" : "geometric"));
    REQUIRE(c.groups[1].model_file);
    CHECK_FALSE(c.groups[1].baseline());
    const ExperimentSetup setup = prepareExperiment(c, {});
    CHECK_FALSE(setup.calibration_bc_rmse_m);
    CHECK(kin::hasJointErrors(setup.truth) == joint_terms);
    const GroupResult g = executeGroup(setup, 1);
    CHECK_FALSE(g.calibration_test_rmse_m);  // not applicable: nothing simulated to test on
    REQUIRE(g.execution.summary.n_failed == 0);
    REQUIRE(g.execution.points.size() > 100);
    double worst = 0.0;
    for (const auto& e : g.execution.points) {
      worst = std::max({worst, std::abs(e.error.normal_m), std::abs(e.error.along_m),
                        std::abs(e.error.across_m)});
    }
    CHECK(worst < 1e-12);  // 1e-9 mm at every dwell point

    // BC of the same run does err (the model's geometry is not the nominal's).
    const GroupResult bc = executeGroup(setup, 0);
    CHECK(bc.path_errors.position_rms_m > 1e-4);
    CHECK_FALSE(bc.calibration_test_rmse_m);
  }
}

TEST_CASE("robot: BC under a true model errs by FK_true(q) - FK_nominal(q)", "[robot]") {
  TempDir tmp;
  const std::string truth = writeModel(tmp.dir, "truth.json", true);
  const std::string config =
      writeConfig(tmp.dir, "exp.toml", {{"preset", "irb120"}, {"true_model", truth}},
                  {{"BC", "none", ""}});
  const ExperimentSetup setup = prepareExperiment(loadExperimentConfig(config), {});
  const GroupResult bc = executeGroup(setup, 0);
  REQUIRE(bc.execution.summary.n_failed == 0);
  CHECK(bc.path_errors.position_rms_m > 1e-4);

  // FK of each robot written out from the file and the preset, not from the setup.
  const cal::TrackerModel m = cal::io::readModelFile(truth).model;
  const toolpath::Placement placement = defaultPlacement("irb120");
  const kin::Pose world_T_tracker = m.identified.world_T_base.inverse();
  kin::RobotModel nominal = kin::irb120();
  nominal.flange_T_tool = placement.flange_T_tool;
  const kin::Pose world_T_part = placement.base_T_part;  // nominal base = world origin
  double worst = 0.0;
  for (std::size_t i = 0; i < bc.execution.points.size(); ++i) {
    const toolpath::ExecutedPoint& e = bc.execution.points[i];
    const kin::Pose true_flange =
        world_T_tracker * m.identified.world_T_base *
        kin::forwardKinematics(m.identified, cal::deflectedJoints(m, e.q)).base_T_flange;
    const Eigen::Vector3d fk_true = true_flange * placement.flange_T_tool.translation();
    const Eigen::Vector3d fk_nominal = kin::toolPose(nominal, e.q).translation();
    const Eigen::Vector3d err = worldError(setup.path.points[i], world_T_part, e.error);
    worst = std::max(worst, (err - (fk_true - fk_nominal)).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-12);  // 1e-9 mm
}

TEST_CASE("robot: a compliant truth compensated with its geometry alone keeps the compliance error",
          "[robot]") {
  TempDir tmp;
  writeModel(tmp.dir, "full.json", true);
  writeModel(tmp.dir, "geometric.json", false);  // the same DH errors and frames, no joint terms
  const std::string config = writeConfig(
      tmp.dir, "exp.toml", {{"preset", "irb120"}, {"true_model", "full.json"}},
      {{"BC", "", ""}, {"GEO", "", "geometric.json"}, {"FULL", "", "full.json"}});
  const ExperimentSetup setup = prepareExperiment(loadExperimentConfig(config), {});
  const GroupResult geo = executeGroup(setup, 1);
  const GroupResult full = executeGroup(setup, 2);
  REQUIRE(geo.execution.summary.n_failed == 0);
  CHECK(geo.path_errors.position_rms_m > 1e-5);  // the compliance and gain terms remain
  CHECK(full.path_errors.position_rms_m < 1e-12);
  // What remains is exactly the joint terms: FK_full(q) − FK_geometric(q) at the executed q
  // (up to the controller's IK reproducing the model's q*, ~1e-12 rad).
  const kin::PerturbedRobot geometric = *geo.identified;
  const kin::Pose world_T_part = toolpath::worldTPart(setup.controller, setup.placement);
  double worst = 0.0;
  for (std::size_t i = 0; i < geo.execution.points.size(); ++i) {
    const toolpath::ExecutedPoint& e = geo.execution.points[i];
    const Eigen::Vector3d expected =
        kin::toolPose(setup.truth, e.q).translation() - kin::toolPose(geometric, e.q).translation();
    const Eigen::Vector3d err = worldError(setup.path.points[i], world_T_part, e.error);
    worst = std::max(worst, (err - expected).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-10);
}

TEST_CASE("robot: bad [robot] and group model keys are one-line errors naming the key",
          "[robot]") {
  TempDir tmp;
  writeModel(tmp.dir, "irb.json", false);
  auto oneLine = [](const std::string& m) { return m.find('\n') == std::string::npos; };
  const std::string irb = (tmp.dir / "irb.json").lexically_normal().string();

  // The file's robot is not the preset (default tx200).
  std::string m = messageOf(
      writeConfig(tmp.dir, "a.toml", {{"true_model", "irb.json"}}, {{"BC", "", ""}}));
  CHECK_THAT(m, Catch::StartsWith((tmp.dir / "a.toml").string() + ": key 'robot.true_model' (line ") &&
                    Catch::EndsWith(irb + " is a model of robot 'irb120', robot.preset is 'tx200'"));
  CHECK(oneLine(m));
  CHECK_THAT(m, Catch::Contains("robot.true_model") && Catch::Contains("irb120") &&
                    Catch::Contains("tx200") && Catch::Contains(irb));
  // ... also for a group's model.
  m = messageOf(writeConfig(tmp.dir, "b.toml", {}, {{"BC", "", ""}, {"G", "", "irb.json"}}));
  CHECK_THAT(m, Catch::Contains("group[1].model") && Catch::Contains("'irb120'") &&
                    Catch::Contains("'tx200'"));
  CHECK(oneLine(m));

  // A missing file.
  m = messageOf(writeConfig(tmp.dir, "c.toml", {{"preset", "irb120"}, {"true_model", "nope.json"}},
                            {{"BC", "", ""}}));
  CHECK_THAT(m, Catch::Contains("key 'robot.true_model'") && Catch::Contains("nope.json") &&
                    Catch::Contains("cannot open"));
  CHECK(oneLine(m));

  // method and model together.
  m = messageOf(writeConfig(tmp.dir, "d.toml", {{"preset", "irb120"}, {"true_model", "irb.json"}},
                            {{"BC", "", ""}, {"G", "ILM", "irb.json"}}));
  CHECK_THAT(m, Catch::Contains("key 'group[1].method'") &&
                    Catch::Contains("give either method or model"));
  CHECK(oneLine(m));

  // An identification method under a true model.
  m = messageOf(writeConfig(tmp.dir, "e.toml", {{"preset", "irb120"}, {"true_model", "irb.json"}},
                            {{"BC", "", ""}, {"M5", "CILM", ""}}));
  CHECK_THAT(m, Catch::Contains("key 'group[1].method'") && Catch::Contains("'CILM'") &&
                    Catch::Contains("give model = "));
  CHECK(oneLine(m));

  // The IRB120 has no simulated scenario: it needs a true model.
  m = messageOf(writeConfig(tmp.dir, "f.toml", {{"preset", "irb120"}}, {{"BC", "", ""}}));
  CHECK_THAT(m, Catch::Contains("key 'robot.preset'") && Catch::Contains("robot.true_model"));
  CHECK(oneLine(m));

  // A preset not in the list: the registry's error.
  m = messageOf(writeConfig(tmp.dir, "g.toml", {{"preset", "kr16"}}, {{"BC", "", ""}}));
  CHECK_THAT(m, Catch::Contains("key 'robot.preset'") && Catch::Contains("'kr16' is not one of tx200, irb120"));
}

TEST_CASE("robot: the default placement and posture of each preset", "[robot]") {
  const toolpath::Placement tx = defaultPlacement("tx200");
  CHECK(tx.base_T_part.isApprox(toolpath::Placement{}.base_T_part, 0.0));
  CHECK(tx.flange_T_tool.isApprox(toolpath::Placement{}.flange_T_tool, 0.0));
  CHECK(defaultExecutionOptions("tx200").q_reference_start ==
        toolpath::ExecutionOptions{}.q_reference_start);
  const toolpath::Placement irb = defaultPlacement("irb120");
  CHECK(irb.base_T_part.translation().norm() < 0.58);
}

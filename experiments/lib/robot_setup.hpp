#pragma once
// The robot of an experiment (issue 17 item 2, experiments/README.md "Robots from model files"):
//   [robot] preset     the nominal robot the controller runs (kinematics::robotByName: "tx200",
//                      the default and the paper's, or "irb120");
//   [robot] true_model a model file written by `smoothsim calibrate` (calibration/io/
//                      model_file.hpp, any term set) that is the REAL robot the path runs through:
//                      its identified geometry and, where the file has them, its compliance and
//                      joint-gain terms (kinematics::PerturbedRobot::joint_deflection =
//                      calibration::deflectedJoints − q). Without it the real robot is the
//                      simulated scenario's (the paper's TX200, calibration/scenario.hpp).
//   [[group]] model    a model file a group compensates with instead of an identified `method`
//                      (its geometry and joint terms; toolpath::executeCompensatedPath).
// Relative file names resolve against the directory of the config file that gives the key. Each
// file's `robot` must be robot.preset.
//
// Frames. A model file holds its kinematics in the TRACKER frame (tracker_T_base). The world is
// the robot base as the true model identifies it: world_T_tracker = (tracker_T_base of the
// true_model)⁻¹, so the true robot's base is the world origin, and every model file of the run
// (the true model and each group's) is mapped into the world by that same world_T_tracker — the
// files must share one tracker frame (one tracker set-up, e.g. several term sets fitted to the
// same data; a file from another set-up would carry the tracker move as a base error). Without a
// true_model, a group's file is mapped by its own (tracker_T_base)⁻¹. The nominal controller's
// base is the world origin (as in the paper scenario: world = base) and the part is placed by the
// controller, world_T_part = base_T_part of defaultPlacement(preset). The smoothing tool
// (Placement::flange_T_tool) is mounted on every model with toolpath::mountTool() against the
// same calibration target, reflector 0 of the true model (without one: the group file's own), so
// the true robot carries exactly the designed tool and a compensation model the difference of its
// identified reflector. A truth equal to the compensation model (the same file) therefore gives
// zero path error; without compensation (BC) the error at each dwell point is
// FK_true(q) − FK_nominal(q) at the executed joints q (experiments/lib/robot_setup_test.cpp).

#include <string>
#include <vector>

#include "calibration/tracker_model.hpp"
#include "kinematics/perturbed_robot.hpp"
#include "kinematics/robot_model.hpp"
#include "toolpath/execution.hpp"
#include "toolpath/placement.hpp"

namespace smoothsim::experiments {

/// A model file as a config names it: where it was read from and what it holds.
struct RobotModelFile {
  std::string path;      ///< as read (relative names resolved against the config's directory)
  std::string robot;     ///< the file's preset name
  std::string term_set;  ///< "geometric", "geometric+compliance", ... (model_file.hpp)
  calibration::TrackerModel model;
};

/// The robot presets robot.preset accepts (kinematics::robotByName): "tx200", "irb120".
const std::vector<std::string>& robotPresets();

/// Reads the model file `file` that the config key `key` (e.g. "robot.true_model",
/// "group[1].model") names; a relative `file` resolves against `config_dir`. `where` is the
/// message prefix for the key ("exp.toml: key 'robot.true_model' (line 3)"). Throws
/// std::invalid_argument, one line: "<where>: <readModelFile's error>" (missing file, format,
/// version, term set, ...) or "<where>: <file> is a model of robot 'irb120', robot.preset is
/// 'tx200'".
RobotModelFile loadRobotModelFile(const std::string& file, const std::string& config_dir,
                                  const std::string& preset, const std::string& where);

/// The part placement of each preset (the one place for it; `[part]` keys may later override).
/// tx200: toolpath::Placement{} (the paper's bench part, 1.2 m in front of the base). irb120: a
/// 125 mm spindle (about the data's reflector tool, data/irb120_faro: SMR 1 at 124 mm on the
/// flange) and the vertex at (0.38, 0, 0.30) m in the base frame, tool down: inside the IRB120's
/// calibrated workspace (data/irb120_faro: reflector x 0.15–0.6 m, z 0.28–0.66 m, 10–90 %) and its
/// reach (wrist centre ≤ 0.49 m from the shoulder for a Φ80 part with a Φ30 pad and 5 mm overrun,
/// reach 0.58 m), wrist well off its singularity (J5 ≈ 70°).
toolpath::Placement defaultPlacement(const std::string& preset);

/// The execution options of each preset: its IK reference posture (the branch the first dwell
/// point takes). tx200: toolpath::ExecutionOptions{} (0, 30, 90, 0, 60, 0)°; irb120:
/// (0, 20, 0, 0, 70, 0)°, elbow up, tool down over defaultPlacement("irb120")'s part.
toolpath::ExecutionOptions defaultExecutionOptions(const std::string& preset);

/// The world frame of a run with `true_model` (see the header comment): (tracker_T_base)⁻¹.
kinematics::Pose worldTTracker(const RobotModelFile& true_model);

/// The model file's robot in the world frame: identified geometry with world_T_base =
/// world_T_tracker · tracker_T_base, the smoothing tool mounted against `calibration_target`
/// (mountTool), and its compliance / joint-gain terms as joint_deflection (none for a geometric
/// file).
kinematics::PerturbedRobot robotFromModelFile(const RobotModelFile& file,
                                              const kinematics::Pose& world_T_tracker,
                                              const kinematics::Pose& calibration_target,
                                              const toolpath::Placement& placement);

/// Reflector 0 of `file` as a flange pose (translation only): the calibration target mountTool
/// measures every model's tool offset against.
kinematics::Pose calibrationTarget(const RobotModelFile& file);

}  // namespace smoothsim::experiments

#include "experiments/lib/robot_setup.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "calibration/io/model_file.hpp"
#include "common/units.hpp"

namespace smoothsim::experiments {

const std::vector<std::string>& robotPresets() {
  static const std::vector<std::string> kPresets{"tx200", "irb120"};
  return kPresets;
}

RobotModelFile loadRobotModelFile(const std::string& file, const std::string& config_dir,
                                  const std::string& preset, const std::string& where) {
  std::filesystem::path p(file);
  if (p.is_relative() && !config_dir.empty()) p = std::filesystem::path(config_dir) / p;
  const std::string path = p.lexically_normal().string();
  calibration::io::ModelFile read;
  try {
    read = calibration::io::readModelFile(path);
  } catch (const std::exception& e) {  // I/O (runtime_error) and content (invalid_argument)
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
  if (read.robot != preset) {
    throw std::invalid_argument(fmt::format("{}: {} is a model of robot '{}', robot.preset is '{}'",
                                            where, path, read.robot, preset));
  }
  return RobotModelFile{path, read.robot, read.term_set, std::move(read.model)};
}

toolpath::Placement defaultPlacement(const std::string& preset) {
  toolpath::Placement placement;
  if (preset == "irb120") {
    placement.base_T_part = kinematics::Pose::Identity();
    placement.base_T_part.translation() = Eigen::Vector3d(0.38, 0.0, 0.30);
    placement.flange_T_tool = kinematics::Pose::Identity();
    placement.flange_T_tool.translation() = Eigen::Vector3d(0.0, 0.0, 0.125);
  }
  return placement;
}

toolpath::ExecutionOptions defaultExecutionOptions(const std::string& preset) {
  toolpath::ExecutionOptions options;
  if (preset == "irb120") {
    using common::kDeg;
    options.q_reference_start << 0.0, 20.0 * kDeg, 0.0, 0.0, 70.0 * kDeg, 0.0;
  }
  return options;
}

kinematics::Pose worldTTracker(const RobotModelFile& true_model) {
  return true_model.model.identified.world_T_base.inverse();
}

kinematics::Pose calibrationTarget(const RobotModelFile& file) {
  kinematics::Pose target = kinematics::Pose::Identity();
  target.translation() = file.model.identified.flange_T_tool.translation();
  return target;
}

kinematics::PerturbedRobot robotFromModelFile(const RobotModelFile& file,
                                              const kinematics::Pose& world_T_tracker,
                                              const kinematics::Pose& calibration_target,
                                              const toolpath::Placement& placement) {
  kinematics::RobotModel geometric = file.model.identified;
  geometric.world_T_base = world_T_tracker * file.model.identified.world_T_base;
  kinematics::PerturbedRobot robot =
      kinematics::exactRobot(toolpath::mountTool(geometric, calibration_target, placement.flange_T_tool));
  if (file.model.has_compliance || file.model.has_joint_gain) {
    auto model = std::make_shared<const calibration::TrackerModel>(file.model);
    robot.joint_deflection = [model](const kinematics::JointVector& q) -> kinematics::JointVector {
      return calibration::deflectedJoints(*model, q) - q;
    };
  }
  return robot;
}

}  // namespace smoothsim::experiments

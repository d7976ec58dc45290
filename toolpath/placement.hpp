#pragma once
// Where the part sits in front of the robot and how the smoothing tool is mounted (DESIGN.md §4.3).
// Frames: world (the frame of the robot models, e.g. the workcell or tracker frame), base (robot
// base), part (toolpath/path.hpp: vertex origin, z out of the material), flange, tool (origin at
// the pad's contact point, z along the tool axis pointing into the surface).

#include "kinematics/robot_model.hpp"
#include "toolpath/path.hpp"

namespace smoothsim::toolpath {

/// Part and tool placement. Defaults: a part lying on a workbench in front of a TX200, well inside
/// its reach (2.194 m) and inside the 1400 × 2000 × 900 mm workspace box where the robot is
/// calibrated (calibration/scenario.hpp: x 0.3–1.7 m, y ±1 m, z 0.2–1.1 m in the base frame),
/// surface up (optical axis vertical), tool pointing down.
struct Placement {
  /// The part frame in the robot base frame [m]. Default: vertex 1.2 m in front of axis 1, on the
  /// base's x axis, 0.6 m above the base plane; part axes parallel to the base axes. There the
  /// TX200 reaches every dwell point of Exp I–III (Φ up to 150 mm + overrun) tool-down with the
  /// wrist well away from its singularity (J5 ≈ 25–80°) and on one wrist branch; closer to the
  /// robot (x ≈ 1.0 m, z ≈ 0.4 m) J5 passes near 0 and the nearest IK solution flips the wrist.
  kinematics::Pose base_T_part = defaultBaseTPart();
  /// The smoothing tool on the flange [m]: origin at the pad's contact point, z along the tool
  /// axis. Default: a spindle head 0.25 m long on the flange axis (tool z = flange z).
  kinematics::Pose flange_T_tool = defaultFlangeTTool();
  /// false (default): tool x along the line direction of the pass (+u, the feed of even lines) on
  /// every line, so the wrist does not turn 180° at the end of each serpentine line (the pad is
  /// axisymmetric, a path program would not spin the head). true: tool x along each point's own
  /// feed direction; J6 then turns by π at every line end and, when that would pass its ±270°
  /// limit, the nearest IK solution becomes the flipped wrist (different errors line to line).
  bool tool_x_along_feed = false;

  static kinematics::Pose defaultBaseTPart();
  static kinematics::Pose defaultFlangeTTool();
};

/// world_T_part = controller.world_T_base · base_T_part: the part is placed relative to the base
/// where the controller (nominal model) believes it to be; every model must share that world frame.
kinematics::Pose worldTPart(const kinematics::RobotModel& controller, const Placement& placement);

/// The tool pose the path asks for at `point`, in the part frame: origin at the contact point,
/// z = −normal (into the surface), x = the line direction (Placement::tool_x_along_feed),
/// y = z × x.
kinematics::Pose partTTool(const DwellPoint& point, const Placement& placement);

/// `model` with the smoothing tool mounted: flange_T_tool = Translation(δt) · smoothing_tool, where
/// δt = model.flange_T_tool.translation() − calibration_tool.translation() is the model's flange
/// offset relative to the nominal calibration target (for an identified model: the identified
/// tool-translation error, which also absorbs flange errors collinear with it, e.g. Δd_6).
/// Use the nominal calibration target for calibration_tool, the same for every model.
kinematics::RobotModel mountTool(const kinematics::RobotModel& model,
                                 const kinematics::Pose& calibration_tool,
                                 const kinematics::Pose& smoothing_tool);

}  // namespace smoothsim::toolpath

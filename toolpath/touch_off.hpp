#pragma once
// How the operator sets the tool height (DESIGN.md §4.4, issue "What does compensation really
// buy?"). Two references:
//   nominal   — the part is placed by the nominal model, as the paper's NC code is: the constant
//               normal error of the robot over the part reaches the head (F = K_s·(δ0 − e_n)).
//   touch_off — before the run the tool is brought onto the part at one point through the same
//               robot and controller (and, for a compensated group, the same compensation model)
//               as the path; the normal error found there, e_n0, is taken off the commanded height
//               of every dwell point. Lateral and tilt errors are unchanged.
//
// Model of the correction (first order): lowering every target by e_n0 along its normal moves the
// actual tool by e_n0 along the actual tool axis, which differs from the target axis by the tilt
// δθ (~1 mrad), and changes the joints by ~e_n0/reach, so the robot's own error changes by
// ~e_n0 · ‖∂e/∂x‖. applyTouchOff() writes e_n − e_n0 at every point and neglects both;
// tests/toolpath/touch_off_test.cpp re-executes the lowered path through the paper_tx200 robot to
// bound them: for e_n0 = −0.48 mm, 0.21 µm normal (4e-4 of e_n0; 0.04 % of the head's 0.55 mm
// compression), 0.47 µm lateral, 0.7 µrad tilt.

#include <Eigen/Core>

#include <string>
#include <string_view>

#include "kinematics/perturbed_robot.hpp"
#include "kinematics/robot_model.hpp"
#include "toolpath/asphere.hpp"
#include "toolpath/execution.hpp"
#include "toolpath/path.hpp"
#include "toolpath/placement.hpp"

namespace smoothsim::toolpath {

enum class HeightReference {
  kNominal,   ///< "nominal": part placed by the nominal model (the paper; default)
  kTouchOff,  ///< "touch_off": the normal error at the touch-off point is removed
};

/// "nominal" / "touch_off". parseHeightReference throws std::invalid_argument naming `where`
/// (e.g. the config key), the value and the two choices.
std::string_view heightReferenceName(HeightReference reference);
HeightReference parseHeightReference(std::string_view name, std::string_view where);

/// The touch-off as performed: where, the dwell point used, and what the robot reached there.
struct TouchOff {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  ///< touch-off point on the part (x, y) [m]
  DwellPoint point;            ///< the surface point and normal at xy (part frame)
  ExecutedPoint executed;      ///< the tool as the robot put it there
  double normal_error_m = 0.0; ///< e_n0 = executed.error.normal_m: the height correction [m]
};

/// Brings the tool onto `asphere` at `xy_m` through `controller` and `robot` — compensated with
/// `identified` (its geometry and any joint terms) when it is not null, exactly as
/// executeCompensatedPath() does — the way an operator jogs there from the path: the IK starts
/// from the executed joints of the path point nearest to xy (so the touch-off runs on the path's
/// IK branch), and the tool keeps that point's
/// spin about its axis (its feed direction and line parity, partTTool()), since the spin changes
/// which tool-frame errors reach the contact point. `executed_path` is `path` run by the same
/// controller and robot.
/// Throws std::invalid_argument when xy lies outside the clear aperture (naming `where`, the
/// radius and the aperture radius), and std::runtime_error when an IK fails at the touch-off point.
TouchOff touchOff(const Asphere& asphere, const Eigen::Vector2d& xy_m, const Path& path,
                  const Execution& executed_path, const Placement& placement,
                  const kinematics::RobotModel& controller,
                  const kinematics::PerturbedRobot* identified,
                  const kinematics::PerturbedRobot& robot, const ExecutionOptions& options,
                  std::string_view where = "touch-off point");

/// Index of the path point whose (x, y) is nearest to xy_m (ties: the first). Precondition: the
/// path is not empty.
std::size_t nearestPoint(const Path& path, const Eigen::Vector2d& xy_m);

/// The correction: every successfully executed point's error.normal_m −= e_n0 (lateral and tilt
/// unchanged; failed points untouched). See the header comment for what this neglects.
void applyTouchOff(double normal_error_m, Execution* execution);

}  // namespace smoothsim::toolpath

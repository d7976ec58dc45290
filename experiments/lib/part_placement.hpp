#pragma once
// [part] (issue 17 item 3): where the part sits in front of the robot. The part frame (vertex
// origin, optical axis z out of the material; toolpath/path.hpp) in the robot base frame is
//   base_T_part = Translation(position) · Rz(rz) · Ry(ry) · Rx(rx)
// (rotations about the base axes, applied x first). A component the config does not give keeps
// the default placement's (toolpath::Placement: the part 1.2 m in front of a TX200, 0.6 m up,
// surface up). Before anything runs, every dwell point is checked for reachability
// (toolpath/reachability.hpp): an unreachable part is one error naming the dwell point, the joint
// and its limit.

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "toolpath/placement.hpp"

namespace smoothsim::experiments {

/// The [part] keys as given (unset: the default placement's component).
struct PartKeys {
  std::array<std::optional<double>, 3> position_mm;      ///< x, y, z in the base frame [mm]
  std::array<std::optional<double>, 3> orientation_deg;  ///< rx, ry, rz [deg]
};

/// `defaults` with the components the keys give replaced.
toolpath::Placement partPlacement(const PartKeys& keys,
                                  const toolpath::Placement& defaults = toolpath::Placement{});

/// The part's XYZ angles (rx, ry, rz) [deg] of base_T_part's rotation (inverse of the keys').
Eigen::Vector3d partOrientationDeg(const toolpath::Placement& placement);

/// "(1200, 0, 600) mm, (0, 0, 0) deg": the part's position and XYZ angles in the base frame.
std::string describePlacement(const toolpath::Placement& placement);

}  // namespace smoothsim::experiments

#include "experiments/lib/part_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace smoothsim::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// rx, ry, rz [rad] of R = Rz(rz)·Ry(ry)·Rx(rx).
Eigen::Vector3d xyzAngles(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)),
          std::atan2(r(1, 0), r(0, 0))};
}

}  // namespace

toolpath::Placement partPlacement(const PartKeys& keys, const toolpath::Placement& defaults) {
  toolpath::Placement p = defaults;
  const Eigen::Vector3d t0 = defaults.base_T_part.translation();
  const Eigen::Vector3d a0 = xyzAngles(defaults.base_T_part.linear());
  Eigen::Vector3d t, a;
  for (int i = 0; i < 3; ++i) {
    t[i] = keys.position_mm[static_cast<std::size_t>(i)] ? *keys.position_mm[static_cast<std::size_t>(i)] * 1e-3 : t0[i];
    a[i] = keys.orientation_deg[static_cast<std::size_t>(i)] ? *keys.orientation_deg[static_cast<std::size_t>(i)] * kDeg : a0[i];
  }
  const bool rotated = keys.orientation_deg[0] || keys.orientation_deg[1] || keys.orientation_deg[2];
  p.base_T_part.translation() = t;
  if (rotated) {
    p.base_T_part.linear() = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  }
  return p;
}

Eigen::Vector3d partOrientationDeg(const toolpath::Placement& placement) {
  // + 0: the angles of the identity print as 0, not -0.
  return xyzAngles(placement.base_T_part.linear()) / kDeg + Eigen::Vector3d::Zero();
}

std::string describePlacement(const toolpath::Placement& placement) {
  const Eigen::Vector3d t = placement.base_T_part.translation() * 1e3;
  const Eigen::Vector3d a = partOrientationDeg(placement);
  return fmt::format("({:.1f}, {:.1f}, {:.1f}) mm, ({:.2f}, {:.2f}, {:.2f}) deg", t.x(), t.y(),
                     t.z(), a.x(), a.y(), a.z());
}

}  // namespace smoothsim::experiments

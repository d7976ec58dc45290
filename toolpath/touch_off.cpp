#include "toolpath/touch_off.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::toolpath {

std::string_view heightReferenceName(HeightReference reference) {
  return reference == HeightReference::kTouchOff ? "touch_off" : "nominal";
}

HeightReference parseHeightReference(std::string_view name, std::string_view where) {
  if (name == "nominal") return HeightReference::kNominal;
  if (name == "touch_off") return HeightReference::kTouchOff;
  throw std::invalid_argument(
      fmt::format("{} = \"{}\": expected \"nominal\" or \"touch_off\"", where, name));
}

std::size_t nearestPoint(const Path& path, const Eigen::Vector2d& xy_m) {
  std::size_t best = 0;
  double best_d2 = INFINITY;
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const double d2 = (path.points[i].position_m.head<2>() - xy_m).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

TouchOff touchOff(const Asphere& asphere, const Eigen::Vector2d& xy_m, const Path& path,
                  const Execution& executed_path, const Placement& placement,
                  const kinematics::RobotModel& controller,
                  const kinematics::PerturbedRobot* identified,
                  const kinematics::PerturbedRobot& robot, const ExecutionOptions& options,
                  std::string_view where) {
  const double r = xy_m.norm();
  const double r_max = 0.5 * asphere.aperture_diameter_m;
  if (!xy_m.allFinite() || !(r <= r_max)) {
    throw std::invalid_argument(fmt::format(
        "{} = ({}, {}): the touch-off point lies {} mm from the part centre, outside the clear "
        "aperture (radius {} mm)",
        where, xy_m.x() * 1e3, xy_m.y() * 1e3, r * 1e3, r_max * 1e3));
  }
  if (path.points.empty() || executed_path.points.size() != path.points.size()) {
    throw std::invalid_argument(fmt::format("touchOff: path of {} points, execution of {}",
                                            path.points.size(), executed_path.points.size()));
  }
  const std::size_t nearest = nearestPoint(path, xy_m);
  const DwellPoint& template_point = path.points[nearest];
  TouchOff out;
  out.xy_m = xy_m;
  out.point = template_point;  // line, pass and feed direction: the nearest point's tool spin
  out.point.position_m = surfacePoint(asphere, xy_m.x(), xy_m.y());
  out.point.normal = surfaceNormal(asphere, xy_m.x(), xy_m.y());
  const Eigen::Vector3d& n = out.point.normal;
  const Eigen::Vector3d t = template_point.feed_direction - template_point.feed_direction.dot(n) * n;
  out.point.feed_direction = t.normalized();
  out.point.in_aperture = true;

  Path one;
  one.points.push_back(out.point);
  ExecutionOptions from_path = options;
  if (executed_path.points[nearest].ok()) from_path.q_reference_start = executed_path.points[nearest].q;
  const Execution ex =
      identified != nullptr
          ? executeCompensatedPath(one, placement, controller, *identified, robot, from_path)
          : executePath(one, placement, controller, robot, from_path);
  out.executed = ex.points.front();
  if (!out.executed.ok()) {
    throw std::runtime_error(fmt::format("touch-off at ({}, {}) mm ({}): {}", xy_m.x() * 1e3,
                                         xy_m.y() * 1e3, where, out.executed.message));
  }
  out.normal_error_m = out.executed.error.normal_m;
  return out;
}

void applyTouchOff(double normal_error_m, Execution* execution) {
  for (ExecutedPoint& e : execution->points) {
    if (e.ok()) e.error.normal_m -= normal_error_m;
  }
}

}  // namespace smoothsim::toolpath

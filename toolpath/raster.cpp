#include "toolpath/raster.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::toolpath {
namespace {

bool fail(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
  return false;
}

}  // namespace

bool RasterOptions::IsValid(std::string* error) const {
  if (!std::isfinite(pitch_m) || pitch_m <= 0.0) {
    return fail(error, fmt::format("pitch_m = {}, expected > 0", pitch_m));
  }
  if (!std::isfinite(step_m) || step_m <= 0.0 || step_m > pitch_m) {
    return fail(error, fmt::format("step_m = {}, expected in (0, pitch_m = {}]", step_m, pitch_m));
  }
  if (!std::isfinite(feed_m_per_s) || feed_m_per_s <= 0.0) {
    return fail(error, fmt::format("feed_m_per_s = {}, expected > 0", feed_m_per_s));
  }
  if (!std::isfinite(overrun_m) || overrun_m < 0.0) {
    return fail(error, fmt::format("overrun_m = {}, expected >= 0", overrun_m));
  }
  if (!std::isfinite(scan_angle_rad)) {
    return fail(error, fmt::format("scan_angle_rad = {}, expected finite", scan_angle_rad));
  }
  if (passes < 1 || passes > 1000) {
    return fail(error, fmt::format("passes = {}, expected in [1, 1000]", passes));
  }
  if (!std::isfinite(pass_rotation_rad)) {
    return fail(error, fmt::format("pass_rotation_rad = {}, expected finite", pass_rotation_rad));
  }
  if (!std::isfinite(dwell_s) || dwell_s < 0.0) {
    return fail(error, fmt::format("dwell_s = {}, expected >= 0 (0 = step/feed)", dwell_s));
  }
  return true;
}

Path rasterPath(const Asphere& part, const RasterOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("raster options: " + why);

  const double r_aperture = 0.5 * part.aperture_diameter_m;
  const double r_outer = r_aperture + options.overrun_m;
  const int n_lines = static_cast<int>(std::ceil(2.0 * r_outer / options.pitch_m - 1e-12));
  const int half_steps = static_cast<int>(std::ceil(r_outer / options.step_m - 1e-12));
  const double u_max = half_steps * options.step_m;
  const double v_max = 0.5 * (n_lines - 1) * options.pitch_m;
  // The square raster's corner is the farthest point from the vertex the tool visits.
  validateAsphere(part, std::hypot(u_max, v_max), "raster part");

  Path path;
  path.pitch_m = options.pitch_m;
  path.step_m = options.step_m;
  path.feed_m_per_s = options.feed_m_per_s;
  const int points_per_line = 2 * half_steps + 1;
  path.points.reserve(static_cast<std::size_t>(options.passes) * n_lines * points_per_line);

  const double dwell_inner = options.dwell_s > 0.0 ? options.dwell_s
                                                   : options.step_m / options.feed_m_per_s;
  const double dwell_end = options.dwell_s > 0.0 ? options.dwell_s : 0.5 * dwell_inner;

  for (int pass = 0; pass < options.passes; ++pass) {
    const double theta = options.scan_angle_rad + pass * options.pass_rotation_rad;
    const Eigen::Vector2d u_dir(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d v_dir(-u_dir.y(), u_dir.x());
    for (int line = 0; line < n_lines; ++line) {
      const double v = (line - 0.5 * (n_lines - 1)) * options.pitch_m;
      const double direction = (line % 2 == 0) ? 1.0 : -1.0;
      for (int k = 0; k < points_per_line; ++k) {
        // Serpentine: odd lines run from +U to −U.
        const int i = direction > 0 ? k - half_steps : half_steps - k;
        const Eigen::Vector2d xy = i * options.step_m * u_dir + v * v_dir;
        DwellPoint p;
        p.position_m = surfacePoint(part, xy.x(), xy.y());
        p.normal = surfaceNormal(part, xy.x(), xy.y());
        // Tangent of the surface curve above the line: (u, ∇z·u), ∇z = −n_xy / n_z. It lies in
        // the tangent plane and projects onto ±u in x–y (the vertical projection of ±u).
        const Eigen::Vector2d u_feed = direction * u_dir;
        const double dz = -p.normal.head<2>().dot(u_feed) / p.normal.z();
        p.feed_direction = Eigen::Vector3d(u_feed.x(), u_feed.y(), dz).normalized();
        p.dwell_s = (k == 0 || k == points_per_line - 1) ? dwell_end : dwell_inner;
        p.line = line;
        p.pass = pass;
        p.in_aperture = xy.norm() <= r_aperture;
        path.points.push_back(p);
      }
    }
  }
  return path;
}

double processTime(const Path& path) {
  double t = 0.0;
  for (const DwellPoint& p : path.points) t += p.dwell_s;
  return t;
}

}  // namespace smoothsim::toolpath

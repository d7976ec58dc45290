#include "removal/planar_raster.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::removal {

toolpath::Path planarRaster(const PlanarRasterSpec& spec) {
  if (!(spec.pitch_m > 0 && spec.step_m > 0 && spec.feed_m_per_s > 0 && spec.half_width_m > 0) ||
      spec.passes < 1 || !(spec.pass_shift_fraction >= 0 && spec.pass_shift_fraction < 1)) {
    throw std::invalid_argument(fmt::format(
        "planarRaster: need pitch {} > 0, step {} > 0, feed {} > 0, half width {} > 0, passes {} "
        ">= 1, pass shift fraction {} in [0, 1)",
        spec.pitch_m, spec.step_m, spec.feed_m_per_s, spec.half_width_m, spec.passes,
        spec.pass_shift_fraction));
  }
  toolpath::Path path;
  path.pitch_m = spec.pitch_m;
  path.step_m = spec.step_m;
  path.feed_m_per_s = spec.feed_m_per_s;
  const int n_lines = static_cast<int>(std::floor(2 * spec.half_width_m / spec.pitch_m + 1e-9)) + 1;
  const int n_half_points = static_cast<int>(std::floor(spec.half_width_m / spec.step_m + 1e-9));
  const double dwell = spec.step_m / spec.feed_m_per_s;
  for (int pass = 0; pass < spec.passes; ++pass) {
    const bool along_y = spec.rotate_passes && pass % 2 == 1;
    const Eigen::Vector2d u = along_y ? Eigen::Vector2d::UnitY() : Eigen::Vector2d::UnitX();
    const Eigen::Vector2d v(-u.y(), u.x());
    const double shift =
        std::fmod(pass * spec.pass_shift_fraction, 1.0) * spec.pitch_m;
    for (int line = 0; line < n_lines; ++line) {
      const double v_j = (line - 0.5 * (n_lines - 1)) * spec.pitch_m + shift;
      const double dir = line % 2 == 0 ? 1.0 : -1.0;
      for (int i = -n_half_points; i <= n_half_points; ++i) {
        toolpath::DwellPoint p;
        const Eigen::Vector2d xy = spec.centre_m + dir * i * spec.step_m * u + v_j * v;
        p.position_m = Eigen::Vector3d(xy.x(), xy.y(), 0.0);
        p.normal = Eigen::Vector3d::UnitZ();
        p.feed_direction = Eigen::Vector3d(dir * u.x(), dir * u.y(), 0.0);
        p.dwell_s = dwell;
        p.line = line;
        p.pass = pass;
        path.points.push_back(p);
      }
    }
  }
  return path;
}

}  // namespace smoothsim::removal

#include "metrology/profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smoothsim::metrology {
namespace {

// Snaps t ∈ [0, 1) within 1e-9 of a node to the node, so samples on pixel rows/columns need only
// the pixels with non-zero weight.
constexpr double kSnap = 1e-9;

// Integer cell and fractional position along one axis; false if outside the grid.
bool locate(double index, Eigen::Index n, Eigen::Index& i0, double& t) {
  const double nearest = std::round(index);
  if (std::abs(index - nearest) <= kSnap) {
    if (nearest < 0.0 || nearest > static_cast<double>(n - 1)) return false;
    i0 = static_cast<Eigen::Index>(nearest);
    t = 0.0;
    return true;
  }
  const double fl = std::floor(index);
  if (fl < 0.0 || fl + 1.0 > static_cast<double>(n - 1)) return false;
  i0 = static_cast<Eigen::Index>(fl);
  t = index - fl;
  return true;
}

}  // namespace

Profile profile(const Surface& surface, const Mask& mask, const Eigen::Vector2d& start_m,
                const Eigen::Vector2d& end_m, double step_m) {
  if (mask.rows() != surface.ny() || mask.cols() != surface.nx()) {
    throw std::invalid_argument("profile: mask is " + std::to_string(mask.rows()) + " x " +
                                std::to_string(mask.cols()) + ", surface is " +
                                std::to_string(surface.ny()) + " x " +
                                std::to_string(surface.nx()));
  }
  if (!start_m.allFinite() || !end_m.allFinite() || !std::isfinite(step_m)) {
    throw std::invalid_argument("profile: line end points and step must be finite");
  }
  const double length = (end_m - start_m).norm();
  if (!(length > 0.0)) throw std::invalid_argument("profile: the line has zero length");
  Profile p;
  p.step_m = step_m > 0.0 ? step_m : std::min(surface.dx_m, surface.dy_m);
  const Eigen::Vector2d dir = (end_m - start_m) / length;
  const auto n_samples = static_cast<Eigen::Index>(std::floor(length / p.step_m + 1e-9)) + 1;
  auto usable = [&](Eigen::Index iy, Eigen::Index ix) {
    return mask(iy, ix) && surface.valid(iy, ix);
  };
  for (Eigen::Index k = 0; k < n_samples; ++k) {
    const double s = static_cast<double>(k) * p.step_m;
    const Eigen::Vector2d q = start_m + s * dir;
    Eigen::Index ix0 = 0;
    Eigen::Index iy0 = 0;
    double tx = 0.0;
    double ty = 0.0;
    if (!locate((q.x() - surface.x0_m) / surface.dx_m, surface.nx(), ix0, tx) ||
        !locate((q.y() - surface.y0_m) / surface.dy_m, surface.ny(), iy0, ty)) {
      continue;
    }
    const Eigen::Index ix1 = tx > 0.0 ? ix0 + 1 : ix0;
    const Eigen::Index iy1 = ty > 0.0 ? iy0 + 1 : iy0;
    if (!(usable(iy0, ix0) && usable(iy0, ix1) && usable(iy1, ix0) && usable(iy1, ix1))) continue;
    const auto& z = surface.height_m;
    const double value = (1.0 - ty) * ((1.0 - tx) * z(iy0, ix0) + tx * z(iy0, ix1)) +
                         ty * ((1.0 - tx) * z(iy1, ix0) + tx * z(iy1, ix1));
    p.s_m.push_back(s);
    p.x_m.push_back(q.x());
    p.y_m.push_back(q.y());
    p.z_m.push_back(value);
  }
  if (!p.z_m.empty()) {
    const auto [lo, hi] = std::minmax_element(p.z_m.begin(), p.z_m.end());
    p.pv_m = *hi - *lo;
    double sum = 0.0;
    for (double z : p.z_m) sum += z;
    p.mean_m = sum / static_cast<double>(p.z_m.size());
    double ss = 0.0;
    for (double z : p.z_m) ss += (z - p.mean_m) * (z - p.mean_m);
    p.rms_m = std::sqrt(ss / static_cast<double>(p.z_m.size()));
  }
  return p;
}

Profile profile(const Surface& surface, const Eigen::Vector2d& start_m,
                const Eigen::Vector2d& end_m, double step_m) {
  return profile(surface, surface.valid, start_m, end_m, step_m);
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> lineThrough(const Eigen::Vector2d& centre_m,
                                                        double angle_rad, double length_m) {
  const Eigen::Vector2d half = 0.5 * length_m * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
  return {centre_m - half, centre_m + half};
}

}  // namespace smoothsim::metrology

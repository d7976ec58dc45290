#include "removal/pad_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::removal {

PadKernel makePadKernel(const Tool& tool, const Eigen::Vector2d& feed_velocity_m_per_s,
                        double dx_m, double dy_m) {
  const double radius = tool.padRadius();
  if (!(dx_m > 0.0 && dy_m > 0.0 && dx_m <= radius / 4 && dy_m <= radius / 4)) {
    throw std::invalid_argument(fmt::format(
        "makePadKernel: grid spacing {} x {} m must be positive and at most pad radius/4 = {} m",
        dx_m, dy_m, radius / 4));
  }
  const double e = tool.orbit_radius_m > 0.0 && tool.orbit_rpm > 0.0 ? tool.orbit_radius_m : 0.0;
  const int phases = e > 0.0 ? 16 : 1;  // even: the averaged χ stays point-symmetric
  const double h = std::sqrt(dx_m * dy_m);
  const double omega = tool.spinRadPerS();
  const double orbit_omega = tool.orbitRadPerS();
  const bool gaussian = tool.contact_profile == ContactProfile::kGaussian;
  const double inv_two_sigma2 = gaussian ? 0.5 / (tool.gaussian_sigma_m * tool.gaussian_sigma_m)
                                         : 0.0;

  PadKernel k;
  k.dx_m = dx_m;
  k.dy_m = dy_m;
  k.reach_m = radius + e + h;
  k.feed_velocity_m_per_s = feed_velocity_m_per_s;
  k.half_x = static_cast<Eigen::Index>(std::ceil(k.reach_m / dx_m)) + 1;
  k.half_y = static_cast<Eigen::Index>(std::ceil(k.reach_m / dy_m)) + 1;
  const Eigen::Index nx = 2 * k.half_x + 1;
  const Eigen::Index ny = 2 * k.half_y + 1;
  k.weight = metrology::Grid::Zero(ny, nx);
  k.speed_weight = metrology::Grid::Zero(ny, nx);
  for (int ph = 0; ph < phases; ++ph) {
    const double phi = 2.0 * std::numbers::pi * ph / phases;
    const Eigen::Vector2d centre = e * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    // Orbit velocity of the pad centre: Ω ẑ × centre.
    const Eigen::Vector2d v_centre =
        feed_velocity_m_per_s + orbit_omega * Eigen::Vector2d(-centre.y(), centre.x());
    for (Eigen::Index iy = 0; iy < ny; ++iy) {
      for (Eigen::Index ix = 0; ix < nx; ++ix) {
        const Eigen::Vector2d rho(static_cast<double>(ix - k.half_x) * dx_m,
                                  static_cast<double>(iy - k.half_y) * dy_m);
        const Eigen::Vector2d rel = rho - centre;
        const double r = rel.norm();
        double chi = std::clamp((radius - r) / h + 0.5, 0.0, 1.0);
        if (chi <= 0.0) continue;
        if (gaussian) chi *= std::exp(-r * r * inv_two_sigma2);
        const Eigen::Vector2d v = v_centre + omega * Eigen::Vector2d(-rel.y(), rel.x());
        k.weight(iy, ix) += chi / phases;
        k.speed_weight(iy, ix) += chi * v.norm() / phases;
      }
    }
  }
  k.speed_weight_x.resize(ny, nx);
  k.speed_weight_y.resize(ny, nx);
  k.weight_x.resize(ny, nx);
  k.weight_y.resize(ny, nx);
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    const double ry = static_cast<double>(iy - k.half_y) * dy_m;
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      const double rx = static_cast<double>(ix - k.half_x) * dx_m;
      k.speed_weight_x(iy, ix) = rx * k.speed_weight(iy, ix);
      k.speed_weight_y(iy, ix) = ry * k.speed_weight(iy, ix);
      k.weight_x(iy, ix) = rx * k.weight(iy, ix);
      k.weight_y(iy, ix) = ry * k.weight(iy, ix);
    }
  }
  const double sum_w = k.weight.sum();
  k.area_m2 = sum_w * dx_m * dy_m;
  k.mean_speed_m_per_s = sum_w > 0.0 ? k.speed_weight.sum() / sum_w : 0.0;
  return k;
}

}  // namespace smoothsim::removal

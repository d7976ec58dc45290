#include "removal/pad_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace smoothsim::removal {

PadKernel makePadKernel(const Tool& tool, double feed_speed_m_per_s, double dx_m, double dy_m) {
  const double radius = tool.padRadius();
  if (!(dx_m > 0.0 && dy_m > 0.0 && dx_m <= radius / 4 && dy_m <= radius / 4)) {
    throw std::invalid_argument(fmt::format(
        "makePadKernel: grid spacing {} x {} m must be positive and at most pad radius/4 = {} m",
        dx_m, dy_m, radius / 4));
  }
  if (!(feed_speed_m_per_s >= 0.0 && std::isfinite(feed_speed_m_per_s))) {
    throw std::invalid_argument(
        fmt::format("makePadKernel: feed speed {} m/s must be finite and >= 0", feed_speed_m_per_s));
  }
  constexpr int kFeedDirections = 32;
  std::vector<Eigen::Vector2d> feeds;
  for (int a = 0; a < (feed_speed_m_per_s > 0.0 ? kFeedDirections : 1); ++a) {
    const double angle = 2.0 * std::numbers::pi * a / kFeedDirections;
    feeds.emplace_back(feed_speed_m_per_s * std::cos(angle), feed_speed_m_per_s * std::sin(angle));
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
  k.feed_speed_m_per_s = feed_speed_m_per_s;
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
    const Eigen::Vector2d v_orbit = orbit_omega * Eigen::Vector2d(-centre.y(), centre.x());
    for (Eigen::Index iy = 0; iy < ny; ++iy) {
      for (Eigen::Index ix = 0; ix < nx; ++ix) {
        const Eigen::Vector2d rho(static_cast<double>(ix - k.half_x) * dx_m,
                                  static_cast<double>(iy - k.half_y) * dy_m);
        const Eigen::Vector2d rel = rho - centre;
        const double r = rel.norm();
        double chi = std::clamp((radius - r) / h + 0.5, 0.0, 1.0);
        if (chi <= 0.0) continue;
        if (gaussian) chi *= std::exp(-r * r * inv_two_sigma2);
        const Eigen::Vector2d v_pad = v_orbit + omega * Eigen::Vector2d(-rel.y(), rel.x());
        double speed = 0.0;
        for (const Eigen::Vector2d& feed : feeds) speed += (v_pad + feed).norm();
        speed /= static_cast<double>(feeds.size());
        k.weight(iy, ix) += chi / phases;
        k.speed_weight(iy, ix) += chi * speed / phases;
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

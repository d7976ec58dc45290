#pragma once
// Helpers shared by the removal tests: flat square parts, interior statistics, ripple fits.

#include <Eigen/Dense>

#include <cmath>
#include <numbers>

#include "metrology/surface.hpp"

namespace smoothsim::removal::test {

/// A square, fully valid surface of half width `half_m` (odd pixel count, centred on 0).
inline metrology::Surface flatSquare(double half_m, double dx_m) {
  const auto n = 2 * static_cast<Eigen::Index>(std::lround(half_m / dx_m)) + 1;
  return metrology::makeCenteredSurface(n, n, dx_m, dx_m);
}

/// Mean, min and max of `g` over pixels with |x|, |y| ≤ half_m.
struct BoxStats {
  double mean = 0, min = 1e300, max = -1e300;
  long n = 0;
};
inline BoxStats boxStats(const metrology::Grid& g, const metrology::Surface& s, double half_m) {
  BoxStats b;
  double sum = 0;
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      if (std::abs(s.x(ix)) > half_m || std::abs(s.y(iy)) > half_m) continue;
      sum += g(iy, ix);
      b.min = std::min(b.min, g(iy, ix));
      b.max = std::max(b.max, g(iy, ix));
      ++b.n;
    }
  }
  b.mean = sum / static_cast<double>(b.n);
  return b;
}

/// Amplitude of a·sin(2πx/λ) + b·cos(2πx/λ) + c fitted by least squares over |x|, |y| ≤ half_m.
inline double sineAmplitude(const metrology::Surface& s, double wavelength_m, double half_m) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      if (std::abs(s.x(ix)) > half_m || std::abs(s.y(iy)) > half_m) continue;
      const double arg = 2 * std::numbers::pi * s.x(ix) / wavelength_m;
      const Eigen::Vector3d row(std::sin(arg), std::cos(arg), 1.0);
      ata += row * row.transpose();
      atb += row * s.height_m(iy, ix);
    }
  }
  const Eigen::Vector3d c = ata.ldlt().solve(atb);
  return std::hypot(c(0), c(1));
}

}  // namespace smoothsim::removal::test

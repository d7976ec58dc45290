#include "metrology/resample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace smoothsim::metrology {
namespace {

/// Keys' cubic convolution kernel, a = −0.5 (Keys 1981, eq. 15).
double keys(double x) {
  constexpr double a = -0.5;
  x = std::abs(x);
  if (x <= 1.0) return ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0;
  if (x < 2.0) return ((a * x - 5.0 * a) * x + 8.0 * a) * x - 4.0 * a;
  return 0.0;
}

/// Fractional pixel coordinate, snapped to the integer within 1e-9 px so that a pixel centre of
/// the same grid gets the weights (0, 1, 0, 0) exactly despite rounding of x0 + i·dx.
double snapped(double u) {
  const double r = std::round(u);
  return std::abs(u - r) < 1e-9 ? r : u;
}

void checkSource(const Surface& source) {
  if (!(source.dx_m > 0.0 && source.dy_m > 0.0)) {
    throw std::invalid_argument("resample: source spacings must be > 0");
  }
  if (source.validCount() == 0) throw std::invalid_argument("resample: the source has no valid pixel");
}

Surface emptyLike(const Surface& target) {
  Surface out = target;
  out.height_m = Grid::Zero(target.ny(), target.nx());
  out.valid = Mask::Constant(target.ny(), target.nx(), false);
  return out;
}

Surface bicubic(const Surface& s, const Surface& target, const Placement2d& placement) {
  Surface out = emptyLike(target);
  for (Eigen::Index iy = 0; iy < out.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < out.nx(); ++ix) {
      const Eigen::Vector2d p = placement.sourceOf({out.x(ix), out.y(iy)});
      const double u = snapped((p.x() - s.x0_m) / s.dx_m);
      const double v = snapped((p.y() - s.y0_m) / s.dy_m);
      if (!(u > -1.0 && v > -1.0 && u < static_cast<double>(s.nx()) &&
            v < static_cast<double>(s.ny()))) {
        continue;  // outside the source grid (and not finite)
      }
      const auto i0 = static_cast<Eigen::Index>(std::floor(u));
      const auto j0 = static_cast<Eigen::Index>(std::floor(v));
      const double tu = u - static_cast<double>(i0), tv = v - static_cast<double>(j0);
      const std::array<double, 4> wu{keys(tu + 1.0), keys(tu), keys(1.0 - tu), keys(2.0 - tu)};
      const std::array<double, 4> wv{keys(tv + 1.0), keys(tv), keys(1.0 - tv), keys(2.0 - tv)};
      double z = 0.0;
      bool ok = true;
      for (int b = 0; b < 4 && ok; ++b) {
        if (wv[b] == 0.0) continue;
        const Eigen::Index jy = j0 - 1 + b;
        for (int a = 0; a < 4; ++a) {
          if (wu[a] == 0.0) continue;
          const Eigen::Index jx = i0 - 1 + a;
          if (jy < 0 || jx < 0 || jy >= s.ny() || jx >= s.nx() || !s.valid(jy, jx)) {
            ok = false;
            break;
          }
          z += wv[b] * wu[a] * s.height_m(jy, jx);
        }
      }
      if (!ok) continue;
      out.height_m(iy, ix) = z;
      out.valid(iy, ix) = true;
    }
  }
  return out;
}

Surface area(const Surface& s, const Surface& target, const Placement2d& placement) {
  Surface out = emptyLike(target);
  Eigen::Array<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> count =
      Eigen::Array<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Zero(
          out.ny(), out.nx());
  for (Eigen::Index jy = 0; jy < s.ny(); ++jy) {
    for (Eigen::Index jx = 0; jx < s.nx(); ++jx) {
      if (!s.valid(jy, jx)) continue;
      const Eigen::Vector2d p = placement.targetOf({s.x(jx), s.y(jy)});
      const double u = std::round((p.x() - out.x0_m) / out.dx_m);
      const double v = std::round((p.y() - out.y0_m) / out.dy_m);
      if (!(u >= 0.0 && v >= 0.0 && u < static_cast<double>(out.nx()) &&
            v < static_cast<double>(out.ny()))) {
        continue;
      }
      const auto ix = static_cast<Eigen::Index>(u), iy = static_cast<Eigen::Index>(v);
      out.height_m(iy, ix) += s.height_m(jy, jx);
      ++count(iy, ix);
    }
  }
  out.valid = count > 0;
  out.height_m = out.valid.select(out.height_m / count.cast<double>().max(1.0), 0.0);
  return out;
}

}  // namespace

Eigen::Vector2d Placement2d::sourceOf(const Eigen::Vector2d& p_target_m) const {
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
  const Eigen::Vector2d d = p_target_m - offset_m;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

Eigen::Vector2d Placement2d::targetOf(const Eigen::Vector2d& p_source_m) const {
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
  return Eigen::Vector2d(c * p_source_m.x() - s * p_source_m.y(),
                         s * p_source_m.x() + c * p_source_m.y()) +
         offset_m;
}

std::string resampleMethodName(ResampleMethod method) {
  return method == ResampleMethod::kArea ? "area" : "bicubic";
}

ResampleMethod chooseResampleMethod(const Surface& source, double target_dx_m, double target_dy_m,
                                    double area_ratio) {
  const double ratio = std::max(target_dx_m / source.dx_m, target_dy_m / source.dy_m);
  return ratio > area_ratio ? ResampleMethod::kArea : ResampleMethod::kBicubic;
}

Surface resample(const Surface& source, const Surface& target, const Placement2d& placement,
                 ResampleMethod method) {
  checkSource(source);
  return method == ResampleMethod::kArea ? area(source, target, placement)
                                         : bicubic(source, target, placement);
}

}  // namespace smoothsim::metrology

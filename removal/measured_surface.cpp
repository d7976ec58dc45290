#include "removal/measured_surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "metrology/detrend.hpp"
#include "metrology/harmonic_fill.hpp"
#include "metrology/zernike.hpp"

namespace smoothsim::removal {
namespace {

/// The map's grid rectangle (pixel edges) in the part frame, as [x_min, x_max, y_min, y_max]:
/// the bounding box of its four corners under the placement.
std::array<double, 4> mapExtent(const metrology::Surface& map, const metrology::Placement2d& p) {
  const double x0 = map.x0_m - 0.5 * map.dx_m, x1 = map.x(map.nx() - 1) + 0.5 * map.dx_m;
  const double y0 = map.y0_m - 0.5 * map.dy_m, y1 = map.y(map.ny() - 1) + 0.5 * map.dy_m;
  std::array<double, 4> box{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0),
                                   Eigen::Vector2d(x0, y1), Eigen::Vector2d(x1, y1)}) {
    const Eigen::Vector2d q = p.targetOf(c);
    box = {std::min(box[0], q.x()), std::max(box[1], q.x()), std::min(box[2], q.y()),
           std::max(box[3], q.y())};
  }
  return box;
}

/// True if the part point lies on the map's grid (inside its pixel edges).
bool onMap(const metrology::Surface& map, const metrology::Placement2d& p, const Eigen::Vector2d& q) {
  const Eigen::Vector2d s = p.sourceOf(q);
  const double u = (s.x() - map.x0_m) / map.dx_m, v = (s.y() - map.y0_m) / map.dy_m;
  return u >= -0.5 && v >= -0.5 && u <= static_cast<double>(map.nx()) - 0.5 &&
         v <= static_cast<double>(map.ny()) - 0.5;
}

}  // namespace

bool MeasuredSurfaceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (const int j : remove_terms) {
    if (j < 1 || j > metrology::kFringeTermCount) {
      return fail(fmt::format("remove_terms: {} outside [1, {}]", j, metrology::kFringeTermCount));
    }
  }
  if (!placement.offset_m.allFinite() || !(std::abs(placement.offset_m.x()) <= 2.0) ||
      !(std::abs(placement.offset_m.y()) <= 2.0)) {
    return fail("placement.offset_m: each coordinate must be finite and within [-2, 2] m");
  }
  if (!(std::abs(placement.rotation_rad) <= 8.0)) {
    return fail(fmt::format("placement.rotation_rad: {} outside [-8, 8]", placement.rotation_rad));
  }
  if (!(clear_aperture_diameter_m >= 0.0 && clear_aperture_diameter_m <= 2.0)) {
    return fail(fmt::format("clear_aperture_diameter_m: {} outside [0, 2]", clear_aperture_diameter_m));
  }
  if (!(max_fill_fraction >= 0.0 && max_fill_fraction <= 1.0)) {
    return fail(fmt::format("max_fill_fraction: {} outside [0, 1]", max_fill_fraction));
  }
  if (!(area_ratio >= 1.0 && area_ratio <= 1e3)) {
    return fail(fmt::format("area_ratio: {} outside [1, 1000]", area_ratio));
  }
  return true;
}

MeasuredSurface measuredInitialSurface(const metrology::Surface& map,
                                       const MeasuredSurfaceOptions& options,
                                       const InitialSurfaceSpec& grid) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("measuredInitialSurface: " + error);
  InitialSurfaceSpec geometry = grid;  // only the part and its grid are used
  geometry.ripple.pattern = RipplePattern::kNone;
  geometry.background.rms_m = 0.0;
  if (!geometry.IsValid(&error)) throw std::invalid_argument("measuredInitialSurface: " + error);
  if (map.validCount() == 0) throw std::invalid_argument("the map has no valid pixel");
  const double ca_d = options.clear_aperture_diameter_m > 0.0 ? options.clear_aperture_diameter_m
                                                              : grid.part_diameter_m;
  if (ca_d > grid.part_diameter_m * (1.0 + 1e-12)) {
    throw std::invalid_argument(fmt::format("the clear aperture Φ{:g} mm exceeds the part Φ{:g} mm",
                                            ca_d * 1e3, grid.part_diameter_m * 1e3));
  }
  MeasuredSurface out;
  MeasuredSurfaceSummary& sum = out.summary;
  sum.map_nx = map.nx();
  sum.map_ny = map.ny();
  sum.map_invalid = map.nx() * map.ny() - map.validCount();

  const metrology::DetrendResult detrended = metrology::detrend(map, options.remove_terms);
  sum.removed_coefficients_m.assign(detrended.fit.coefficients_m.data(),
                                    detrended.fit.coefficients_m.data() +
                                        detrended.fit.coefficients_m.size());
  const metrology::Surface part = partGrid(grid.part_diameter_m, grid.spacing_m);
  sum.spacing_ratio = std::max(part.dx_m / map.dx_m, part.dy_m / map.dy_m);
  sum.method = metrology::chooseResampleMethod(map, part.dx_m, part.dy_m, options.area_ratio);
  const metrology::Surface sampled =
      metrology::resample(detrended.surface, part, options.placement, sum.method);

  // Coverage of the clear aperture, then the fill of the whole part.
  const double ca_r = 0.5 * ca_d;
  for (Eigen::Index iy = 0; iy < part.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < part.nx(); ++ix) {
      if (!part.valid(iy, ix)) continue;
      ++sum.part_pixels;
      const Eigen::Vector2d q(part.x(ix), part.y(iy));
      const bool in_aperture = q.norm() <= ca_r;
      if (in_aperture && !onMap(map, options.placement, q)) {
        const auto box = mapExtent(map, options.placement);
        throw std::invalid_argument(fmt::format(
            "the map covers x {:.3f}..{:.3f} mm, y {:.3f}..{:.3f} mm on the part, not the clear "
            "aperture Φ{:g} mm (its point ({:.3f}, {:.3f}) mm is off the map)",
            box[0] * 1e3, box[1] * 1e3, box[2] * 1e3, box[3] * 1e3, ca_d * 1e3, q.x() * 1e3,
            q.y() * 1e3));
      }
      if (in_aperture) ++sum.aperture_pixels;
      if (!sampled.valid(iy, ix)) {
        ++sum.filled_pixels;
        if (in_aperture) ++sum.filled_in_aperture;
      }
    }
  }
  const double fill_fraction =
      static_cast<double>(sum.filled_in_aperture) / static_cast<double>(sum.aperture_pixels);
  if (fill_fraction > options.max_fill_fraction) {
    throw std::invalid_argument(fmt::format(
        "the map has no data at {} of the {} pixels of the clear aperture Φ{:g} mm ({:.2f} %, "
        "more than the {:g} % that may be filled)",
        sum.filled_in_aperture, sum.aperture_pixels, ca_d * 1e3, 100.0 * fill_fraction,
        100.0 * options.max_fill_fraction));
  }
  metrology::Surface on_part = sampled;
  on_part.valid = sampled.valid && part.valid;
  on_part.height_m = on_part.valid.select(sampled.height_m, 0.0);
  out.surface = metrology::harmonicFill(on_part, part.valid).surface;
  return out;
}

}  // namespace smoothsim::removal

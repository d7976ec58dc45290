#pragma once
// A measured start surface (issue 17): a height map read from an interferometer file placed on
// the part and resampled onto the simulation grid of InitialSurfaceSpec (part diameter and
// spacing; its ripple and background are not used). Steps:
//   1. remove the Fringe terms `remove_terms` by least squares over the map's valid pixels
//      (metrology::detrend: the code `smoothsim measure --remove` runs);
//   2. place the map on the part (Placement2d: rotation about the map's origin, then offset);
//   3. resample (metrology::resample: bicubic, or the area average when the simulation grid is
//      more than `area_ratio` map pixels wide);
//   4. refuse a map that does not cover the clear aperture (a pixel of the clear aperture
//      outside the map's grid, or more than max_fill_fraction of its pixels without data);
//   5. fill the part's pixels without data (dropouts, the rim beyond the map) by harmonic
//      interpolation (metrology::harmonicFill), and count them.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "metrology/resample.hpp"
#include "metrology/surface.hpp"
#include "removal/initial_surface.hpp"

namespace smoothsim::removal {

struct MeasuredSurfaceOptions {
  /// Fringe indices removed over the map's valid pixels before placement, [1, 37]
  /// ([surface] file_remove; default piston and tilt, as `measure --remove`).
  std::vector<int> remove_terms = {1, 2, 3};
  /// The map on the part: p_part = R(rotation)·p_map + offset, p_map in the file's coordinates
  /// ([surface] file_offset_mm, file_rotation_deg; default: the map's origin on the part centre).
  metrology::Placement2d placement;
  /// Diameter of the clear aperture the map must cover [m], centred on the part, (0, part
  /// diameter]; 0 = the whole part. Experiments: aperture_fraction × part diameter.
  double clear_aperture_diameter_m = 0.0;
  /// Largest fraction of the clear aperture's pixels that may be filled, [0, 1] ([surface]
  /// file_max_fill_percent / 100; default 5 %: dropouts, not a missing zone).
  double max_fill_fraction = 0.05;
  /// Simulation pixel / map pixel above which the area average replaces bicubic, ≥ 1 (default 2:
  /// up to 2 map pixels per simulation pixel, bicubic keeps the band without aliasing it).
  double area_ratio = 2.0;

  bool IsValid(std::string* error) const;
};

struct MeasuredSurfaceSummary {
  metrology::ResampleMethod method = metrology::ResampleMethod::kBicubic;
  double spacing_ratio = 1.0;          ///< simulation spacing / map spacing (larger of x, y)
  Eigen::Index map_nx = 0, map_ny = 0;  ///< the map as read [px]
  Eigen::Index map_invalid = 0;         ///< its invalid pixels
  Eigen::Index part_pixels = 0;         ///< simulation pixels on the part
  Eigen::Index aperture_pixels = 0;     ///< of which inside the clear aperture
  Eigen::Index filled_pixels = 0;       ///< part pixels without data, filled (harmonic)
  Eigen::Index filled_in_aperture = 0;  ///< of which inside the clear aperture
  std::vector<double> removed_coefficients_m;  ///< of remove_terms, in their order [m]
};

struct MeasuredSurface {
  metrology::Surface surface;  ///< on the grid of makeInitialSurface(grid), valid = the part
  MeasuredSurfaceSummary summary;
};

/// The start surface from `map` (heights [m], explicit mask, as metrology/io reads it).
/// Throws std::invalid_argument if the options or the grid are invalid, or (one line, with the
/// map's extent in the part frame) if the map does not cover the clear aperture.
MeasuredSurface measuredInitialSurface(const metrology::Surface& map,
                                       const MeasuredSurfaceOptions& options,
                                       const InitialSurfaceSpec& grid);

}  // namespace smoothsim::removal

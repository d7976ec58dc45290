#pragma once
// A planar serpentine raster over a square region, for tests, benchmarks and the `simulate`
// command on a flat-projected part. (The raster over the asphere, run through the robot, is
// toolpath::rasterPath; this one needs no robot or asphere.)

#include <Eigen/Core>

#include "toolpath/path.hpp"

namespace smoothsim::removal {

struct PlanarRasterSpec {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  ///< centre of the raster [m]
  double half_width_m = 0.1;   ///< lines span |u| ≤ half_width, lines sit at |v| ≤ half_width [m]
  double pitch_m = 8e-3;       ///< line spacing [m], > 0
  double step_m = 0.5e-3;      ///< dwell-point spacing along a line [m], > 0
  double feed_m_per_s = 20e-3; ///< feed [m/s], > 0: dwell = step/feed at every point
  int passes = 1;              ///< passes, ≥ 1
  bool rotate_passes = false;  ///< odd passes run along y instead of x
  /// Shift of the lines of pass p by p·pass_shift_fraction·pitch across the lines, to spread
  /// the path ripple of successive passes; [0, 1).
  double pass_shift_fraction = 0.0;
};

/// Lines along x (odd passes along y if rotate_passes), serpentine (even lines +u, odd −u), at
/// v_j = centre + (j − (N−1)/2)·pitch + shift, N = ⌊2·half_width/pitch⌋ + 1; points at
/// u_i = i·step for |u_i| ≤ half_width. z = 0, normal +z. Throws std::invalid_argument on a
/// non-positive pitch/step/feed/half width or passes < 1.
toolpath::Path planarRaster(const PlanarRasterSpec& spec);

}  // namespace smoothsim::removal

#pragma once
// Cross-section profiles along a straight line (paper Exp II: cross-section PV and rms).

#include "metrology/surface.hpp"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace smoothsim::metrology {

/// A cross-section: only the samples that could be interpolated from valid pixels.
struct Profile {
  std::vector<double> s_m;  ///< distance from the line start [m], increasing
  std::vector<double> x_m;  ///< sample x [m]
  std::vector<double> y_m;  ///< sample y [m]
  std::vector<double> z_m;  ///< bilinearly interpolated height [m]
  double step_m = 0.0;      ///< nominal spacing of the samples along the line [m]
  double pv_m = 0.0;        ///< max − min of z_m [m] (0 if empty)
  double rms_m = 0.0;       ///< std about the mean of z_m, population form [m] (0 if empty)
  double mean_m = 0.0;      ///< mean of z_m [m]
};

/// Samples the line from start_m to end_m at s = 0, step, 2·step, … ≤ length (the end point is
/// included when the length is a multiple of the step to within 1e-9). Each sample is the bilinear
/// interpolation of the four surrounding pixel centres; a sample is kept only if all four pixels
/// are valid in `mask` AND surface.valid (a sample exactly on a pixel row/column needs only the
/// pixels with non-zero weight) and inside the grid. step_m ≤ 0 means min(dx, dy).
/// Throws std::invalid_argument on a zero-length line, non-finite input or mask shape mismatch.
Profile profile(const Surface& surface, const Mask& mask, const Eigen::Vector2d& start_m,
                const Eigen::Vector2d& end_m, double step_m = 0.0);
/// profile over surface.valid.
Profile profile(const Surface& surface, const Eigen::Vector2d& start_m,
                const Eigen::Vector2d& end_m, double step_m = 0.0);

/// The line of length length_m through centre_m at angle angle_rad from +x (towards +y):
/// {start, end} = centre ∓ length/2·(cos, sin).
std::pair<Eigen::Vector2d, Eigen::Vector2d> lineThrough(const Eigen::Vector2d& centre_m,
                                                        double angle_rad, double length_m);

}  // namespace smoothsim::metrology

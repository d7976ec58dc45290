#pragma once
// Resampling of a surface map onto another grid under a 2-D placement (rotation + offset), for a
// measured start surface (issue 17). Two methods, chosen by the spacing ratio:
//  - bicubic: Keys' cubic convolution (a = −0.5; Keys, IEEE Trans. ASSP 29(6), 1981, eq. 15),
//    third-order accurate (quadratic surfaces are reproduced exactly), interpolating (at a
//    source pixel centre the weights are 1, 0, 0, 0: the same grid gives the source heights);
//    OpenCV's INTER_CUBIC is the same kernel with a = −0.75 (first order). For a target grid
//    finer than the source or of similar spacing.
//  - area: the mean of the valid source pixels whose centres fall inside each target pixel (a
//    box average over the target pixel, as OpenCV's INTER_AREA for an integer ratio). For a
//    target much coarser than the source, where point sampling would alias the content between
//    the two Nyquist frequencies into the band.
// The core stays pure (DESIGN.md §2: no OpenCV here); tests/metrology/resample_test.cpp checks
// the closed-form properties of both.

#include <Eigen/Core>

#include <string>

#include "metrology/surface.hpp"

namespace smoothsim::metrology {

/// Where the source map lies in the target frame: p_target = R(rotation_rad)·p_source + offset_m,
/// with p_source in the source's own coordinates (Surface::x(ix), y(iy)), R counter-clockwise.
struct Placement2d {
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  ///< source origin in the target frame [m]
  double rotation_rad = 0.0;                           ///< rotation about the source origin [rad]

  /// p_source of a target point (the inverse placement).
  [[nodiscard]] Eigen::Vector2d sourceOf(const Eigen::Vector2d& p_target_m) const;
  /// p_target of a source point.
  [[nodiscard]] Eigen::Vector2d targetOf(const Eigen::Vector2d& p_source_m) const;
};

enum class ResampleMethod { kBicubic, kArea };

/// "bicubic" or "area".
[[nodiscard]] std::string resampleMethodName(ResampleMethod method);

/// The method for a target spacing against the source's: area when the target pixel is more
/// than `area_ratio` source pixels wide (the larger of the x and y ratios), else bicubic.
[[nodiscard]] ResampleMethod chooseResampleMethod(const Surface& source, double target_dx_m,
                                                  double target_dy_m, double area_ratio = 2.0);

/// The source resampled onto the grid of `target` (its shape, dx, dy, x0, y0; its heights and
/// mask are not used). valid = the target pixel has data: bicubic — every source pixel with a
/// nonzero weight in its 4 × 4 stencil is valid and inside the source grid; area — at least one
/// valid source pixel centre falls inside it. Heights at invalid pixels are 0.
/// Throws std::invalid_argument if the source has no valid pixel or its spacings are not > 0.
[[nodiscard]] Surface resample(const Surface& source, const Surface& target,
                               const Placement2d& placement, ResampleMethod method);

}  // namespace smoothsim::metrology

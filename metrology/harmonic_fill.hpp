#pragma once
// Filling of missing pixels by harmonic (Laplace) interpolation: the filled heights solve the
// discrete Laplace equation (each filled pixel = the mean of its 4-neighbours in the domain) with
// the valid pixels as boundary values, and zero normal slope where the domain ends. The smoothest
// fill (it minimises the sum of squared differences between neighbours) with no overshoot: the
// filled heights stay within the range of the valid ones (maximum principle). Gwyddion's
// "Laplace" data correction does the same; it replaces OpenCV's inpaint in the pure core
// (DESIGN.md §2). Used for the dropouts of a measured start surface (issue 17).

#include <Eigen/Core>

#include "metrology/surface.hpp"

namespace smoothsim::metrology {

struct HarmonicFill {
  Surface surface;          ///< valid = domain; heights: the input's where it was valid, else filled
  Eigen::Index filled = 0;  ///< pixels of the domain that were not valid in the input
};

/// Fills the pixels of `domain` that are not valid in `surface` (same shape). Pixels outside the
/// domain end up invalid with height 0. Solved directly (sparse LDLᵀ of the graph Laplacian).
/// Throws std::invalid_argument on a shape mismatch, or if a 4-connected part of the domain that
/// needs filling holds no valid pixel (nothing to interpolate from).
[[nodiscard]] HarmonicFill harmonicFill(const Surface& surface, const Mask& domain);

}  // namespace smoothsim::metrology

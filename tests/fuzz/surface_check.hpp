#pragma once
// The Surface invariants (metrology/surface.hpp) that every surface reader must deliver, checked
// on each surface a fuzz target reads: a non-empty grid, a mask of its shape, finite positive
// spacings, a finite origin, finite heights, 0 at invalid pixels.

#include <cmath>
#include <string>

#include "metrology/surface.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace smoothsim::fuzz {

inline void checkSurface(const metrology::Surface& s) {
  if (s.nx() < 1 || s.ny() < 1) contractViolation("an empty surface");
  if (s.valid.rows() != s.ny() || s.valid.cols() != s.nx()) {
    contractViolation("the mask does not have the shape of the heights");
  }
  if (!std::isfinite(s.dx_m) || !std::isfinite(s.dy_m) || s.dx_m <= 0.0 || s.dy_m <= 0.0) {
    contractViolation("dx/dy not finite and > 0: " + std::to_string(s.dx_m) + ", " +
                      std::to_string(s.dy_m));
  }
  if (!std::isfinite(s.x0_m) || !std::isfinite(s.y0_m) || !std::isfinite(s.x(s.nx() - 1)) ||
      !std::isfinite(s.y(s.ny() - 1))) {
    contractViolation("pixel coordinates not finite");
  }
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      const double h = s.height_m(iy, ix);
      if (!std::isfinite(h)) contractViolation("a height that is not finite");
      if (!s.valid(iy, ix) && h != 0.0) contractViolation("a non-zero height at an invalid pixel");
    }
  }
}

}  // namespace smoothsim::fuzz

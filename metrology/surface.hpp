#pragma once
// The height-map value type shared by metrology, removal and experiments (STYLE.md §3).

#include <Eigen/Core>

#include <cstdint>

namespace smoothsim::metrology {

/// Row-major grid of doubles: rows are y (index iy), columns are x (index ix). C order, as HDF5,
/// OpenCV and FFTW use it.
using Grid = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Row-major validity mask beside a Grid: true = measured/valid pixel. Never NaN-as-mask.
using Mask = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A sampled surface height map.
/// Invariants: height_m and valid have the same shape (ny rows × nx columns); dx_m, dy_m > 0;
/// heights at invalid pixels are finite but meaningless (keep them 0).
/// Pixel (ix, iy) has its centre at x = x0_m + ix·dx_m, y = y0_m + iy·dy_m.
struct Surface {
  Grid height_m;       ///< heights [m]
  Mask valid;          ///< validity mask, same shape as height_m
  double dx_m = 1e-3;  ///< sample spacing along x (columns) [m]
  double dy_m = 1e-3;  ///< sample spacing along y (rows) [m]
  double x0_m = 0.0;   ///< x of the centre of column 0 [m]
  double y0_m = 0.0;   ///< y of the centre of row 0 [m]

  [[nodiscard]] Eigen::Index nx() const { return height_m.cols(); }
  [[nodiscard]] Eigen::Index ny() const { return height_m.rows(); }
  [[nodiscard]] double x(Eigen::Index ix) const { return x0_m + static_cast<double>(ix) * dx_m; }
  [[nodiscard]] double y(Eigen::Index iy) const { return y0_m + static_cast<double>(iy) * dy_m; }
  [[nodiscard]] Eigen::Index validCount() const { return valid.count(); }
};

/// A ny × nx surface of zeros, all pixels valid, centred on the origin (x0 = −(nx−1)/2·dx, etc.).
inline Surface makeCenteredSurface(Eigen::Index nx, Eigen::Index ny, double dx_m, double dy_m) {
  Surface s;
  s.height_m = Grid::Zero(ny, nx);
  s.valid = Mask::Constant(ny, nx, true);
  s.dx_m = dx_m;
  s.dy_m = dy_m;
  s.x0_m = -0.5 * static_cast<double>(nx - 1) * dx_m;
  s.y0_m = -0.5 * static_cast<double>(ny - 1) * dy_m;
  return s;
}

}  // namespace smoothsim::metrology

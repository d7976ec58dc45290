#pragma once
// Brick-wall FFT band-pass ("FFT fixed" 1–10 mm in the paper, DESIGN.md §4.5).
//
// What happens, in order:
//  1. Fill: invalid pixels are set to a fill value: 0 (kZero; appropriate after piston removal,
//     when the mean of the valid pixels is ~0) or the mean of the valid pixels (kValidMean).
//     The filter does not detrend; remove piston/tilt first (detrend.hpp).
//  2. Padding (optional): the filled grid is placed in the top-left corner of a larger grid of
//     pad_factor·nx × pad_factor·ny pixels filled with the same fill value. Without padding the
//     transform is periodic over the map (a step between opposite edges leaks into the band).
//  3. 2-D real FFT; every bin with radial spatial frequency f = √(fx² + fy²) inside
//     [1/λ_high, 1/λ_low] is kept unchanged, every other bin (including DC) is set to zero.
//     Edges are inclusive with a relative tolerance of 1e-9, so an exact 1 mm or 10 mm bin is kept.
//  4. Inverse FFT, crop back to ny × nx, restore the input mask: output heights at invalid pixels
//     are 0 and output.valid = input.valid.
// Without padding, a sine whose wavelength is an FFT bin of the grid is therefore kept exactly or
// removed to rounding error (~1e-12 relative).
// How (issue 19): the 2-D transforms are split into their row and column passes, and only the
// half-spectrum columns kx < keptColumns() that hold a kept bin are transformed along y (1–10 mm at
// 0.1 mm pitch: 206 of 1025); rows that are all zero (no valid pixel, fill 0) are not transformed
// forward, and rows cropped away or without a valid pixel are not transformed back. The same DFT
// as a full 2-D FFT, with other rounding: the output differs from FFTW's 2-D plan by rounding
// (bandpass_test.cpp bounds it by 1e-13 of the largest height; the numbers of `experiment run
// all` moved by at most 6e-15 relative, BENCHMARKS.md).

#include "metrology/fft.hpp"
#include "metrology/surface.hpp"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace smoothsim::metrology {

struct BandpassOptions {
  enum class Fill {
    kZero,        ///< invalid pixels (and padding) = 0
    kValidMean,   ///< invalid pixels (and padding) = mean of valid pixels
  };
  double low_wavelength_m = 1e-3;    ///< shortest wavelength kept [m], > 0 (paper: 1 mm)
  double high_wavelength_m = 10e-3;  ///< longest wavelength kept [m], > low (paper: 10 mm);
                                     ///< +infinity keeps everything longer (a low-pass, no DC)
  Fill fill = Fill::kZero;           ///< value put at invalid pixels before the FFT
  int pad_factor = 1;                ///< grid enlargement per axis, 1 (none) … 8

  /// True if 0 < low < high (high may be +inf), pad_factor in [1, 8]; else the reason in *error.
  bool IsValid(std::string* error) const;
  /// e.g. "brick-wall FFT band-pass 1–10 mm (radial frequency, inclusive), invalid pixels = 0,
  /// no padding, mask restored".
  [[nodiscard]] std::string describe() const;
};

/// The wavelengths a grid resolves in every direction: from two pixels of the coarser axis
/// (Nyquist) to the shorter side of the field (nx·dx, ny·dy) [m].
struct ResolvableBand {
  double shortest_m = 0.0;  ///< 2·max(dx, dy)
  double longest_m = 0.0;   ///< min(nx·dx, ny·dy)
};
[[nodiscard]] ResolvableBand resolvableBand(Eigen::Index ny, Eigen::Index nx, double dx_m,
                                            double dy_m);

/// A band-pass planned for one grid size and spacing; reuse it for many surfaces of that size
/// (the FFT plans and work buffers are allocated once; apply() does not allocate once `out` has
/// the right size). Not thread-safe: one filter per thread.
class BandpassFilter {
 public:
  /// Plans for ny rows × nx columns with spacing dx_m, dy_m [m]. `measure_plan` uses FFTW_MEASURE
  /// (worth it for repeated use). Throws std::invalid_argument on bad options or sizes, and when
  /// the band is not inside resolvableBand() (one line naming the band, the grid and the
  /// resolvable range; the caller adds the file).
  BandpassFilter(Eigen::Index ny, Eigen::Index nx, double dx_m, double dy_m,
                 const BandpassOptions& options, bool measure_plan = false);

  /// Filters `in` into `out` (out may not alias in). Throws std::invalid_argument if `in` does not
  /// have the planned shape and spacing (relative 1e-9).
  void apply(const Surface& in, Surface& out);

  [[nodiscard]] const BandpassOptions& options() const { return options_; }
  /// Number of half-spectrum bins kept (diagnostic).
  [[nodiscard]] Eigen::Index keptBins() const { return kept_bins_; }
  /// Number of leading half-spectrum columns (kx = 0 … keptColumns() − 1) that hold a kept bin,
  /// the only ones transformed along y (diagnostic; ≥ 1).
  [[nodiscard]] Eigen::Index keptColumns() const { return kept_cols_; }

 private:
  /// Per half-spectrum row ky, the kept columns [first, last) (the annulus is convex in kx ≥ 0).
  static std::vector<std::pair<Eigen::Index, Eigen::Index>> keptColumnRanges(
      Eigen::Index pny, Eigen::Index pnx, double dx_m, double dy_m, const BandpassOptions& o);

  BandpassOptions options_;
  Eigen::Index ny_, nx_, pny_, pnx_;
  double dx_m_, dy_m_;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> kept_columns_;
  Eigen::Index kept_bins_ = 0;
  Eigen::Index kept_cols_ = 1;
  RowFft rows_fft_;        ///< a block of padded rows: r2c forward, c2r back
  ColumnFft columns_fft_;  ///< the pny × kept_cols_ leading columns of the half-spectrum
  std::vector<Eigen::Index> block_rows_;  ///< grid row of each row in the block
};

/// One-shot band-pass (plans with FFTW_ESTIMATE); see the file comment for the exact steps.
Surface bandpass(const Surface& surface, const BandpassOptions& options);

}  // namespace smoothsim::metrology

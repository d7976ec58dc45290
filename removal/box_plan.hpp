#pragma once
// Internal to engine B (engine_fft.cpp, not part of the public API): the FFT plan and pad-kernel
// spectra of one box size. The removal of a slice (and the pad means it needs) is a convolution
// local to the slice's footprint region, so it is evaluated on a box of FFT-friendly size around
// that region instead of the whole canvas: with box side ≥ region side, the circular wrap cannot
// alias inside the region (offsets within the region are ≤ span + half, aliases ≥ half + 1), and
// only the region is read back.

#include <complex>

#include "metrology/fft.hpp"
#include "removal/engine_common.hpp"
#include "removal/pad_kernel.hpp"

namespace smoothsim::removal::detail {

/// Places a kernel image into the grid `g` (zeroed first) with its centre at (0, 0), wrapped.
void wrapKernel(const Grid& image, Eigen::Index half_x, Eigen::Index half_y, Eigen::Map<Grid> g);

struct BoxPlan {
  /// Plans an ny × nx box (FFTW_MEASURE if `measure`) and takes the spectra of the kernel `k`
  /// (ρ_x K, ρ_y K only with `tilt`); dA = pixel area [m²].
  BoxPlan(const PadKernel& k, Eigen::Index ny, Eigen::Index nx, bool measure, bool tilt, double dA);
  metrology::Fft2d fft;
  GridBlock<std::complex<double>> spectra;                   ///< the four below, huge pages
  Eigen::Map<metrology::ComplexGrid> k_hat, kx_hat, ky_hat;  ///< FFT/N of K, ρ_x K, ρ_y K
  /// conj(FFT(χ))·dA/N: correlation with the contact weight.
  Eigen::Map<metrology::ComplexGrid> chi_conj;
};

}  // namespace smoothsim::removal::detail

#include "removal/box_plan.hpp"

namespace smoothsim::removal::detail {

void wrapKernel(const Grid& image, Eigen::Index half_x, Eigen::Index half_y, Eigen::Map<Grid> g) {
  const Eigen::Index ny = g.rows(), nx = g.cols();
  g.setZero();
  for (Eigen::Index iy = 0; iy < image.rows(); ++iy) {
    const Eigen::Index y = ((iy - half_y) % ny + ny) % ny;
    for (Eigen::Index ix = 0; ix < image.cols(); ++ix) {
      const Eigen::Index x = ((ix - half_x) % nx + nx) % nx;
      g(y, x) += image(iy, ix);
    }
  }
}

BoxPlan::BoxPlan(
    const PadKernel& k, Eigen::Index ny, Eigen::Index nx, bool measure, bool tilt, double dA)
    : fft(ny, nx, measure),
      spectra(4, ny * (nx / 2 + 1)),
      k_hat(spectra.view(0, ny, nx / 2 + 1)),
      kx_hat(spectra.view(1, ny, nx / 2 + 1)),
      ky_hat(spectra.view(2, ny, nx / 2 + 1)),
      chi_conj(spectra.view(3, ny, nx / 2 + 1)) {
  const double inv_n = 1.0 / static_cast<double>(ny * nx);
  // The spectrum of a kernel image wrapped onto the box (in the plan's buffer).
  auto spectrum = [&](const Grid& image) {
    wrapKernel(image, k.half_x, k.half_y, fft.realBuffer());
    fft.executeForward();
    return fft.spectrumBuffer();
  };
  k_hat = spectrum(k.speed_weight) * inv_n;
  if (tilt) {
    kx_hat = spectrum(k.speed_weight_x) * inv_n;
    ky_hat = spectrum(k.speed_weight_y) * inv_n;
  }
  chi_conj = spectrum(k.weight).conjugate() * (inv_n * dA);
}

}  // namespace smoothsim::removal::detail

#pragma once
// Height statistics over a mask: PV, rms, mean, PVr (DESIGN.md §4.5).

#include "metrology/surface.hpp"
#include "metrology/zernike.hpp"

#include <Eigen/Core>

namespace smoothsim::metrology {

/// Statistics over the pixels where mask AND surface.valid.
struct Statistics {
  Eigen::Index n_valid = 0;  ///< pixels used
  double mean_m = 0.0;       ///< arithmetic mean [m]
  double rms_m = 0.0;        ///< standard deviation about the mean, population form √(Σ(z−z̄)²/N) [m]
  double pv_m = 0.0;         ///< peak-to-valley max − min [m]
  double min_m = 0.0;        ///< minimum [m]
  double max_m = 0.0;        ///< maximum [m]
};

/// Statistics over mask AND surface.valid (mask must have the surface's shape). Compensated
/// (two-pass) variance. Throws std::invalid_argument on shape mismatch or if no pixel is used.
Statistics statistics(const Surface& surface, const Mask& mask);
/// Statistics over surface.valid.
Statistics statistics(const Surface& surface);

/// PVr = PV of the 37-term Fringe Zernike fit + 3·rms of the fit residual (both over the pixels
/// where mask AND surface.valid), with the Zernike unit disk given (normally the circular
/// aperture: centre and outer radius). Evans' robust PV (C. J. Evans, "PVr — a robust amplitude
/// parameter for optical surface specification", Opt. Eng. 48(4) 043605, 2009).
struct PvrResult {
  double pvr_m = 0.0;            ///< PV(fit) + 3·rms(residual) [m]
  double fit_pv_m = 0.0;         ///< PV of the 37-term fit over the pixels [m]
  double residual_rms_m = 0.0;   ///< std about the mean of z − fit over the pixels [m]
  ZernikeFit fit;                ///< the 37-term fit
};

/// Throws std::invalid_argument on shape mismatch, radius ≤ 0 or fewer than 37 pixels.
PvrResult pvr(const Surface& surface, const Mask& mask, const UnitDisk& disk);

}  // namespace smoothsim::metrology

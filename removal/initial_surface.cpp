#include "removal/initial_surface.hpp"

#include <cmath>
#include <cstddef>
#include <new>
#include <stdexcept>

#include <fmt/format.h>

#include "common/allocation_failure.hpp"
#include "common/random.hpp"
#include "common/units.hpp"
#include "metrology/fft.hpp"

namespace smoothsim::removal {

using common::kTwoPi;

InitialSurfaceSpec InitialSurfaceSpec::ExperimentI() {
  InitialSurfaceSpec s;
  s.part_diameter_m = 150e-3;
  s.ripple.pattern = RipplePattern::kSine;
  s.ripple.period_m = 4e-3;
  s.ripple.pv_m = 300e-9;
  s.background.rms_m = 5e-9;
  return s;
}

InitialSurfaceSpec InitialSurfaceSpec::ExperimentII() {
  InitialSurfaceSpec s;
  s.part_diameter_m = 140e-3;
  s.ripple.pattern = RipplePattern::kSineCosineOnSinusoid;
  s.ripple.period_m = 4e-3;
  s.ripple.pv_m = 150e-9;
  s.background.rms_m = 5e-9;
  return s;
}

InitialSurfaceSpec InitialSurfaceSpec::ExperimentIII() {
  InitialSurfaceSpec s;
  s.part_diameter_m = 80e-3;
  s.ripple.pattern = RipplePattern::kSineCosine;
  s.ripple.period_m = 4.4e-3;
  s.ripple.pv_m = 150e-9;
  s.background.rms_m = 5e-9;
  return s;
}

bool InitialSurfaceSpec::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(part_diameter_m > 0 && part_diameter_m <= 2.0)) {
    return fail(fmt::format("part_diameter_m: {} outside (0, 2]", part_diameter_m));
  }
  if (!(spacing_m > 0 && spacing_m <= part_diameter_m / 8)) {
    return fail(fmt::format("spacing_m: {} outside (0, part_diameter/8 = {}]", spacing_m,
                            part_diameter_m / 8));
  }
  // In doubles, so that a tiny spacing cannot overflow the count (1e-300 m gives inf).
  const double n_side = std::ceil(part_diameter_m / spacing_m) + 1.0;
  if (!(n_side * n_side <= static_cast<double>(max_grid_pixels))) {
    return fail(fmt::format("spacing_m: {} asks for {:.3g} pixels ({:.6g} per side) over the {} m "
                            "part, above max_grid_pixels = {}",
                            spacing_m, n_side * n_side, n_side, part_diameter_m, max_grid_pixels));
  }
  if (!(ripple.period_m > 0 && ripple.period_m <= 1.0)) {
    return fail(fmt::format("ripple.period_m: {} outside (0, 1]", ripple.period_m));
  }
  if (!(ripple.pv_m >= 0 && ripple.pv_m <= 1e-3)) {
    return fail(fmt::format("ripple.pv_m: {} outside [0, 1e-3]", ripple.pv_m));
  }
  if (!std::isfinite(ripple.angle_rad) || !std::isfinite(ripple.phase_rad)) {
    return fail("ripple.angle_rad/phase_rad: must be finite");
  }
  if (!(ripple.carrier_period_m > 0 && ripple.carrier_period_m <= 1.0)) {
    return fail(fmt::format("ripple.carrier_period_m: {} outside (0, 1]", ripple.carrier_period_m));
  }
  if (!(ripple.carrier_pv_m >= 0 && ripple.carrier_pv_m <= 1e-3)) {
    return fail(fmt::format("ripple.carrier_pv_m: {} outside [0, 1e-3]", ripple.carrier_pv_m));
  }
  if (!(background.rms_m >= 0 && background.rms_m <= 1e-4)) {
    return fail(fmt::format("background.rms_m: {} outside [0, 1e-4]", background.rms_m));
  }
  if (!(background.exponent >= 0 && background.exponent <= 6)) {
    return fail(fmt::format("background.exponent: {} outside [0, 6]", background.exponent));
  }
  // The background's periods bound the spacing only when there is a background.
  if (background.rms_m > 0.0 && !(background.min_period_m > 2 * spacing_m)) {
    return fail(fmt::format("background.min_period_m: {} must exceed 2 × spacing = {}",
                            background.min_period_m, 2 * spacing_m));
  }
  if (!(background.max_period_m > background.min_period_m && background.max_period_m <= 10.0)) {
    return fail(fmt::format("background.max_period_m: {} outside (min_period {}, 10]",
                            background.max_period_m, background.min_period_m));
  }
  return true;
}

double rippleHeight(const RippleSpec& r, double x_m, double y_m) {
  const double c = std::cos(r.angle_rad), s = std::sin(r.angle_rad);
  const double u = c * x_m + s * y_m;
  const double v = -s * x_m + c * y_m;
  const double amp = 0.5 * r.pv_m;
  const double arg = kTwoPi * u / r.period_m + r.phase_rad;
  switch (r.pattern) {
    case RipplePattern::kNone:
      return 0.0;
    case RipplePattern::kSine:
      return amp * std::sin(arg);
    case RipplePattern::kSineCosine:
      return amp * std::sin(arg) * std::cos(kTwoPi * v / r.period_m);
    case RipplePattern::kSineCosineOnSinusoid:
      return amp * std::sin(arg) * std::cos(kTwoPi * v / r.period_m) +
             0.5 * r.carrier_pv_m * std::sin(kTwoPi * u / r.carrier_period_m);
  }
  return 0.0;
}

metrology::Surface partGrid(double part_diameter_m, double spacing_m) {
  auto n = static_cast<Eigen::Index>(std::ceil(part_diameter_m / spacing_m)) + 1;
  if (n % 2 == 0) ++n;
  metrology::Surface s;
  try {
    s = metrology::makeCenteredSurface(n, n, spacing_m, spacing_m);
  } catch (const std::bad_alloc&) {  // Eigen throws a plain bad_alloc: name the size (heights first)
    throw common::AllocationFailure(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) *
                                    sizeof(double));
  }
  const double radius = 0.5 * part_diameter_m;
  for (Eigen::Index iy = 0; iy < n; ++iy) {
    for (Eigen::Index ix = 0; ix < n; ++ix) s.valid(iy, ix) = std::hypot(s.x(ix), s.y(iy)) <= radius;
  }
  return s;
}

metrology::Surface makeInitialSurface(const InitialSurfaceSpec& spec) {
  std::string error;
  if (!spec.IsValid(&error)) throw std::invalid_argument("makeInitialSurface: " + error);
  metrology::Surface s = partGrid(spec.part_diameter_m, spec.spacing_m);
  const Eigen::Index n = s.nx();
  for (Eigen::Index iy = 0; iy < n; ++iy) {
    for (Eigen::Index ix = 0; ix < n; ++ix) {
      if (s.valid(iy, ix)) s.height_m(iy, ix) = rippleHeight(spec.ripple, s.x(ix), s.y(iy));
    }
  }
  const BackgroundSpec& b = spec.background;
  if (b.rms_m > 0.0) {
    // White Gaussian noise (common::Rng, Box–Muller pairs) shaped in the Fourier domain.
    common::Rng rng(b.seed);
    metrology::Fft2d fft(n, n);
    auto real = fft.realBuffer();
    for (Eigen::Index i = 0; i < real.size(); i += 2) {
      const auto [z0, z1] = rng.normalPair();
      real.data()[i] = z0;
      if (i + 1 < real.size()) real.data()[i + 1] = z1;
    }
    fft.executeForward();
    auto spec_buf = fft.spectrumBuffer();
    const double f_lo = 1.0 / b.max_period_m, f_hi = 1.0 / b.min_period_m;
    for (Eigen::Index iy = 0; iy < spec_buf.rows(); ++iy) {
      const double fy = metrology::fftFrequency(iy, n, spec.spacing_m);
      for (Eigen::Index ix = 0; ix < spec_buf.cols(); ++ix) {
        const double fx = static_cast<double>(ix) / (static_cast<double>(n) * spec.spacing_m);
        const double f = std::hypot(fx, fy);
        spec_buf(iy, ix) *= (f >= f_lo && f <= f_hi) ? std::pow(f / f_lo, -0.5 * b.exponent) : 0.0;
      }
    }
    fft.executeInverse();
    metrology::Grid noise = fft.realBuffer();
    const double count = static_cast<double>(s.validCount());
    const double mean = s.valid.select(noise, 0.0).sum() / count;
    const double rms = std::sqrt(s.valid.select((noise - mean).square(), 0.0).sum() / count);
    if (rms > 0.0) {
      s.height_m += s.valid.select((noise - mean) * (b.rms_m / rms), 0.0);
    }
  }
  return s;
}

}  // namespace smoothsim::removal

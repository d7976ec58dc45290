// FFT band-pass (bandpass.hpp): keeps exactly the bins in [1, 10] mm, restores the mask.
#include "metrology/aperture.hpp"
#include "metrology/bandpass.hpp"
#include "metrology/fft.hpp"
#include "metrology/statistics.hpp"
#include "metrology/surface.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

using namespace smoothsim::metrology;

namespace {

struct Wave {
  int kx;
  int ky;
  double amplitude_m;
  double phase_rad;
};

// 200 × 200 px at 0.25 mm: a 50 mm period, so bin (kx, ky) has wavelength 50 mm / |k|;
// |k| = 5 is exactly 10 mm and |k| = 50 exactly 1 mm (both edges, kept).
constexpr Eigen::Index kN = 200;
constexpr double kDx = 0.25e-3;

Grid waves(const std::vector<Wave>& list) {
  Grid z = Grid::Zero(kN, kN);
  for (Eigen::Index iy = 0; iy < kN; ++iy) {
    for (Eigen::Index ix = 0; ix < kN; ++ix) {
      for (const Wave& w : list) {
        z(iy, ix) += w.amplitude_m * std::cos(2.0 * std::numbers::pi *
                                                  static_cast<double>(w.kx * ix + w.ky * iy) /
                                                  static_cast<double>(kN) +
                                              w.phase_rad);
      }
    }
  }
  return z;
}

// The band-pass as bandpass.hpp states it, step by step through one full 2-D FFT pair (the
// filter's implementation before issue 19 split the passes): fill, pad, r2c, keep the bins of
// the annulus, c2r, crop, restore the mask.
Surface referenceBandpass(const Surface& in, const BandpassOptions& o) {
  const Eigen::Index pny = in.ny() * o.pad_factor;
  const Eigen::Index pnx = in.nx() * o.pad_factor;
  const Eigen::Index n_valid = in.valid.count();
  const double fill = o.fill == BandpassOptions::Fill::kValidMean && n_valid > 0
                          ? in.valid.select(in.height_m, 0.0).sum() / static_cast<double>(n_valid)
                          : 0.0;
  Fft2d fft(pny, pnx);
  auto real = fft.realBuffer();
  real.setConstant(fill);
  real.topLeftCorner(in.ny(), in.nx()) = in.valid.select(in.height_m, fill);
  fft.executeForward();
  auto spectrum = fft.spectrumBuffer();
  const double f_lo = std::isinf(o.high_wavelength_m) ? 0.0 : 1.0 / o.high_wavelength_m;
  const double f_hi = 1.0 / o.low_wavelength_m;
  for (Eigen::Index ky = 0; ky < pny; ++ky) {
    for (Eigen::Index kx = 0; kx < spectrum.cols(); ++kx) {
      const double fx = fftFrequency(kx, pnx, in.dx_m);
      const double fy = fftFrequency(ky, pny, in.dy_m);
      const double f2 = fx * fx + fy * fy;
      const bool keep =
          f2 > 0.0 && f2 >= f_lo * f_lo * (1.0 - 1e-9) && f2 <= f_hi * f_hi * (1.0 + 1e-9);
      spectrum(ky, kx) = keep ? spectrum(ky, kx) / static_cast<double>(pny * pnx) : 0.0;
    }
  }
  fft.executeInverse();
  Surface out = in;
  out.height_m = in.valid.select(real.topLeftCorner(in.ny(), in.nx()), 0.0);
  return out;
}

}  // namespace

TEST_CASE("bandpass keeps exactly the sines inside [1, 10] mm and removes the others", "[bandpass]") {
  const std::vector<Wave> inside = {
      {5, 0, 30e-9, 0.3},    // 10 mm (edge)
      {0, 6, 20e-9, 1.1},    // 8.33 mm
      {12, 16, 15e-9, 2.0},  // |k| = 20: 2.5 mm, diagonal
      {50, 0, 5e-9, 0.7},    // 1 mm (edge)
      {30, -40, 7e-9, 0.2},  // |k| = 50: 1 mm, diagonal
  };
  const std::vector<Wave> outside = {
      {4, 0, 80e-9, 0.0},    // 12.5 mm
      {3, 3, 60e-9, 0.5},    // |k| = 4.24: 11.8 mm
      {0, 51, 10e-9, 0.9},   // 0.98 mm
      {70, 20, 9e-9, 1.5},   // 0.69 mm
      {1, 0, 200e-9, 0.1},   // 50 mm
  };
  Surface s = makeCenteredSurface(kN, kN, kDx, kDx);
  const Grid keep = waves(inside);
  s.height_m = keep + waves(outside) + 40e-9;  // and a piston, which the filter also removes
  BandpassOptions o;  // paper default: 1–10 mm
  const Surface out = bandpass(s, o);
  const double err = (out.height_m - keep).abs().maxCoeff();
  CHECK(err < 1e-12 * keep.abs().maxCoeff());
  // Removed part alone goes to rounding level.
  s.height_m = waves(outside);
  CHECK(bandpass(s, o).height_m.abs().maxCoeff() < 1e-12 * 200e-9);
  CHECK(o.describe().find("1 mm to 10 mm") != std::string::npos);
}

TEST_CASE("bandpass is a projection: filtering twice equals once; reuse is bit-identical",
          "[bandpass]") {
  Surface s = makeCenteredSurface(96, 80, 0.2e-3, 0.3e-3);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 5e-9);
  for (Eigen::Index i = 0; i < s.height_m.size(); ++i) s.height_m.data()[i] = normal(rng);
  BandpassFilter filter(s.ny(), s.nx(), s.dx_m, s.dy_m, BandpassOptions{});
  Surface once;
  Surface twice;
  Surface again;
  filter.apply(s, once);
  filter.apply(once, twice);
  filter.apply(s, again);
  CHECK((twice.height_m - once.height_m).abs().maxCoeff() < 1e-12 * once.height_m.abs().maxCoeff());
  CHECK((again.height_m == once.height_m).all());
  CHECK(filter.keptBins() > 0);
  // Random noise loses power outside the band.
  CHECK(statistics(once).rms_m < statistics(s).rms_m);
}

TEST_CASE("bandpass restores the mask; fill and padding options", "[bandpass]") {
  Surface s = makeCenteredSurface(kN, kN, kDx, kDx);
  s.height_m = waves({{20, 0, 10e-9, 0.0}, {2, 1, 50e-9, 0.4}});
  s.valid = circularMask(s, {0.0, 0.0}, 40e-3);
  s.height_m = s.valid.select(s.height_m, 123.0);  // garbage at invalid pixels must not matter
  for (auto fill : {BandpassOptions::Fill::kZero, BandpassOptions::Fill::kValidMean}) {
    for (int pad : {1, 2}) {
      BandpassOptions o;
      o.fill = fill;
      o.pad_factor = pad;
      const Surface out = bandpass(s, o);
      CHECK((out.valid == s.valid).all());
      CHECK((out.valid || out.height_m == 0.0).all());
      CHECK(out.dx_m == s.dx_m);
      CHECK(out.x0_m == s.x0_m);
      // The in-band 2.5 mm sine (amplitude 10 nm) survives well inside the aperture; the
      // 22 mm component does not (edge effects of the disk aside).
      const Mask inner = circularMask(s, {0.0, 0.0}, 20e-3);
      const Statistics st = statistics(out, inner);
      CHECK(st.rms_m == Approx(10e-9 / std::sqrt(2.0)).epsilon(0.15));
    }
  }
}

TEST_CASE("bandpass with split passes equals the full 2-D FFT pair to rounding", "[bandpass]") {
  struct Case {
    Eigen::Index nx, ny;
    double dx, dy;
    double low, high;
    int pad;
    BandpassOptions::Fill fill;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {256, 256, 0.1e-3, 0.1e-3, 1e-3, 10e-3, 1, BandpassOptions::Fill::kZero},      // paper
      {201, 160, 0.25e-3, 0.3e-3, 1e-3, 10e-3, 1, BandpassOptions::Fill::kZero},     // odd, dx≠dy
      {97, 101, 0.4e-3, 0.4e-3, 1e-3, 10e-3, 2, BandpassOptions::Fill::kValidMean},  // padded
      {120, 64, 0.2e-3, 0.2e-3, 0.4e-3, inf, 1, BandpassOptions::Fill::kValidMean},  // all columns
      {64, 90, 0.5e-3, 0.5e-3, 2e-3, 20e-3, 3, BandpassOptions::Fill::kZero},
  };
  for (const Case& c : cases) {
    CAPTURE(c.nx, c.ny, c.pad);
    Surface s = makeCenteredSurface(c.nx, c.ny, c.dx, c.dy);
    std::mt19937_64 rng(static_cast<std::uint64_t>(c.nx));
    std::normal_distribution<double> normal(0.0, 5e-9);
    for (Eigen::Index i = 0; i < s.height_m.size(); ++i) s.height_m.data()[i] = 3e-9 + normal(rng);
    // A disk narrower than the map: whole rows without a valid pixel above and below it.
    s.valid = circularMask(s, {0.0, 0.0}, 0.8 * static_cast<double>(std::min(c.nx, c.ny)) * c.dx);
    BandpassOptions o;
    o.low_wavelength_m = c.low;
    o.high_wavelength_m = c.high;
    o.pad_factor = c.pad;
    o.fill = c.fill;
    BandpassFilter filter(s.ny(), s.nx(), s.dx_m, s.dy_m, o);
    Surface out;
    filter.apply(s, out);
    const Surface ref = referenceBandpass(s, o);
    CHECK((out.valid == s.valid).all());
    CHECK((out.valid || out.height_m == 0.0).all());
    const double scale = s.height_m.abs().maxCoeff();
    CHECK((out.height_m - ref.height_m).abs().maxCoeff() <= 1e-13 * scale);
    CHECK(out.height_m.abs().maxCoeff() > 1e-3 * scale);          // and not trivially zero
    if (c.nx == 256) CHECK(filter.keptColumns() < c.nx / 4);      // 1-10 mm at 0.1 mm: 27 of 129
    if (std::isinf(c.high)) CHECK(filter.keptColumns() == c.nx * c.pad / 2 + 1);
  }
}

TEST_CASE("bandpass options are validated", "[bandpass]") {
  std::string why;
  BandpassOptions o;
  CHECK(o.IsValid(&why));
  o.high_wavelength_m = 0.5e-3;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("high_wavelength_m") != std::string::npos);
  o = BandpassOptions{};
  o.pad_factor = 0;
  CHECK_FALSE(o.IsValid(&why));
  Surface s = makeCenteredSurface(32, 32, 0.5e-3, 0.5e-3);
  CHECK_THROWS_AS(bandpass(s, o), std::invalid_argument);
  BandpassFilter f(32, 32, 0.5e-3, 0.5e-3, BandpassOptions{});
  Surface wrong = makeCenteredSurface(32, 32, 0.4e-3, 0.5e-3);
  Surface out;
  CHECK_THROWS_WITH(f.apply(wrong, out), Catch::Contains("planned for 32 x 32"));
  o = BandpassOptions{};
  o.high_wavelength_m = INFINITY;  // low-pass above 1 mm, DC still removed
  CHECK(o.IsValid(&why));
  s.height_m.setConstant(3e-9);
  CHECK(bandpass(s, o).height_m.abs().maxCoeff() < 1e-20);
}

TEST_CASE("bandpass refuses a band the grid cannot resolve, naming band, grid and range",
          "[bandpass]") {
  // Issue 18: a 640 x 480 MetroPro map with a 0.70 mm field gave PV = rms = 0 for 1-10 mm.
  const double dx = 0.70e-3 / 480.0;
  CHECK_THROWS_WITH(BandpassFilter(480, 640, dx, dx, BandpassOptions{}),
                    "band-pass 1-10 mm is not resolvable on a 640 x 480 px grid at 0.00145833 mm x "
                    "0.00145833 mm pitch: resolvable wavelengths are 0.00291667-0.7 mm (2 pixels "
                    "to the field)");
  BandpassOptions o;
  o.low_wavelength_m = 200e-3;  // --band-mm 200,500 on a 50 mm field
  o.high_wavelength_m = 500e-3;
  CHECK_THROWS_WITH(BandpassFilter(200, 200, kDx, kDx, o),
                    Catch::Contains("band-pass 200-500 mm is not resolvable") &&
                        Catch::Contains("resolvable wavelengths are 0.5-50 mm"));
  o.low_wavelength_m = 1e-6;  // --band-mm 0.001,0.01 below two pixels
  o.high_wavelength_m = 10e-6;
  CHECK_THROWS_WITH(BandpassFilter(200, 200, kDx, kDx, o),
                    Catch::Contains("band-pass 0.001-0.01 mm is not resolvable"));
  o.low_wavelength_m = 0.2e-3;  // partly: 0.2-10 mm, the grid starts at 0.5 mm
  o.high_wavelength_m = 10e-3;
  CHECK_THROWS_WITH(BandpassFilter(200, 200, kDx, kDx, o),
                    Catch::Contains("band-pass 0.2-10 mm is only partly resolvable"));
  o.low_wavelength_m = 1e-3;  // partly above: 1-60 mm on a 50 x 40 mm field
  o.high_wavelength_m = 60e-3;
  CHECK_THROWS_WITH(BandpassFilter(160, 200, kDx, kDx, o),
                    Catch::Contains("only partly resolvable") &&
                        Catch::Contains("resolvable wavelengths are 0.5-40 mm"));
  // The edges themselves are resolvable: exactly 2 pixels to exactly the field.
  o.low_wavelength_m = 2 * kDx;
  o.high_wavelength_m = 200 * kDx;
  CHECK_NOTHROW(BandpassFilter(200, 200, kDx, kDx, o));
  const ResolvableBand r = resolvableBand(160, 200, kDx, 0.3e-3);
  CHECK(r.shortest_m == 0.6e-3);
  CHECK(r.longest_m == std::min(200 * kDx, 160 * 0.3e-3));
}

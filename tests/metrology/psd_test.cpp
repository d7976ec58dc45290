// PSD conventions (psd.hpp): Parseval, a pure sine's peak, white-noise levels, radial average.
#include "metrology/aperture.hpp"
#include "metrology/evaluate.hpp"
#include "metrology/fft.hpp"
#include "metrology/psd.hpp"
#include "metrology/statistics.hpp"
#include "metrology/surface.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace smoothsim::metrology;

namespace {

Surface randomSurface(Eigen::Index nx, Eigen::Index ny, double dx, double dy, double sigma,
                      double offset, std::uint64_t seed) {
  Surface s = makeCenteredSurface(nx, ny, dx, dy);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  for (Eigen::Index i = 0; i < s.height_m.size(); ++i) s.height_m.data()[i] = offset + normal(rng);
  return s;
}

double sumS1(const Psd1d& p) { return p.psd_m2m.sum() * p.df_cpm; }
double sumP2(const Psd2d& p) { return p.psd_m2m2.sum() * p.dfx_cpm * p.dfy_cpm; }

// Window-weighted mean square of the mean-removed valid samples, pooled over lines, for a window
// applied along x (rows) — the exact value Σ S1 Δf must take (psd.hpp).
double weightedMeanSquareRows(const Surface& s, Window window) {
  const double mean = statistics(s).mean_m;
  const auto n = static_cast<double>(s.nx());
  double num = 0.0;
  double den = 0.0;
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      if (!s.valid(iy, ix)) continue;
      const double t = static_cast<double>(ix);
      double w = 1.0;
      if (window == Window::kHann) w = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * t / n);
      if (window == Window::kWelch) w = 1.0 - std::pow((t - 0.5 * n) / (0.5 * n), 2);
      const double d = s.height_m(iy, ix) - mean;
      num += w * w * d * d;
      den += w * w;
    }
  }
  return num / den;
}

// The 1-D PSD over rows as psd.hpp defines it, by one batched transform of every row of the
// whole grid (the engine's implementation before it worked in blocks of rows): the reference the
// engine must equal bit for bit.
Psd1d referenceRowsPsd(const Surface& s, const PsdOptions& o) {
  const Eigen::Index nx = s.nx();
  const Eigen::Index ny = s.ny();
  const double mean = s.valid.select(s.height_m, 0.0).sum() / static_cast<double>(s.valid.count());
  const double offset = o.remove_mean ? mean : 0.0;
  Eigen::VectorXd w(nx);
  for (Eigen::Index c = 0; c < nx; ++c) {
    const double t = static_cast<double>(c);
    const double n = static_cast<double>(nx);
    w(c) = o.window == Window::kHann ? 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * t / n)
           : o.window == Window::kWelch ? 1.0 - ((t - 0.5 * n) / (0.5 * n)) * ((t - 0.5 * n) / (0.5 * n))
                                        : 1.0;
  }
  RowFft fft(ny, nx);
  auto real = fft.realBuffer();
  Eigen::VectorXd line_weight = Eigen::VectorXd::Zero(ny);
  for (Eigen::Index r = 0; r < ny; ++r) {
    for (Eigen::Index c = 0; c < nx; ++c) {
      const bool ok = s.valid(r, c);
      real(r, c) = ok ? (s.height_m(r, c) - offset) * w(c) : 0.0;
      line_weight(r) += ok ? w(c) * w(c) : 0.0;
    }
  }
  double weight = 0.0;
  Psd1d p;
  for (Eigen::Index r = 0; r < ny; ++r) {
    if (line_weight(r) > 0.0) ++p.n_lines;
    weight += line_weight(r);
  }
  fft.executeForward();
  const auto spectrum = fft.spectrumBuffer();
  Eigen::VectorXd power = Eigen::VectorXd::Zero(nx / 2 + 1);
  for (Eigen::Index r = 0; r < ny; ++r) power.array() += spectrum.row(r).abs2().transpose();
  p.psd_m2m = power * (2.0 * s.dx_m / weight);
  p.psd_m2m(0) *= 0.5;
  if (nx % 2 == 0) p.psd_m2m(nx / 2) *= 0.5;
  return p;
}

}  // namespace

TEST_CASE("psd1d: Parseval, sum S1 df = variance (rectangular window)", "[psd]") {
  for (Eigen::Index nx : {64, 63}) {
    const Surface s = randomSurface(nx, 40, 1e-4, 2e-4, 3e-9, 5e-8, 11);
    const double var = std::pow(statistics(s).rms_m, 2);
    PsdOptions rows;
    CHECK(sumS1(psd1d(s, rows)) == Approx(var).epsilon(1e-12));
    PsdOptions cols;
    cols.direction = PsdDirection::kColumns;
    const Psd1d pc = psd1d(s, cols);
    CHECK(sumS1(pc) == Approx(var).epsilon(1e-12));
    CHECK(pc.df_cpm == Approx(1.0 / (40 * 2e-4)).epsilon(1e-15));
    CHECK(pc.frequency_cpm.size() == 21);
  }
  // Square grid pooled over rows and columns, and a masked (circular) surface.
  Surface sq = randomSurface(48, 48, 1e-4, 1e-4, 1e-9, 0.0, 12);
  PsdOptions both;
  both.direction = PsdDirection::kBoth;
  CHECK(sumS1(psd1d(sq, both)) == Approx(std::pow(statistics(sq).rms_m, 2)).epsilon(1e-12));
  sq.valid = circularMask(sq, {0.0, 0.0}, 3.5e-3);
  sq.height_m = sq.valid.select(sq.height_m, 0.0);
  CHECK(sumS1(psd1d(sq)) == Approx(std::pow(statistics(sq).rms_m, 2)).epsilon(1e-12));
  CHECK(sumS1(psd1d(sq, both)) == Approx(std::pow(statistics(sq).rms_m, 2)).epsilon(1e-12));
  // Without mean removal it is the mean square.
  const Surface off = randomSurface(32, 8, 1e-4, 1e-4, 1e-9, 4e-9, 13);
  PsdOptions keep;
  keep.remove_mean = false;
  CHECK(sumS1(psd1d(off, keep)) == Approx(off.height_m.square().mean()).epsilon(1e-12));
}

TEST_CASE("psd1d: Parseval with Hann and Welch windows (window-weighted mean square)", "[psd]") {
  Surface s = randomSurface(80, 30, 1e-4, 1e-4, 2e-9, 1e-8, 21);
  for (Window w : {Window::kHann, Window::kWelch}) {
    PsdOptions o;
    o.window = w;
    CHECK(sumS1(psd1d(s, o)) == Approx(weightedMeanSquareRows(s, w)).epsilon(1e-12));
  }
  s.valid = circularMask(s, {0.0, 0.0}, 2.5e-3);
  PsdOptions o;
  o.window = Window::kHann;
  CHECK(sumS1(psd1d(s, o)) == Approx(weightedMeanSquareRows(s, Window::kHann)).epsilon(1e-12));
}

TEST_CASE("psd2d: Parseval, sum P2 dfx dfy = mean square, windowed and not", "[psd]") {
  for (Eigen::Index nx : {50, 33}) {
    Surface s = randomSurface(nx, 27, 1e-4, 3e-4, 2e-9, 7e-9, 31);
    PsdOptions keep;
    keep.remove_mean = false;
    const Psd2d p = psd2d(s, keep);
    CHECK(sumP2(p) == Approx(s.height_m.square().mean()).epsilon(1e-12));
    CHECK(sumP2(psd2d(s)) == Approx(std::pow(statistics(s).rms_m, 2)).epsilon(1e-12));
    // Hermitian symmetry of a real surface: P2(f) = P2(−f).
    const Eigen::Index cx = nx / 2;
    const Eigen::Index cy = 27 / 2;
    CHECK(p.fx_cpm(cx) == 0.0);
    CHECK(p.fy_cpm(cy) == 0.0);
    CHECK(p.psd_m2m2(cy + 3, cx + 5) == Approx(p.psd_m2m2(cy - 3, cx - 5)).epsilon(1e-12));
    // Windowed: Σ P2 = Σ w²z² / Σ w² with the separable window.
    PsdOptions hann = keep;
    hann.window = Window::kHann;
    double num = 0.0;
    double den = 0.0;
    for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
      for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
        const double wx = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * ix / static_cast<double>(nx));
        const double wy = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * iy / 27.0);
        num += std::pow(wx * wy * s.height_m(iy, ix), 2);
        den += std::pow(wx * wy, 2);
      }
    }
    CHECK(sumP2(psd2d(s, hann)) == Approx(num / den).epsilon(1e-12));
  }
}

TEST_CASE("pure sine: rms a/sqrt2, PV 2a, PSD peak at 1/lambda with the analytic height", "[psd]") {
  const Eigen::Index nx = 256;
  const Eigen::Index ny = 16;
  const double dx = 0.05e-3;
  const int k0 = 16;  // 16 periods over the row: λ = 0.8 mm, 16 samples per period
  const double a = 75e-9;
  const double lambda = static_cast<double>(nx) * dx / k0;
  Surface s = makeCenteredSurface(nx, ny, dx, dx);
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      s.height_m(iy, ix) = a * std::cos(2.0 * std::numbers::pi * k0 * ix / static_cast<double>(nx));
    }
  }
  const Statistics st = statistics(s);
  CHECK(st.rms_m == Approx(a / std::sqrt(2.0)).epsilon(1e-12));
  CHECK(st.pv_m == Approx(2.0 * a).epsilon(1e-14));  // samples at both crests and troughs
  CHECK(std::abs(st.mean_m) < 1e-12 * a);

  const Psd1d p = psd1d(s);
  Eigen::Index peak = 0;
  p.psd_m2m.maxCoeff(&peak);
  CHECK(p.frequency_cpm(peak) == Approx(1.0 / lambda).epsilon(1e-12));
  const double n_delta = static_cast<double>(nx) * dx;
  CHECK(p.psd_m2m(peak) == Approx(a * a * n_delta / 2.0).epsilon(1e-12));  // a²/(2Δf)
  CHECK(p.psd_m2m.sum() - p.psd_m2m(peak) < 1e-20 * p.psd_m2m(peak));      // no leakage
  CHECK(bandLimitedRms(p, 0.0, INFINITY) == Approx(a / std::sqrt(2.0)).epsilon(1e-12));
  CHECK(bandLimitedRms(p, 0.9 / lambda, 1.1 / lambda) == Approx(a / std::sqrt(2.0)).epsilon(1e-12));
  CHECK(bandLimitedRms(p, 1.2 / lambda, 1e9) < 1e-12 * a);

  PsdOptions hann;
  hann.window = Window::kHann;
  const Psd1d ph = psd1d(s, hann);
  CHECK(ph.psd_m2m(peak) == Approx(a * a * n_delta / 3.0).epsilon(1e-12));
  CHECK(ph.psd_m2m(peak + 1) == Approx(ph.psd_m2m(peak) / 4.0).epsilon(1e-12));  // Hann: ±1 bins
  CHECK(ph.psd_m2m(peak + 2) < 1e-20 * ph.psd_m2m(peak));

  // 2-D: two peaks at (±1/λ, 0), each a²·Nx·Ny·Δx·Δy/4.
  const Psd2d p2 = psd2d(s);
  const Eigen::Index cx = nx / 2;
  const Eigen::Index cy = ny / 2;
  const double h = a * a * static_cast<double>(nx * ny) * dx * dx / 4.0;
  CHECK(p2.fx_cpm(cx + k0) == Approx(1.0 / lambda).epsilon(1e-12));
  CHECK(p2.psd_m2m2(cy, cx + k0) == Approx(h).epsilon(1e-12));
  CHECK(p2.psd_m2m2(cy, cx - k0) == Approx(h).epsilon(1e-12));
  CHECK(bandLimitedRms(p2, 0.9 / lambda, 1.1 / lambda) == Approx(a / std::sqrt(2.0)).epsilon(1e-12));
}

TEST_CASE("white noise of variance sigma^2 gives the flat PSD levels", "[psd]") {
  const double sigma = 2e-9;
  const double dx = 0.1e-3;
  const double dy = 0.2e-3;
  const Surface s = randomSurface(256, 512, dx, dy, sigma, 0.0, 41);
  for (Window w : {Window::kNone, Window::kHann, Window::kWelch}) {
    PsdOptions o;
    o.window = w;
    const Psd1d p = psd1d(s, o);
    // One-sided 1-D level 2σ²Δx. Each bin averages 512 rows of a χ²₂ variable (relative sd
    // 1/√512 ≈ 4.4 % without window); the mean over 127 interior bins has sd ≈ 0.4 %.
    const double level = 2.0 * sigma * sigma * dx;
    const Eigen::VectorXd interior = p.psd_m2m.segment(1, 126);
    CHECK(interior.mean() == Approx(level).epsilon(0.03));
    CHECK(interior.maxCoeff() < 1.3 * level);
    CHECK(interior.minCoeff() > 0.7 * level);
  }
  // 2-D two-sided level σ²ΔxΔy (mean over ~1.3e5 bins: sd 0.3 %); radial average is flat too.
  const Psd2d p2 = psd2d(s);
  CHECK(p2.psd_m2m2.mean() == Approx(sigma * sigma * dx * dy).epsilon(0.02));
  const RadialPsd r = radialAverage(p2);
  const double rad_ms = (r.psd_m2m2.array() * r.count.cast<double>().array()).sum() * p2.dfx_cpm *
                        p2.dfy_cpm;
  CHECK(rad_ms == Approx(sumP2(p2)).epsilon(1e-12));  // every 2-D bin is in exactly one ring
  for (Eigen::Index b = 10; b < 60; ++b) {
    CHECK(r.psd_m2m2(b) == Approx(sigma * sigma * dx * dy).epsilon(0.35));
  }
}

TEST_CASE("radial average of an isotropic ring and band-limited rms of an annulus", "[psd]") {
  // cos(2π(kx x + ky y)) with |k| = 5 for (3, 4) and (5, 0): both land in radial bin 5.
  const Eigen::Index n = 64;
  const double dx = 1e-4;
  Surface s = makeCenteredSurface(n, n, dx, dx);
  const double a = 10e-9;
  for (Eigen::Index iy = 0; iy < n; ++iy) {
    for (Eigen::Index ix = 0; ix < n; ++ix) {
      const double t = 2.0 * std::numbers::pi / static_cast<double>(n);
      s.height_m(iy, ix) = a * std::cos(t * (3 * ix + 4 * iy)) + a * std::cos(t * 5 * ix) +
                           a * std::sin(t * 20 * iy);
    }
  }
  const Psd2d p2 = psd2d(s);
  const RadialPsd r = radialAverage(p2);
  const double df = 1.0 / (n * dx);
  // Four peaks (±f of two cosines), each a²NxNyΔxΔy/4 = a²/(4Δf²).
  const double ring5 = a * a / (df * df);
  Eigen::Index b5 = -1;
  for (Eigen::Index b = 0; b < r.frequency_cpm.size(); ++b) {
    if (std::abs(r.frequency_cpm(b) - 5 * df) < 1e-9 * df) b5 = b;
  }
  REQUIRE(b5 >= 0);
  CHECK(r.psd_m2m2(b5) * r.count(b5) == Approx(ring5).epsilon(1e-12));
  CHECK(bandLimitedRms(p2, 4.5 * df, 5.5 * df) == Approx(a).epsilon(1e-12));  // two sines a/√2
  CHECK(bandLimitedRms(p2, 19.5 * df, 20.5 * df) == Approx(a / std::sqrt(2.0)).epsilon(1e-12));
}

TEST_CASE("Psd1dEngine reused over surfaces equals the one-shot psd1d", "[psd]") {
  PsdOptions o;
  o.window = Window::kWelch;
  o.direction = PsdDirection::kBoth;
  Psd1dEngine engine(40, 40, o);
  for (std::uint64_t seed : {1, 2, 3}) {
    Surface s = randomSurface(40, 40, 1e-4, 1e-4, 1e-9, 2e-9, seed);
    s.valid = circularMask(s, {0.0, 0.0}, 1.5e-3 + 0.3e-3 * static_cast<double>(seed));
    const Psd1d a = engine.compute(s);
    const Psd1d b = psd1d(s, o);
    CHECK((a.psd_m2m.array() == b.psd_m2m.array()).all());
    CHECK(a.n_lines == b.n_lines);
    CHECK(a.n_lines < 80);  // lines outside the disk have no valid sample
  }
  CHECK_THROWS_WITH(engine.compute(makeCenteredSurface(41, 40, 1e-4, 1e-4)),
                    Catch::Contains("planned for 40 x 40"));
  CHECK_THROWS_AS(engine.compute(makeCenteredSurface(40, 40, 1e-4, 2e-4)), std::invalid_argument);
  CHECK(o.describe().find("one-sided") != std::string::npos);
  CHECK(o.describe(true).find("two-sided") != std::string::npos);
}

TEST_CASE("Psd1dEngine over rows in blocks, and with a mask, is bit-identical to the whole-grid "
          "transform of the restricted surface", "[psd]") {
  // Sizes of the benchmark (2048), of the experiments' grids (odd, prime) and tiny ones; a
  // partial last block, lines without a valid sample (outside the disk) and lines inside it.
  for (const auto& [nx, ny] : {std::pair<Eigen::Index, Eigen::Index>{40, 40}, {53, 37}, {375, 376},
                               {601, 601}, {2048, 2048}}) {
    for (Window window : {Window::kNone, Window::kHann}) {
      CAPTURE(nx, ny, windowName(window));
      Surface s = randomSurface(nx, ny, 1e-4, 1e-4, 1e-9, 2e-9, static_cast<std::uint64_t>(nx));
      s.valid = circularMask(s, {0.0, 0.0}, 0.9e-4 * static_cast<double>(std::min(nx, ny)));
      const Mask aperture = circularMask(s, {0.2e-4, -0.1e-4}, 0.7e-4 * static_cast<double>(std::min(nx, ny)));
      PsdOptions o;
      o.window = window;
      Psd1dEngine engine(ny, nx, o);
      const Surface restricted = restrictToMask(s, aperture);
      const Psd1d masked = engine.compute(s, aperture);
      const Psd1d reference = referenceRowsPsd(restricted, o);
      CHECK((masked.psd_m2m.array() == reference.psd_m2m.array()).all());
      CHECK(masked.n_lines == reference.n_lines);
      CHECK(masked.n_lines < ny);
      const Psd1d whole = engine.compute(s);
      const Psd1d whole_reference = referenceRowsPsd(s, o);
      CHECK((whole.psd_m2m.array() == whole_reference.psd_m2m.array()).all());
      CHECK((psd1d(restricted, o).psd_m2m.array() == masked.psd_m2m.array()).all());
    }
  }
  Psd1dEngine engine(40, 40);
  CHECK_THROWS_WITH(engine.compute(makeCenteredSurface(40, 40, 1e-4, 1e-4), Mask::Constant(40, 41, true)),
                    Catch::Contains("mask is 40 x 41"));
}

TEST_CASE("psd: invalid input is rejected with the reason", "[psd]") {
  Surface s = makeCenteredSurface(8, 6, 1e-4, 1e-4);
  PsdOptions both;
  both.direction = PsdDirection::kBoth;
  CHECK_THROWS_AS(psd1d(s, both), std::invalid_argument);
  s.valid.setConstant(false);
  CHECK_THROWS_AS(psd1d(s), std::invalid_argument);
  CHECK_THROWS_AS(psd2d(s), std::invalid_argument);
  CHECK(windowFromName("Hann") == Window::kHann);
  CHECK_THROWS_WITH(windowFromName("kaiser"), Catch::Contains("kaiser"));
}

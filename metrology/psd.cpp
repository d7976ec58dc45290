#include "metrology/psd.hpp"

#include "metrology/fft.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace smoothsim::metrology {
namespace {

Eigen::VectorXd windowValues(Window window, Eigen::Index n) {
  Eigen::VectorXd w(n);
  const double nd = static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double id = static_cast<double>(i);
    switch (window) {
      case Window::kNone:
        w(i) = 1.0;
        break;
      case Window::kHann:
        w(i) = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * id / nd);
        break;
      case Window::kWelch: {
        const double u = (id - 0.5 * nd) / (0.5 * nd);
        w(i) = 1.0 - u * u;
        break;
      }
    }
  }
  return w;
}

double validMean(const Surface& surface, const char* where) {
  const Eigen::Index n = surface.valid.count();
  if (n == 0) throw std::invalid_argument(std::string(where) + ": the surface has no valid pixel");
  return surface.valid.select(surface.height_m, 0.0).sum() / static_cast<double>(n);
}

// The mean over valid (and inside `mask`, if given) pixels. Summed in row-major order from 0 over
// the used pixels only: the same partial sums as Eigen's select(…).sum() over the whole grid
// (a scalar row-major loop that adds +0 at the other pixels), at half the memory traffic when
// the aperture covers half the map.
double validMean(const Surface& surface, const Mask* mask, const char* where) {
  if (mask == nullptr) return validMean(surface, where);
  double sum = 0.0;
  Eigen::Index n = 0;
  const Eigen::Index size = surface.height_m.size();
  const double* z = surface.height_m.data();
  const bool* valid = surface.valid.data();
  const bool* inside = mask->data();
  for (Eigen::Index i = 0; i < size; ++i) {
    if (!(valid[i] && inside[i])) continue;
    sum += z[i];
    ++n;
  }
  if (n == 0) throw std::invalid_argument(std::string(where) + ": the surface has no valid pixel");
  return sum / static_cast<double>(n);
}

std::string lowerCase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const char* windowName(Window window) {
  switch (window) {
    case Window::kNone:
      return "none";
    case Window::kHann:
      return "hann";
    case Window::kWelch:
      return "welch";
  }
  return "?";
}

Window windowFromName(const std::string& name) {
  const std::string n = lowerCase(name);
  for (Window w : {Window::kNone, Window::kHann, Window::kWelch}) {
    if (n == windowName(w)) return w;
  }
  throw std::invalid_argument("unknown PSD window '" + name + "', expected none, hann or welch");
}

const char* directionName(PsdDirection direction) {
  switch (direction) {
    case PsdDirection::kRows:
      return "rows";
    case PsdDirection::kColumns:
      return "columns";
    case PsdDirection::kBoth:
      return "rows and columns";
  }
  return "?";
}

std::string PsdOptions::describe(bool two_dimensional) const {
  std::string out;
  if (two_dimensional) {
    out = "2-D two-sided PSD vs spatial frequency (fx, fy), separable window ";
  } else {
    out = "1-D one-sided PSD vs spatial frequency f, averaged over ";
    out += directionName(direction);
    out += ", window ";
  }
  out += windowName(window);
  out += " normalised by the sum of w^2 over valid samples, ";
  out += remove_mean ? "mean of valid pixels removed, " : "mean kept, ";
  out += "invalid pixels 0 after mean removal; ";
  out += two_dimensional ? "sum P2 dfx dfy = mean square" : "sum S1 df = mean square";
  if (remove_mean) out += " = variance";
  if (window != Window::kNone) out += " (window-weighted)";
  return out;
}

Psd1dEngine::Psd1dEngine(Eigen::Index ny, Eigen::Index nx, const PsdOptions& options)
    : options_(options), ny_(ny), nx_(nx) {
  const bool rows = options.direction != PsdDirection::kColumns;
  const bool cols = options.direction != PsdDirection::kRows;
  if (options.direction == PsdDirection::kBoth && nx != ny) {
    throw std::invalid_argument("psd1d: rows and columns can be pooled only on a square grid, got " +
                                std::to_string(ny) + " x " + std::to_string(nx));
  }
  const Eigen::Index n = rows ? nx : ny;
  if (n < 2 || (rows ? ny : nx) < 1) {
    throw std::invalid_argument("psd1d: need at least 2 samples per line and 1 line, got " +
                                std::to_string(ny) + " x " + std::to_string(nx));
  }
  window_ = windowValues(options.window, n);
  if (rows) rows_fft_.emplace(std::min(ny, kFftRowBlock), nx);
  if (cols) columns_fft_.emplace(nx, ny);
  power_.resize(n / 2 + 1);
  line_weight_.resize(std::max(nx, ny));
}

// Adds Σ_lines |Z_k|² into power_ and Σ_lines Σ_valid w² into weight for the rows of the
// mean-removed surface, invalid samples 0. The lines with a valid sample are packed into the
// block buffer and transformed kFftRowBlock at a time while they are in cache; a line without one is
// all zeros and would add exactly +0 to every bin. The sums run over the lines in order, as a
// transform of the whole grid at once would.
void Psd1dEngine::accumulateRows(const Surface& surface, const Mask* mask, double offset,
                                 double& weight, Eigen::Index& n_lines) {
  RowFft& fft = *rows_fft_;
  const Eigen::Index block = fft.rows();
  const Eigen::Index n = nx_;
  auto real = fft.realBuffer();
  const Eigen::VectorXd& w = window_;
  Eigen::Index filled = 0;
  auto flush = [&] {
    if (filled == 0) return;
    fft.executeForward();
    const auto spectrum = fft.spectrumBuffer();
    for (Eigen::Index r = 0; r < filled; ++r) power_.array() += spectrum.row(r).abs2().transpose();
    filled = 0;
  };
  for (Eigen::Index r = 0; r < ny_; ++r) {
    const double* z = surface.height_m.row(r).data();
    const bool* valid = surface.valid.row(r).data();
    const bool* inside = mask ? mask->row(r).data() : nullptr;
    double* line = real.row(filled).data();
    double line_weight = 0.0;
    for (Eigen::Index c = 0; c < n; ++c) {
      const bool ok = valid[c] && (inside == nullptr || inside[c]);
      line[c] = ok ? (z[c] - offset) * w(c) : 0.0;
      line_weight += ok ? w(c) * w(c) : 0.0;
    }
    weight += line_weight;
    if (line_weight > 0.0) {
      ++n_lines;
      if (++filled == block) flush();
    }
  }
  flush();
}

// As accumulateRows for the columns, through the whole-grid batched RowFft (columns written
// through 32 × 32 tiles, to stay in cache); the power is summed over the spectrum row by row,
// which is contiguous.
void Psd1dEngine::accumulateColumns(const Surface& surface, const Mask* mask, double offset,
                                    double& weight, Eigen::Index& n_lines) {
  RowFft& fft = *columns_fft_;
  const Eigen::Index lines = fft.rows();
  const Eigen::Index n = fft.cols();
  auto real = fft.realBuffer();
  const auto& z = surface.height_m;
  const auto& valid = surface.valid;
  const Eigen::VectorXd& w = window_;
  line_weight_.head(lines).setZero();
  constexpr Eigen::Index kTile = 32;
  for (Eigen::Index r0 = 0; r0 < lines; r0 += kTile) {
    for (Eigen::Index c0 = 0; c0 < n; c0 += kTile) {
      const Eigen::Index r1 = std::min(r0 + kTile, lines);
      const Eigen::Index c1 = std::min(c0 + kTile, n);
      for (Eigen::Index c = c0; c < c1; ++c) {    // surface row c
        for (Eigen::Index r = r0; r < r1; ++r) {  // surface column r
          const bool ok = valid(c, r) && (mask == nullptr || (*mask)(c, r));
          real(r, c) = ok ? (z(c, r) - offset) * w(c) : 0.0;
          line_weight_(r) += ok ? w(c) * w(c) : 0.0;
        }
      }
    }
  }
  for (Eigen::Index r = 0; r < lines; ++r) {
    if (line_weight_(r) > 0.0) ++n_lines;
    weight += line_weight_(r);
  }
  fft.executeForward();
  const auto spectrum = fft.spectrumBuffer();
  for (Eigen::Index r = 0; r < lines; ++r) power_.array() += spectrum.row(r).abs2().transpose();
}

Psd1d Psd1dEngine::compute(const Surface& surface) { return run(surface, nullptr); }

Psd1d Psd1dEngine::compute(const Surface& surface, const Mask& mask) {
  if (mask.rows() != surface.ny() || mask.cols() != surface.nx()) {
    throw std::invalid_argument("Psd1dEngine: mask is " + std::to_string(mask.rows()) + " x " +
                                std::to_string(mask.cols()) + ", surface is " +
                                std::to_string(surface.ny()) + " x " +
                                std::to_string(surface.nx()));
  }
  return run(surface, &mask);
}

Psd1d Psd1dEngine::run(const Surface& surface, const Mask* mask) {
  if (surface.ny() != ny_ || surface.nx() != nx_ || surface.valid.rows() != ny_ ||
      surface.valid.cols() != nx_) {
    throw std::invalid_argument("Psd1dEngine: planned for " + std::to_string(ny_) + " x " +
                                std::to_string(nx_) + ", got " + std::to_string(surface.ny()) +
                                " x " + std::to_string(surface.nx()));
  }
  if (options_.direction == PsdDirection::kBoth &&
      std::abs(surface.dx_m - surface.dy_m) > 1e-9 * surface.dx_m) {
    throw std::invalid_argument("psd1d: rows and columns can be pooled only with dx = dy, got dx " +
                                std::to_string(surface.dx_m) + " m, dy " +
                                std::to_string(surface.dy_m) + " m");
  }
  const double mean = validMean(surface, mask, "psd1d");
  const double offset = options_.remove_mean ? mean : 0.0;
  power_.setZero();
  double weight = 0.0;
  Eigen::Index n_lines = 0;
  if (rows_fft_) accumulateRows(surface, mask, offset, weight, n_lines);
  if (columns_fft_) accumulateColumns(surface, mask, offset, weight, n_lines);

  const double spacing = rows_fft_ ? surface.dx_m : surface.dy_m;
  const Eigen::Index n = window_.size();
  const Eigen::Index half = power_.size();
  Psd1d psd;
  psd.options = options_;
  psd.n_lines = n_lines;
  psd.df_cpm = 1.0 / (static_cast<double>(n) * spacing);
  psd.frequency_cpm =
      Eigen::VectorXd::LinSpaced(half, 0.0, static_cast<double>(half - 1)) * psd.df_cpm;
  // One-sided: double every bin that has a distinct negative-frequency twin.
  psd.psd_m2m = power_ * (2.0 * spacing / weight);
  psd.psd_m2m(0) *= 0.5;
  if (n % 2 == 0) psd.psd_m2m(half - 1) *= 0.5;
  return psd;
}

Psd1d psd1d(const Surface& surface, const PsdOptions& options) {
  return Psd1dEngine(surface.ny(), surface.nx(), options).compute(surface);
}

Psd2d psd2d(const Surface& surface, const PsdOptions& options) {
  const Eigen::Index nx = surface.nx();
  const Eigen::Index ny = surface.ny();
  const double mean = validMean(surface, "psd2d");
  const double offset = options.remove_mean ? mean : 0.0;
  const Eigen::VectorXd wx = windowValues(options.window, nx);
  const Eigen::VectorXd wy = windowValues(options.window, ny);
  Fft2d fft(ny, nx);
  auto real = fft.realBuffer();
  double weight = 0.0;
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      const double w = wx(ix) * wy(iy);
      const bool ok = surface.valid(iy, ix);
      real(iy, ix) = ok ? (surface.height_m(iy, ix) - offset) * w : 0.0;
      weight += ok ? w * w : 0.0;
    }
  }
  fft.executeForward();
  const auto spectrum = fft.spectrumBuffer();
  Psd2d psd;
  psd.options = options;
  psd.dfx_cpm = 1.0 / (static_cast<double>(nx) * surface.dx_m);
  psd.dfy_cpm = 1.0 / (static_cast<double>(ny) * surface.dy_m);
  psd.fx_cpm = (Eigen::VectorXd::LinSpaced(nx, 0.0, static_cast<double>(nx - 1)).array() -
                static_cast<double>(nx / 2)) * psd.dfx_cpm;
  psd.fy_cpm = (Eigen::VectorXd::LinSpaced(ny, 0.0, static_cast<double>(ny - 1)).array() -
                static_cast<double>(ny / 2)) * psd.dfy_cpm;
  psd.psd_m2m2.resize(ny, nx);
  const double scale = surface.dx_m * surface.dy_m / weight;
  const Eigen::Index half = nx / 2 + 1;
  for (Eigen::Index ky = 0; ky < ny; ++ky) {
    const Eigen::Index sy = (ky + ny / 2) % ny;  // fftshift: bin ky → row of its frequency
    for (Eigen::Index kx = 0; kx < nx; ++kx) {
      // Bins kx > nx/2 are the Hermitian twins of (−ky, nx − kx) in the half-spectrum.
      const double p = kx < half ? std::norm(spectrum(ky, kx))
                                 : std::norm(spectrum((ny - ky) % ny, nx - kx));
      psd.psd_m2m2(sy, (kx + nx / 2) % nx) = p * scale;
    }
  }
  return psd;
}

RadialPsd radialAverage(const Psd2d& psd) {
  RadialPsd out;
  out.df_cpm = std::max(psd.dfx_cpm, psd.dfy_cpm);
  const Eigen::Index ny = psd.psd_m2m2.rows();
  const Eigen::Index nx = psd.psd_m2m2.cols();
  const double f_max = std::hypot(psd.fx_cpm.cwiseAbs().maxCoeff(), psd.fy_cpm.cwiseAbs().maxCoeff());
  const auto n_bins = static_cast<std::size_t>(std::floor(f_max / out.df_cpm + 0.5)) + 1;
  std::vector<double> sum(n_bins, 0.0);
  std::vector<int> count(n_bins, 0);
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      const double f = std::hypot(psd.fx_cpm(ix), psd.fy_cpm(iy));
      const auto b = static_cast<std::size_t>(std::floor(f / out.df_cpm + 0.5));
      sum[b] += psd.psd_m2m2(iy, ix);
      ++count[b];
    }
  }
  const auto filled = static_cast<Eigen::Index>(
      std::count_if(count.begin(), count.end(), [](int c) { return c > 0; }));
  out.frequency_cpm.resize(filled);
  out.psd_m2m2.resize(filled);
  out.count.resize(filled);
  Eigen::Index k = 0;
  for (std::size_t b = 0; b < n_bins; ++b) {
    if (count[b] == 0) continue;
    out.frequency_cpm(k) = static_cast<double>(b) * out.df_cpm;
    out.psd_m2m2(k) = sum[b] / count[b];
    out.count(k) = count[b];
    ++k;
  }
  return out;
}

double bandLimitedRms(const Psd1d& psd, double f_lo_cpm, double f_hi_cpm) {
  if (std::isnan(f_lo_cpm) || std::isnan(f_hi_cpm) || f_lo_cpm < 0.0 || f_hi_cpm < f_lo_cpm) {
    throw std::invalid_argument("bandLimitedRms: need 0 <= f_lo <= f_hi [cycles/m], got " +
                                std::to_string(f_lo_cpm) + ", " + std::to_string(f_hi_cpm));
  }
  double ms = 0.0;
  for (Eigen::Index k = 0; k < psd.frequency_cpm.size(); ++k) {
    const double f = psd.frequency_cpm(k);
    if (f >= f_lo_cpm * (1.0 - kBandEdgeTolerance) && f <= f_hi_cpm * (1.0 + kBandEdgeTolerance)) {
      ms += psd.psd_m2m(k);
    }
  }
  return std::sqrt(ms * psd.df_cpm);
}

double bandLimitedRms(const Psd2d& psd, double f_lo_cpm, double f_hi_cpm) {
  if (std::isnan(f_lo_cpm) || std::isnan(f_hi_cpm) || f_lo_cpm < 0.0 || f_hi_cpm < f_lo_cpm) {
    throw std::invalid_argument("bandLimitedRms: need 0 <= f_lo <= f_hi [cycles/m], got " +
                                std::to_string(f_lo_cpm) + ", " + std::to_string(f_hi_cpm));
  }
  const double lo2 = f_lo_cpm * f_lo_cpm * (1.0 - kBandEdgeTolerance);
  const double hi2 = f_hi_cpm * f_hi_cpm * (1.0 + kBandEdgeTolerance);
  double ms = 0.0;
  for (Eigen::Index iy = 0; iy < psd.psd_m2m2.rows(); ++iy) {
    for (Eigen::Index ix = 0; ix < psd.psd_m2m2.cols(); ++ix) {
      const double f2 = psd.fx_cpm(ix) * psd.fx_cpm(ix) + psd.fy_cpm(iy) * psd.fy_cpm(iy);
      if (f2 >= lo2 && f2 <= hi2) ms += psd.psd_m2m2(iy, ix);
    }
  }
  return std::sqrt(ms * psd.dfx_cpm * psd.dfy_cpm);
}

}  // namespace smoothsim::metrology

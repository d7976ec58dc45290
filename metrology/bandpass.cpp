#include "metrology/bandpass.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace smoothsim::metrology {
namespace {

bool sameSpacing(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

std::string formatLength(double m) {
  std::ostringstream out;
  out << m * 1e3 << " mm";
  return out.str();
}

std::string formatBand(double low_m, double high_m);

// Validates before the members that depend on the options (the FFT plan) are built.
const BandpassOptions& checked(const BandpassOptions& options, Eigen::Index ny, Eigen::Index nx,
                               double dx_m, double dy_m) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("BandpassFilter: " + error);
  if (ny < 1 || nx < 1) {
    throw std::invalid_argument("BandpassFilter: grid must be at least 1 x 1, got " +
                                std::to_string(ny) + " x " + std::to_string(nx));
  }
  if (!(dx_m > 0.0) || !(dy_m > 0.0) || !std::isfinite(dx_m) || !std::isfinite(dy_m)) {
    throw std::invalid_argument("BandpassFilter: spacing must be finite and > 0 m, got dx " +
                                std::to_string(dx_m) + ", dy " + std::to_string(dy_m));
  }
  // The band must lie inside what the grid resolves in every direction: no wavelength below
  // two pixels (Nyquist) and none above the field. Otherwise the filter would keep part of the
  // band, or nothing, and PV = rms = 0 would look like a perfect surface (issue 18).
  const ResolvableBand resolvable = resolvableBand(ny, nx, dx_m, dy_m);
  const bool low_ok = options.low_wavelength_m >= resolvable.shortest_m * (1.0 - kBandEdgeTolerance);
  const bool high_ok = std::isinf(options.high_wavelength_m) ||
                       options.high_wavelength_m <= resolvable.longest_m * (1.0 + kBandEdgeTolerance);
  if (!low_ok || !high_ok) {
    std::ostringstream msg;
    msg << "band-pass " << formatBand(options.low_wavelength_m, options.high_wavelength_m)
        << " is " << (options.low_wavelength_m > resolvable.longest_m ||
                      options.high_wavelength_m < resolvable.shortest_m ? "not" : "only partly")
        << " resolvable on a " << nx << " x " << ny << " px grid at " << formatLength(dx_m)
        << " x " << formatLength(dy_m) << " pitch: resolvable wavelengths are "
        << formatBand(resolvable.shortest_m, resolvable.longest_m)
        << " (2 pixels to the field)";
    throw std::invalid_argument(msg.str());
  }
  return options;
}

std::string formatBand(double low_m, double high_m) {
  std::ostringstream out;
  out << low_m * 1e3 << "-";
  if (std::isinf(high_m)) {
    out << "inf";
  } else {
    out << high_m * 1e3;
  }
  out << " mm";
  return out.str();
}

}  // namespace

ResolvableBand resolvableBand(Eigen::Index ny, Eigen::Index nx, double dx_m, double dy_m) {
  return {2.0 * std::max(dx_m, dy_m),
          std::min(static_cast<double>(nx) * dx_m, static_cast<double>(ny) * dy_m)};
}

bool BandpassOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!std::isfinite(low_wavelength_m) || low_wavelength_m <= 0.0) {
    msg << "band-pass low_wavelength_m = " << low_wavelength_m << ", expected finite > 0";
  } else if (std::isnan(high_wavelength_m) || high_wavelength_m <= low_wavelength_m) {
    msg << "band-pass high_wavelength_m = " << high_wavelength_m
        << ", expected > low_wavelength_m = " << low_wavelength_m << " (or +inf)";
  } else if (pad_factor < 1 || pad_factor > 8) {
    msg << "band-pass pad_factor = " << pad_factor << ", expected 1..8";
  } else {
    return true;
  }
  if (error) *error = msg.str();
  return false;
}

std::string BandpassOptions::describe() const {
  std::ostringstream out;
  out << "brick-wall FFT band-pass " << formatLength(low_wavelength_m) << " to "
      << (std::isinf(high_wavelength_m) ? std::string("inf") : formatLength(high_wavelength_m))
      << " (radial spatial frequency, edges inclusive, DC removed); invalid pixels = "
      << (fill == Fill::kZero ? "0" : "mean of valid pixels") << " before the FFT; "
      << (pad_factor == 1 ? std::string("no padding")
                          : "padded x" + std::to_string(pad_factor) + " per axis")
      << "; mask restored after (invalid pixels 0)";
  return out.str();
}

std::vector<std::pair<Eigen::Index, Eigen::Index>> BandpassFilter::keptColumnRanges(
    Eigen::Index pny, Eigen::Index pnx, double dx_m, double dy_m, const BandpassOptions& o) {
  const double f_lo = std::isinf(o.high_wavelength_m) ? 0.0 : 1.0 / o.high_wavelength_m;
  const double f_hi = 1.0 / o.low_wavelength_m;
  const double f2_lo = f_lo * f_lo * (1.0 - kBandEdgeTolerance);
  const double f2_hi = f_hi * f_hi * (1.0 + kBandEdgeTolerance);
  const Eigen::Index half = pnx / 2 + 1;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> kept(static_cast<std::size_t>(pny), {0, 0});
  for (Eigen::Index ky = 0; ky < pny; ++ky) {
    const double fy = fftFrequency(ky, pny, dy_m);
    Eigen::Index first = -1;
    Eigen::Index last = -1;
    for (Eigen::Index kx = 0; kx < half; ++kx) {
      const double fx = static_cast<double>(kx) / (static_cast<double>(pnx) * dx_m);
      const double f2 = fx * fx + fy * fy;
      const bool keep = f2 > 0.0 && f2 >= f2_lo && f2 <= f2_hi;
      if (keep) {
        if (first < 0) first = kx;
        assert(last < 0 || last == kx);  // contiguous: fx grows with kx
        last = kx + 1;
      }
    }
    if (first >= 0) kept[static_cast<std::size_t>(ky)] = {first, last};
  }
  return kept;
}

namespace {

Eigen::Index countBins(const std::vector<std::pair<Eigen::Index, Eigen::Index>>& kept) {
  Eigen::Index n = 0;
  for (const auto& [first, last] : kept) n += last - first;
  return n;
}

Eigen::Index leadingColumns(const std::vector<std::pair<Eigen::Index, Eigen::Index>>& kept) {
  Eigen::Index n = 1;  // at least one column, so that the plans exist when nothing is kept
  for (const auto& range : kept) n = std::max(n, range.second);
  return n;
}

}  // namespace

BandpassFilter::BandpassFilter(Eigen::Index ny, Eigen::Index nx, double dx_m, double dy_m,
                               const BandpassOptions& options, bool measure_plan)
    : options_(checked(options, ny, nx, dx_m, dy_m)),
      ny_(ny),
      nx_(nx),
      pny_(ny * options.pad_factor),
      pnx_(nx * options.pad_factor),
      dx_m_(dx_m),
      dy_m_(dy_m),
      kept_columns_(keptColumnRanges(pny_, pnx_, dx_m, dy_m, options)),
      kept_bins_(countBins(kept_columns_)),
      kept_cols_(leadingColumns(kept_columns_)),
      rows_fft_(std::min(pny_, kFftRowBlock), pnx_, measure_plan),
      columns_fft_(pny_, kept_cols_, measure_plan) {
  block_rows_.reserve(static_cast<std::size_t>(rows_fft_.rows()));
}

// The 2-D r2c is the row r2c followed by the column c2c of the half-spectrum, and the c2r the
// column c2c followed by the row c2r; the columns kx ≥ kept_cols_ are zero after the mask, so
// only the leading kept_cols_ go through the column passes (in columns_fft_'s buffer, pny ×
// kept_cols_), and the row passes run kFftRowBlock rows at a time in cache.
void BandpassFilter::apply(const Surface& in, Surface& out) {
  if (in.ny() != ny_ || in.nx() != nx_ || !sameSpacing(in.dx_m, dx_m_) ||
      !sameSpacing(in.dy_m, dy_m_)) {
    std::ostringstream msg;
    msg << "BandpassFilter::apply: planned for " << ny_ << " x " << nx_ << " px at dx " << dx_m_
        << " m, dy " << dy_m_ << " m; got " << in.ny() << " x " << in.nx() << " px at dx "
        << in.dx_m << " m, dy " << in.dy_m << " m";
    throw std::invalid_argument(msg.str());
  }
  if (in.valid.rows() != ny_ || in.valid.cols() != nx_) {
    throw std::invalid_argument("BandpassFilter::apply: mask shape differs from the heights");
  }
  assert(&in != &out);

  double fill = 0.0;
  if (options_.fill == BandpassOptions::Fill::kValidMean) {
    const Eigen::Index n = in.valid.count();
    fill = n > 0 ? in.valid.select(in.height_m, 0.0).sum() / static_cast<double>(n) : 0.0;
  }
  const Eigen::Index half = pnx_ / 2 + 1;
  const Eigen::Index kc = kept_cols_;
  auto real = rows_fft_.realBuffer();
  auto spectrum = rows_fft_.spectrumBuffer();
  auto columns = columns_fft_.buffer();

  // Forward row pass into the leading columns of the half-spectrum.
  auto flushForward = [&] {
    if (block_rows_.empty()) return;
    rows_fft_.executeForward();
    for (std::size_t b = 0; b < block_rows_.size(); ++b) {
      columns.row(block_rows_[b]) = spectrum.row(static_cast<Eigen::Index>(b)).head(kc);
    }
    block_rows_.clear();
  };
  for (Eigen::Index r = 0; r < pny_; ++r) {
    auto line = real.row(static_cast<Eigen::Index>(block_rows_.size()));
    bool zero = fill == 0.0;
    if (r < ny_) {
      const double* z = in.height_m.row(r).data();
      const bool* valid = in.valid.row(r).data();
      for (Eigen::Index c = 0; c < nx_; ++c) {
        const double v = valid[c] ? z[c] : fill;
        line(c) = v;
        zero = zero && v == 0.0;
      }
    }
    if (zero) {  // an all-zero row has an all-zero spectrum
      columns.row(r).setZero();
      continue;
    }
    line.tail(pnx_ - (r < ny_ ? nx_ : 0)).setConstant(fill);
    block_rows_.push_back(r);
    if (static_cast<Eigen::Index>(block_rows_.size()) == rows_fft_.rows()) flushForward();
  }
  flushForward();

  // Column passes and the annulus mask (scaled by 1/(pny·pnx) for the unnormalised pair).
  columns_fft_.executeForward();
  const double scale = 1.0 / (static_cast<double>(pny_) * static_cast<double>(pnx_));
  for (Eigen::Index ky = 0; ky < pny_; ++ky) {
    const auto [first, last] = kept_columns_[static_cast<std::size_t>(ky)];
    auto row = columns.row(ky);
    row.head(first).setZero();
    row.segment(first, last - first) *= scale;
    row.tail(kc - last).setZero();
  }
  columns_fft_.executeBackward();

  // Backward row pass of the rows that are kept (cropped, with a valid pixel), mask restored.
  out.dx_m = in.dx_m;
  out.dy_m = in.dy_m;
  out.x0_m = in.x0_m;
  out.y0_m = in.y0_m;
  out.valid = in.valid;
  out.height_m.resize(ny_, nx_);
  auto flushBackward = [&] {
    if (block_rows_.empty()) return;
    rows_fft_.executeInverse();  // destroys the block's spectrum: it is rewritten per block
    for (std::size_t b = 0; b < block_rows_.size(); ++b) {
      const Eigen::Index r = block_rows_[b];
      out.height_m.row(r) =
          in.valid.row(r).select(real.row(static_cast<Eigen::Index>(b)).head(nx_), 0.0);
    }
    block_rows_.clear();
  };
  for (Eigen::Index r = 0; r < ny_; ++r) {
    if (!in.valid.row(r).any()) {
      out.height_m.row(r).setZero();
      continue;
    }
    auto line = spectrum.row(static_cast<Eigen::Index>(block_rows_.size()));
    line.head(kc) = columns.row(r);
    line.tail(half - kc).setZero();
    block_rows_.push_back(r);
    if (static_cast<Eigen::Index>(block_rows_.size()) == rows_fft_.rows()) flushBackward();
  }
  flushBackward();
}

Surface bandpass(const Surface& surface, const BandpassOptions& options) {
  BandpassFilter filter(surface.ny(), surface.nx(), surface.dx_m, surface.dy_m, options);
  Surface out;
  filter.apply(surface, out);
  return out;
}

}  // namespace smoothsim::metrology

#pragma once
// Power spectral densities of a Surface (DESIGN.md §4.5). SI throughout: frequencies in cycles/m,
// 1-D PSD in m²·m, 2-D PSD in m²·m² (convert to cycles/mm, nm²·mm, nm²·mm² only for output).
//
// Conventions (for a line z_n, n = 0..N−1, spacing Δ, window w_n, after the optional mean removal;
// invalid pixels are set to 0 after the mean removal, i.e. to the mean):
//   Z_k = Σ_n w_n z_n e^{−2πi kn/N},  Δf = 1/(NΔ),  f_k = k Δf,
//   two-sided P_k = Δ |Z_k|² / W with W = Σ_n w_n² over the VALID samples,
//   one-sided S_0 = P_0, S_k = 2 P_k (0 < k < N/2), S_{N/2} = P_{N/2} (N even); k = 0..⌊N/2⌋.
// Averaging over lines pools them: S_k = Σ_lines 2Δ|Z_k|² / Σ_lines W (lines with no valid
// sample are skipped). Hence (Parseval) Σ_k S_k Δf = Σ w² z² / Σ w² over the valid samples: for the
// rectangular window (kNone) this is exactly the mean square of the valid samples — σ², the
// variance, when the mean is removed; for Hann/Welch it is the window-weighted mean square, whose
// expectation is σ² for a stationary surface.
// 2-D: P2[ky, kx] = Δx Δy |Z_{ky,kx}|² / W, W = Σ w(x)²w(y)² over valid pixels (separable window),
// two-sided, so Σ P2 Δfx Δfy = mean square (rectangular window).
// A full-valid line holding a sine of amplitude a at an exact bin frequency f_k gives the one-sided
// peak S_k = a²·N·Δ/2 = a²/(2Δf) (kNone) or a²·N·Δ/3 (kHann, whose energy also spreads into k±1).
// With a mask, gaps multiply the line by the mask: the PSD is convolved with the mask's spectrum
// (leakage), although Parseval still holds as stated.

#include "metrology/fft.hpp"
#include "metrology/surface.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace smoothsim::metrology {

enum class Window {
  kNone,   ///< rectangular, w = 1
  kHann,   ///< periodic Hann w_n = 0.5 − 0.5 cos(2πn/N)
  kWelch,  ///< periodic Welch w_n = 1 − ((n − N/2)/(N/2))²
};
/// "none", "hann", "welch".
const char* windowName(Window window);
/// Inverse of windowName (case-insensitive); throws std::invalid_argument naming the bad value.
Window windowFromName(const std::string& name);

/// Which lines a 1-D PSD averages.
enum class PsdDirection {
  kRows,     ///< transform along x (each row), frequency in cycles/m along x
  kColumns,  ///< transform along y (each column)
  kBoth,     ///< pool rows and columns; needs nx == ny and dx == dy (relative 1e-9)
};
const char* directionName(PsdDirection direction);

struct PsdOptions {
  Window window = Window::kNone;          ///< taper applied to each line (2-D: separable)
  PsdDirection direction = PsdDirection::kRows;  ///< 1-D only
  bool remove_mean = true;                ///< subtract the mean of all valid pixels first
  /// e.g. "1-D one-sided PSD averaged over rows, window none normalised by Σw², mean removed,
  /// Σ S1 Δf = σ²".
  [[nodiscard]] std::string describe(bool two_dimensional = false) const;
};

/// 1-D one-sided PSD averaged over lines.
struct Psd1d {
  Eigen::VectorXd frequency_cpm;  ///< f_k = k Δf [cycles/m], k = 0..⌊N/2⌋
  Eigen::VectorXd psd_m2m;        ///< S_k [m²·m]
  double df_cpm = 0.0;            ///< Δf [cycles/m]
  Eigen::Index n_lines = 0;       ///< lines pooled (with at least one valid sample)
  PsdOptions options;             ///< what produced it
};

/// 2-D two-sided PSD, zero frequency at the centre (fftshift order): index i along x has
/// frequency (i − ⌊nx/2⌋)·Δfx, likewise along y.
struct Psd2d {
  Eigen::VectorXd fx_cpm;  ///< nx frequencies along x [cycles/m], ascending
  Eigen::VectorXd fy_cpm;  ///< ny frequencies along y [cycles/m], ascending
  Grid psd_m2m2;           ///< ny × nx, P2 [m²·m²]
  double dfx_cpm = 0.0;    ///< Δfx = 1/(nx dx) [cycles/m]
  double dfy_cpm = 0.0;    ///< Δfy = 1/(ny dy) [cycles/m]
  PsdOptions options;
};

/// Radially averaged 2-D PSD: bin b collects the bins with b·Δ − Δ/2 ≤ |f| < b·Δ + Δ/2,
/// Δ = max(Δfx, Δfy); value = arithmetic mean of P2 in the bin [m²·m²] (still a 2-D density).
/// Only non-empty bins are returned.
struct RadialPsd {
  Eigen::VectorXd frequency_cpm;  ///< bin centre b·Δ [cycles/m]
  Eigen::VectorXd psd_m2m2;       ///< mean P2 in the bin [m²·m²]
  Eigen::VectorXi count;          ///< 2-D bins averaged
  double df_cpm = 0.0;            ///< Δ [cycles/m]
};

/// Throws std::invalid_argument if the surface has no valid pixel, fewer than 2 samples per line,
/// or kBoth on a non-square grid. One-shot: plans and allocates per call (see Psd1dEngine).
Psd1d psd1d(const Surface& surface, const PsdOptions& options = {});

/// psd1d for many surfaces of one shape: the FFT plans and the work buffers are made once, so
/// compute() allocates only its small result (fresh 2048² buffers cost more than the FFT itself
/// on a machine with slow page faults). Rows are transformed a few at a time in a cache-sized
/// buffer, and lines without a valid sample are skipped (their spectrum is zero): the result is
/// bit-identical to transforming every line of the whole grid at once. Not thread-safe: one
/// engine per thread.
class Psd1dEngine {
 public:
  /// Throws std::invalid_argument on fewer than 2 samples per line or kBoth with nx != ny.
  Psd1dEngine(Eigen::Index ny, Eigen::Index nx, const PsdOptions& options = {});
  /// Throws std::invalid_argument on a shape mismatch, no valid pixel, or kBoth with dx != dy.
  Psd1d compute(const Surface& surface);
  /// The PSD of the surface restricted to `mask` (pixels outside it count as invalid), bit for
  /// bit compute(restrictToMask(surface, mask)) (evaluate.hpp) without the copy. Throws as
  /// compute(), and on a mask of another shape.
  Psd1d compute(const Surface& surface, const Mask& mask);

 private:
  Psd1d run(const Surface& surface, const Mask* mask);
  void accumulateRows(const Surface& surface, const Mask* mask, double offset, double& weight,
                      Eigen::Index& n_lines);
  void accumulateColumns(const Surface& surface, const Mask* mask, double offset,
                         double& weight, Eigen::Index& n_lines);
  PsdOptions options_;
  Eigen::Index ny_, nx_;
  Eigen::VectorXd window_;
  std::optional<RowFft> rows_fft_;     ///< a block of up to 8 lines of nx (rows)
  std::optional<RowFft> columns_fft_;  ///< nx lines of ny (columns)
  Eigen::VectorXd power_;              ///< Σ_lines |Z_k|²
  Eigen::VectorXd line_weight_;        ///< Σ_valid w² per line
};

/// Throws std::invalid_argument if the surface has no valid pixel.
Psd2d psd2d(const Surface& surface, const PsdOptions& options = {});
RadialPsd radialAverage(const Psd2d& psd);

/// √(Σ S_k Δf) over f_lo ≤ f_k ≤ f_hi [m] (frequencies in cycles/m, inclusive, rectangle rule).
/// With f_lo = 0 and f_hi = ∞ it is the rms (std, mean removed, rectangular window).
double bandLimitedRms(const Psd1d& psd, double f_lo_cpm, double f_hi_cpm);
/// √(Σ P2 Δfx Δfy) over the annulus f_lo ≤ √(fx² + fy²) ≤ f_hi [m].
double bandLimitedRms(const Psd2d& psd, double f_lo_cpm, double f_hi_cpm);

}  // namespace smoothsim::metrology

#pragma once
// RAII wrappers over FFTW plans (STYLE.md §11): 2-D real<->complex, batched 1-D along rows (real)
// and along columns (complex). FFTW stays private to fft.cpp.
// Plan once, execute many times. Planning is not thread-safe (guarded by a global mutex inside);
// execute() on distinct plans is.
//
// Plans and wisdom. FFTW_ESTIMATE picks a plan from an operation-count model; FFTW_MEASURE and
// FFTW_PATIENT time candidate plans and pick faster ones (960² pair: 10.8 ms ESTIMATE, 4.9 ms
// PATIENT), but the timing makes their choice differ from run to run. The project therefore
// ships FFTW *wisdom*: the plans FFTW_PATIENT chose once, for the sizes the experiments and the
// benchmarks use (metrology/fftw_wisdom.txt, written by bench/make_fftw_wisdom from the list
// bench/fftw_wisdom_sizes.txt). The first plan of a process imports it, so every plan of a
// listed size, ESTIMATE or not, is that fixed plan, in every run and on every thread; a size not
// listed is planned as before. A fixed plan is deterministic, but a different plan than
// ESTIMATE's rounds differently: results move in the last bits (tests/metrology/
// fft_wisdom_test.cpp and tests/removal/removal_test.cpp state and test by how much). FFTW
// rejects wisdom of another FFTW version; wisdom naming codelets the CPU lacks is dropped by
// FFTW's planner, which plans the size afresh (by FFTW's design; not testable on this machine):
// results are then as without wisdom.

#include <Eigen/Core>

#include <complex>
#include <memory>
#include <string>
#include <string_view>

namespace smoothsim::metrology {

/// Row-major complex half-spectrum: ny rows × (nx/2 + 1) columns (FFTW r2c layout).
using ComplexGrid =
    Eigen::Array<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RealGrid = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// How hard the planner looks for a fast plan when no wisdom covers the size (FFTW_ESTIMATE,
/// FFTW_MEASURE, FFTW_PATIENT; measured plans are faster but may differ from run to run), or
/// kFromWisdom: only a plan that FFTW_PATIENT wisdom holds, else the constructor throws
/// std::runtime_error (FFTW_WISDOM_ONLY | FFTW_PATIENT: is this size covered?).
enum class FftRigour { kEstimate, kMeasure, kPatient, kFromWisdom };

/// A forward (r2c) and backward (c2r) 2-D plan pair of one size, with its own aligned buffers.
/// Unnormalised like FFTW: inverse(forward(x)) = nx·ny·x.
class Fft2d {
 public:
  /// Plans ny rows × nx columns (both ≥ 1): from the wisdom if it holds the size, else `measure`
  /// uses FFTW_MEASURE (slower to plan, faster to run: worth it when one size is executed many
  /// times), else FFTW_ESTIMATE.
  Fft2d(Eigen::Index ny, Eigen::Index nx, bool measure = false);
  Fft2d(Eigen::Index ny, Eigen::Index nx, FftRigour rigour);
  ~Fft2d();
  Fft2d(const Fft2d&) = delete;
  Fft2d& operator=(const Fft2d&) = delete;
  Fft2d(Fft2d&&) noexcept;
  Fft2d& operator=(Fft2d&&) noexcept;

  [[nodiscard]] Eigen::Index rows() const;
  [[nodiscard]] Eigen::Index cols() const;

  /// Forward transform of `in` (rows() × cols()) into `out` (rows() × (cols()/2+1); resized).
  void forward(const Eigen::Ref<const RealGrid>& in, ComplexGrid& out);
  /// Backward transform of a half-spectrum into `out` (rows() × cols(); resized); unnormalised.
  void inverse(const ComplexGrid& in, RealGrid& out);

  /// Zero-copy use of the plan's own aligned buffers: write realBuffer(), executeForward(), then
  /// read/modify spectrumBuffer() (rows() × (cols()/2+1)), executeInverse() (it destroys the
  /// spectrum, as FFTW's c2r does), read realBuffer(). Maps stay valid for the object's lifetime.
  Eigen::Map<RealGrid> realBuffer();
  Eigen::Map<ComplexGrid> spectrumBuffer();
  void executeForward();
  void executeInverse();
  /// executeForward() reading `in` (rows() × cols()) instead of realBuffer(): the same plan on
  /// the caller's array (FFTW's new-array execute), so the spectrum is the one executeForward()
  /// gives for the same values, bit for bit, without the copy into realBuffer(). `in` is not
  /// modified (FFTW preserves an out-of-place r2c input); realBuffer() is left as it was unless
  /// `in` is not contiguous or its SIMD alignment differs from the buffer's, in which case `in`
  /// is copied into it first. Throws std::invalid_argument on a size mismatch.
  void executeForwardFrom(const Eigen::Ref<const RealGrid>& in);
  /// executeInverse() writing into `out` (rows() × cols()) instead of realBuffer(), which is left
  /// as it was (unless `out` is not contiguous or its alignment differs: then realBuffer() is
  /// used and copied). Destroys the spectrum, as executeInverse() does. Throws
  /// std::invalid_argument on a size mismatch.
  void executeInverseInto(Eigen::Ref<RealGrid> out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Batched 1-D forward real FFTs along the rows of a rows × cols grid (one FFTW "many" plan).
/// out(r, k) = Σ_c in(r, c) e^{−2πi kc/cols}, k = 0..cols/2. Unnormalised. Same threading rules
/// as Fft2d.
class RowFft {
 public:
  /// Plans `rows` transforms of length `cols` (both ≥ 1); `measure` as for Fft2d.
  RowFft(Eigen::Index rows, Eigen::Index cols, bool measure = false);
  RowFft(Eigen::Index rows, Eigen::Index cols, FftRigour rigour);
  ~RowFft();
  RowFft(const RowFft&) = delete;
  RowFft& operator=(const RowFft&) = delete;
  RowFft(RowFft&&) noexcept;
  RowFft& operator=(RowFft&&) noexcept;

  [[nodiscard]] Eigen::Index rows() const;
  [[nodiscard]] Eigen::Index cols() const;

  /// Transforms every row of `in` (rows() × cols()) into `out` (rows() × (cols()/2+1); resized).
  void forward(const Eigen::Ref<const RealGrid>& in, ComplexGrid& out);
  /// Zero-copy use as for Fft2d: write realBuffer(), executeForward(), read spectrumBuffer();
  /// or write spectrumBuffer(), executeInverse() (row-wise c2r, unnormalised: inverse(forward(x))
  /// = cols·x; it destroys the spectrum, as FFTW's c2r does), read realBuffer().
  Eigen::Map<RealGrid> realBuffer();
  Eigen::Map<ComplexGrid> spectrumBuffer();
  void executeForward();
  void executeInverse();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Batched in-place 1-D complex FFTs along the columns of a rows × cols complex grid (row-major,
/// its own aligned buffer): forward X(k, c) = Σ_r x(r, c) e^{−2πi kr/rows}, backward with +i.
/// Unnormalised. With RowFft it makes a 2-D transform that computes only some columns of the
/// half-spectrum (the band-pass keeps a few). Same threading rules as Fft2d.
class ColumnFft {
 public:
  /// Plans `cols` transforms of length `rows` (both ≥ 1); `measure` as for Fft2d.
  ColumnFft(Eigen::Index rows, Eigen::Index cols, bool measure = false);
  ColumnFft(Eigen::Index rows, Eigen::Index cols, FftRigour rigour);
  ~ColumnFft();
  ColumnFft(const ColumnFft&) = delete;
  ColumnFft& operator=(const ColumnFft&) = delete;
  ColumnFft(ColumnFft&&) noexcept;
  ColumnFft& operator=(ColumnFft&&) noexcept;

  [[nodiscard]] Eigen::Index rows() const;
  [[nodiscard]] Eigen::Index cols() const;
  /// The grid the transforms work on, in place.
  Eigen::Map<ComplexGrid> buffer();
  void executeForward();
  void executeBackward();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The wisdom shipped with the project (metrology/fftw_wisdom.txt, FFTW's text format), which
/// the first plan of a process imports.
[[nodiscard]] std::string_view shippedFftWisdom();
/// Adds `wisdom` (FFTW's text format) to the planner's; false if FFTW rejects it (another
/// version, a damaged text), which leaves the planner's wisdom as it was.
bool importFftWisdom(std::string_view wisdom);
/// The planner's wisdom in FFTW's text format: every plan made so far, with its rigour.
[[nodiscard]] std::string exportFftWisdom();
/// Forgets all wisdom (the shipped wisdom included: it is not imported again); plans made after
/// this are planned afresh.
void forgetFftWisdom();

/// Frequency [cycles per unit of spacing] of FFT bin k of an n-point transform with spacing d:
/// k/(n·d) for k ≤ (n−1)/2, else (k−n)/(n·d) (as numpy.fft.fftfreq). Half-spectrum columns
/// of an r2c transform are bins 0..n/2 and use k/(n·d) directly.
double fftFrequency(Eigen::Index k, Eigen::Index n, double d);

/// Relative slack at a band edge: a bin or a band limit within 1e-9 of the edge counts as on it
/// (so that a band given in round numbers keeps the bins it names; band-pass and PSD alike).
inline constexpr double kBandEdgeTolerance = 1e-9;

/// Rows per block of batched row transforms (RowFft): 8 rows of 2048 and their spectra fit in L2.
inline constexpr Eigen::Index kFftRowBlock = 8;

}  // namespace smoothsim::metrology

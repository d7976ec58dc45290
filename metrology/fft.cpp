#include "metrology/fft.hpp"

#include <fftw3.h>

#include <cassert>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "common/huge_pages.hpp"
#include "metrology/fftw_wisdom.hpp"

namespace smoothsim::metrology {
namespace {
// FFTW's planner is not thread-safe; only fftw_execute* is (FFTW manual §5.4).
std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}

bool importLocked(std::string_view wisdom) {
  if (wisdom.empty()) return false;
  const std::string text(wisdom);  // FFTW reads a NUL-terminated string
  return fftw_import_wisdom_from_string(text.c_str()) != 0;
}

// The planner, locked, with the shipped wisdom imported before the process' first plan (so that
// every plan of a listed size is the same, whichever object or thread plans it first).
std::unique_lock<std::mutex> lockPlanner() {
  std::unique_lock<std::mutex> lock(plannerMutex());
  static bool imported = false;
  if (!imported) {
    imported = true;
    importLocked(shippedFftWisdom());
  }
  return lock;
}

unsigned plannerFlags(FftRigour rigour) {
  switch (rigour) {
    case FftRigour::kMeasure:
      return FFTW_MEASURE;
    case FftRigour::kPatient:
      return FFTW_PATIENT;
    case FftRigour::kFromWisdom:
      return FFTW_WISDOM_ONLY | FFTW_PATIENT;
    case FftRigour::kEstimate:
      break;
  }
  return FFTW_ESTIMATE;
}

[[noreturn]] void throwPlanFailure(const char* what, Eigen::Index a, Eigen::Index b,
                                   FftRigour rigour) {
  throw std::runtime_error(std::string(what) + ": FFTW could not plan a " + std::to_string(a) +
                           " x " + std::to_string(b) + " transform" +
                           (rigour == FftRigour::kFromWisdom ? " (no FFTW_PATIENT wisdom holds it)"
                                                             : ""));
}

FftRigour rigourOf(bool measure) { return measure ? FftRigour::kMeasure : FftRigour::kEstimate; }
}  // namespace

std::string_view shippedFftWisdom() {
  static const std::string text = [] {
    std::string t;
    for (std::size_t i = 0; i < detail::kShippedFftWisdomLineCount; ++i) {
      t += detail::kShippedFftWisdomLines[i];
      t += '\n';
    }
    return t;
  }();
  return text;
}

bool importFftWisdom(std::string_view wisdom) {
  std::lock_guard<std::mutex> lock(plannerMutex());
  return importLocked(wisdom);
}

std::string exportFftWisdom() {
  std::lock_guard<std::mutex> lock(plannerMutex());
  char* text = fftw_export_wisdom_to_string();
  if (!text) throw std::bad_alloc();
  std::string out(text);
  std::free(text);  // NOLINT(cppcoreguidelines-no-malloc): FFTW allocates it with malloc
  return out;
}

void forgetFftWisdom() {
  std::unique_lock<std::mutex> lock = lockPlanner();  // the shipped wisdom is not imported later
  fftw_forget_wisdom();
}

struct Fft2d::Impl {
  Eigen::Index ny = 0;
  Eigen::Index nx = 0;
  double* real = nullptr;
  fftw_complex* spectrum = nullptr;
  fftw_plan forward_plan = nullptr;
  fftw_plan inverse_plan = nullptr;

  ~Impl() {
    std::lock_guard<std::mutex> lock(plannerMutex());
    if (forward_plan) fftw_destroy_plan(forward_plan);
    if (inverse_plan) fftw_destroy_plan(inverse_plan);
    common::freeWithHugePages(real);
    common::freeWithHugePages(spectrum);
  }
};

Fft2d::Fft2d(Eigen::Index ny, Eigen::Index nx, bool measure) : Fft2d(ny, nx, rigourOf(measure)) {}

Fft2d::Fft2d(Eigen::Index ny, Eigen::Index nx, FftRigour rigour)
    : impl_(std::make_unique<Impl>()) {
  if (ny < 1 || nx < 1) {
    throw std::invalid_argument("Fft2d: size must be at least 1 x 1, got " + std::to_string(ny) +
                                " x " + std::to_string(nx));
  }
  impl_->ny = ny;
  impl_->nx = nx;
  const std::size_t n_real = static_cast<std::size_t>(ny * nx);
  const std::size_t n_complex = static_cast<std::size_t>(ny * (nx / 2 + 1));
  // Large buffers on huge pages (common/huge_pages.hpp): far fewer page faults at first use.
  impl_->real = static_cast<double*>(common::allocateWithHugePages(sizeof(double) * n_real));
  impl_->spectrum =
      static_cast<fftw_complex*>(common::allocateWithHugePages(sizeof(fftw_complex) * n_complex));
  if (!impl_->real || !impl_->spectrum) throw std::bad_alloc();
  const unsigned flags = plannerFlags(rigour);
  const std::unique_lock<std::mutex> lock = lockPlanner();
  impl_->forward_plan = fftw_plan_dft_r2c_2d(static_cast<int>(ny), static_cast<int>(nx),
                                             impl_->real, impl_->spectrum, flags);
  // c2r destroys its input; we always copy into the private buffer first.
  impl_->inverse_plan = fftw_plan_dft_c2r_2d(static_cast<int>(ny), static_cast<int>(nx),
                                             impl_->spectrum, impl_->real, flags);
  if (!impl_->forward_plan || !impl_->inverse_plan) {
    throwPlanFailure("Fft2d", ny, nx, rigour);
  }
}

Fft2d::~Fft2d() = default;
Fft2d::Fft2d(Fft2d&&) noexcept = default;
Fft2d& Fft2d::operator=(Fft2d&&) noexcept = default;

Eigen::Index Fft2d::rows() const { return impl_->ny; }
Eigen::Index Fft2d::cols() const { return impl_->nx; }

void Fft2d::forward(const Eigen::Ref<const RealGrid>& in, ComplexGrid& out) {
  if (in.rows() != impl_->ny || in.cols() != impl_->nx) {
    throw std::invalid_argument("Fft2d::forward: expected " + std::to_string(impl_->ny) + " x " +
                                std::to_string(impl_->nx) + ", got " + std::to_string(in.rows()) +
                                " x " + std::to_string(in.cols()));
  }
  Eigen::Map<RealGrid>(impl_->real, impl_->ny, impl_->nx) = in;
  fftw_execute(impl_->forward_plan);
  const Eigen::Index half = impl_->nx / 2 + 1;
  out.resize(impl_->ny, half);
  static_assert(sizeof(std::complex<double>) == sizeof(fftw_complex));
  std::memcpy(static_cast<void*>(out.data()), impl_->spectrum,
              sizeof(fftw_complex) * static_cast<std::size_t>(impl_->ny * half));
}

void Fft2d::inverse(const ComplexGrid& in, RealGrid& out) {
  const Eigen::Index half = impl_->nx / 2 + 1;
  if (in.rows() != impl_->ny || in.cols() != half) {
    throw std::invalid_argument("Fft2d::inverse: expected a " + std::to_string(impl_->ny) + " x " +
                                std::to_string(half) + " half-spectrum, got " +
                                std::to_string(in.rows()) + " x " + std::to_string(in.cols()));
  }
  std::memcpy(impl_->spectrum, static_cast<const void*>(in.data()),
              sizeof(fftw_complex) * static_cast<std::size_t>(impl_->ny * half));
  fftw_execute(impl_->inverse_plan);
  out = Eigen::Map<const RealGrid>(impl_->real, impl_->ny, impl_->nx);
}

Eigen::Map<RealGrid> Fft2d::realBuffer() {
  return Eigen::Map<RealGrid>(impl_->real, impl_->ny, impl_->nx);
}
Eigen::Map<ComplexGrid> Fft2d::spectrumBuffer() {
  return Eigen::Map<ComplexGrid>(reinterpret_cast<std::complex<double>*>(impl_->spectrum),
                                 impl_->ny, impl_->nx / 2 + 1);
}
void Fft2d::executeForward() { fftw_execute(impl_->forward_plan); }
void Fft2d::executeInverse() { fftw_execute(impl_->inverse_plan); }

void Fft2d::executeForwardFrom(const Eigen::Ref<const RealGrid>& in) {
  if (in.rows() != impl_->ny || in.cols() != impl_->nx) {
    throw std::invalid_argument("Fft2d::executeForwardFrom: expected " + std::to_string(impl_->ny) +
                                " x " + std::to_string(impl_->nx) + ", got " +
                                std::to_string(in.rows()) + " x " + std::to_string(in.cols()));
  }
  // FFTW's r2c never writes its input out of place (FFTW_PRESERVE_INPUT is the r2c default), so
  // the const_cast only satisfies the C signature.
  double* data = const_cast<double*>(in.data());
  if (in.outerStride() != impl_->nx || fftw_alignment_of(data) != fftw_alignment_of(impl_->real)) {
    realBuffer() = in;
    data = impl_->real;
  }
  fftw_execute_dft_r2c(impl_->forward_plan, data, impl_->spectrum);
}

void Fft2d::executeInverseInto(Eigen::Ref<RealGrid> out) {
  if (out.rows() != impl_->ny || out.cols() != impl_->nx) {
    throw std::invalid_argument("Fft2d::executeInverseInto: expected " + std::to_string(impl_->ny) +
                                " x " + std::to_string(impl_->nx) + ", got " +
                                std::to_string(out.rows()) + " x " + std::to_string(out.cols()));
  }
  if (out.outerStride() != impl_->nx ||
      fftw_alignment_of(out.data()) != fftw_alignment_of(impl_->real)) {
    fftw_execute(impl_->inverse_plan);
    out = realBuffer();
    return;
  }
  fftw_execute_dft_c2r(impl_->inverse_plan, impl_->spectrum, out.data());
}

struct RowFft::Impl {
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  double* real = nullptr;
  fftw_complex* spectrum = nullptr;
  fftw_plan plan = nullptr;
  fftw_plan inverse_plan = nullptr;

  ~Impl() {
    std::lock_guard<std::mutex> lock(plannerMutex());
    if (plan) fftw_destroy_plan(plan);
    if (inverse_plan) fftw_destroy_plan(inverse_plan);
    fftw_free(real);
    fftw_free(spectrum);
  }
};

RowFft::RowFft(Eigen::Index rows, Eigen::Index cols, bool measure)
    : RowFft(rows, cols, rigourOf(measure)) {}

RowFft::RowFft(Eigen::Index rows, Eigen::Index cols, FftRigour rigour)
    : impl_(std::make_unique<Impl>()) {
  if (rows < 1 || cols < 1) {
    throw std::invalid_argument("RowFft: size must be at least 1 x 1, got " +
                                std::to_string(rows) + " x " + std::to_string(cols));
  }
  impl_->rows = rows;
  impl_->cols = cols;
  const Eigen::Index half = cols / 2 + 1;
  impl_->real = fftw_alloc_real(static_cast<std::size_t>(rows * cols));
  impl_->spectrum = fftw_alloc_complex(static_cast<std::size_t>(rows * half));
  if (!impl_->real || !impl_->spectrum) throw std::bad_alloc();
  const int n = static_cast<int>(cols);
  const unsigned flags = plannerFlags(rigour);
  const std::unique_lock<std::mutex> lock = lockPlanner();
  impl_->plan = fftw_plan_many_dft_r2c(1, &n, static_cast<int>(rows), impl_->real, nullptr, 1,
                                       static_cast<int>(cols), impl_->spectrum, nullptr, 1,
                                       static_cast<int>(half), flags);
  impl_->inverse_plan = fftw_plan_many_dft_c2r(1, &n, static_cast<int>(rows), impl_->spectrum,
                                               nullptr, 1, static_cast<int>(half), impl_->real,
                                               nullptr, 1, static_cast<int>(cols), flags);
  if (!impl_->plan || !impl_->inverse_plan) {
    throwPlanFailure("RowFft", rows, cols, rigour);
  }
}

RowFft::~RowFft() = default;
RowFft::RowFft(RowFft&&) noexcept = default;
RowFft& RowFft::operator=(RowFft&&) noexcept = default;

Eigen::Index RowFft::rows() const { return impl_->rows; }
Eigen::Index RowFft::cols() const { return impl_->cols; }

void RowFft::forward(const Eigen::Ref<const RealGrid>& in, ComplexGrid& out) {
  if (in.rows() != impl_->rows || in.cols() != impl_->cols) {
    throw std::invalid_argument("RowFft::forward: expected " + std::to_string(impl_->rows) +
                                " x " + std::to_string(impl_->cols) + ", got " +
                                std::to_string(in.rows()) + " x " + std::to_string(in.cols()));
  }
  realBuffer() = in;
  executeForward();
  out = spectrumBuffer();
}

Eigen::Map<RealGrid> RowFft::realBuffer() {
  return Eigen::Map<RealGrid>(impl_->real, impl_->rows, impl_->cols);
}
Eigen::Map<ComplexGrid> RowFft::spectrumBuffer() {
  return Eigen::Map<ComplexGrid>(reinterpret_cast<std::complex<double>*>(impl_->spectrum),
                                 impl_->rows, impl_->cols / 2 + 1);
}
void RowFft::executeForward() { fftw_execute(impl_->plan); }
void RowFft::executeInverse() { fftw_execute(impl_->inverse_plan); }

struct ColumnFft::Impl {
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  fftw_complex* data = nullptr;
  fftw_plan forward_plan = nullptr;
  fftw_plan backward_plan = nullptr;

  ~Impl() {
    std::lock_guard<std::mutex> lock(plannerMutex());
    if (forward_plan) fftw_destroy_plan(forward_plan);
    if (backward_plan) fftw_destroy_plan(backward_plan);
    fftw_free(data);
  }
};

ColumnFft::ColumnFft(Eigen::Index rows, Eigen::Index cols, bool measure)
    : ColumnFft(rows, cols, rigourOf(measure)) {}

ColumnFft::ColumnFft(Eigen::Index rows, Eigen::Index cols, FftRigour rigour)
    : impl_(std::make_unique<Impl>()) {
  if (rows < 1 || cols < 1) {
    throw std::invalid_argument("ColumnFft: size must be at least 1 x 1, got " +
                                std::to_string(rows) + " x " + std::to_string(cols));
  }
  impl_->rows = rows;
  impl_->cols = cols;
  impl_->data = fftw_alloc_complex(static_cast<std::size_t>(rows * cols));
  if (!impl_->data) throw std::bad_alloc();
  const int n = static_cast<int>(rows);
  const int howmany = static_cast<int>(cols);
  const unsigned flags = plannerFlags(rigour);
  const std::unique_lock<std::mutex> lock = lockPlanner();
  impl_->forward_plan = fftw_plan_many_dft(1, &n, howmany, impl_->data, nullptr, howmany, 1,
                                           impl_->data, nullptr, howmany, 1, FFTW_FORWARD, flags);
  impl_->backward_plan = fftw_plan_many_dft(1, &n, howmany, impl_->data, nullptr, howmany, 1,
                                            impl_->data, nullptr, howmany, 1, FFTW_BACKWARD, flags);
  if (!impl_->forward_plan || !impl_->backward_plan) {
    throwPlanFailure("ColumnFft", rows, cols, rigour);
  }
}

ColumnFft::~ColumnFft() = default;
ColumnFft::ColumnFft(ColumnFft&&) noexcept = default;
ColumnFft& ColumnFft::operator=(ColumnFft&&) noexcept = default;

Eigen::Index ColumnFft::rows() const { return impl_->rows; }
Eigen::Index ColumnFft::cols() const { return impl_->cols; }
Eigen::Map<ComplexGrid> ColumnFft::buffer() {
  return Eigen::Map<ComplexGrid>(reinterpret_cast<std::complex<double>*>(impl_->data),
                                 impl_->rows, impl_->cols);
}
void ColumnFft::executeForward() { fftw_execute(impl_->forward_plan); }
void ColumnFft::executeBackward() { fftw_execute(impl_->backward_plan); }

double fftFrequency(Eigen::Index k, Eigen::Index n, double d) {
  assert(n > 0 && d > 0);
  const Eigen::Index kk = (k <= (n - 1) / 2) ? k : k - n;
  return static_cast<double>(kk) / (static_cast<double>(n) * d);
}

}  // namespace smoothsim::metrology

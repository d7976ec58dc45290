#pragma once
// Internal pieces shared by the two engines (not part of the public API): the padded canvas,
// the dwell points prepared for removal, the plate filter, the exact single-dwell removal and
// the pass driver. See simulate.hpp for the model.

#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <functional>
#include <memory>
#include <new>
#include <span>
#include <vector>

#include "common/huge_pages.hpp"
#include "metrology/fft.hpp"
#include "metrology/surface.hpp"
#include "removal/pad_kernel.hpp"
#include "removal/simulate.hpp"

namespace smoothsim::removal::detail {

using metrology::Grid;

/// Smallest n' ≥ n whose only prime factors are 2, 3, 5, 7 (fast FFTW sizes).
Eigen::Index goodFftSize(Eigen::Index n);

/// An ny × nx grid of zeros whose memory is advised for huge pages before it is first written
/// (common/huge_pages.hpp): the engines' canvas and box grids are megabytes each.
Grid zeroGrid(Eigen::Index ny, Eigen::Index nx);

/// `count` zero-initialised slots of `capacity` values each in one allocation on huge pages
/// (common/huge_pages.hpp), each viewed as a grid of any shape that fits: engine B's box grids
/// keep their memory when the slice's box changes size (no new pages to fault in).
template <class Scalar>
class GridBlock {
 public:
  using Array = Eigen::Array<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  GridBlock(int count, Eigen::Index capacity) : count_(count) { reserve(capacity); }
  /// Grows every slot to at least `capacity` values (all of them zero again if it grows).
  void reserve(Eigen::Index capacity) {
    if (capacity <= capacity_) return;
    const Eigen::Index n = static_cast<Eigen::Index>(count_) * capacity;
    data_.reset(static_cast<Scalar*>(
        common::allocateWithHugePages(sizeof(Scalar) * static_cast<std::size_t>(n))));
    if (!data_) throw std::bad_alloc();
    std::fill_n(data_.get(), n, Scalar(0));
    capacity_ = capacity;
  }
  /// Slot i (its first ny·nx ≤ capacity values) as an ny × nx grid.
  Eigen::Map<Array> view(int i, Eigen::Index ny, Eigen::Index nx) {
    assert(ny * nx <= capacity_);
    return Eigen::Map<Array>(data_.get() + i * capacity_, ny, nx);
  }

 private:
  struct Free {
    void operator()(Scalar* p) const { common::freeWithHugePages(p); }
  };
  int count_;
  Eigen::Index capacity_ = 0;
  std::unique_ptr<Scalar, Free> data_;
};

/// The surface grid embedded in a zero-padded canvas large enough that every pad that can touch
/// a valid pixel lies inside it (so no FFT wrap-around reaches the part).
struct Canvas {
  Eigen::Index nx = 0, ny = 0;  ///< canvas size (FFT-friendly)
  Eigen::Index ox = 0, oy = 0;  ///< canvas pixel of surface pixel (0, 0)
  double dx = 0.0, dy = 0.0, x0 = 0.0, y0 = 0.0;  ///< surface spacing and origin [m]
  Grid valid;                   ///< 1 on valid surface pixels, 0 elsewhere
  [[nodiscard]] Eigen::Vector2d toPixel(const Eigen::Vector2d& xy) const {
    return {(xy.x() - x0) / dx + static_cast<double>(ox), (xy.y() - y0) / dy + static_cast<double>(oy)};
  }
};
Canvas makeCanvas(const metrology::Surface& surface, double reach_m);
/// heights·valid on the canvas.
Grid embed(const metrology::Surface& surface, const Canvas& canvas);
/// The surface-sized block of a canvas grid.
Grid extract(const Grid& canvas_grid, const metrology::Surface& like, const Canvas& canvas);

/// A dwell point resolved for removal.
struct PreparedDwell {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< pad centre, canvas pixel coordinates
  double dt_s = 0.0;                                    ///< dwell [s]
  double force_N = 0.0;                                 ///< head force [N]
  Eigen::Vector2d gradient_Pa_per_m = Eigen::Vector2d::Zero();  ///< tilt pressure gradient (x, y)
  int kernel = 0;                                       ///< index into Prepared::kernels
  int pass = 0;
  int line = 0;
  bool on_canvas = true;  ///< false: the pad cannot touch the part
};

struct Prepared {
  std::vector<PreparedDwell> dwells;
  std::vector<PadKernel> kernels;  ///< the pad kernels (one: feed-direction averaged)
  bool any_tilt = false;           ///< some gradient is non-zero
};
Prepared prepareDwells(const SimulationOptions& options, const toolpath::Path& path,
                       std::span<const toolpath::PathError> errors, const Canvas& canvas);

/// T(|f|)/N of the tool's plate on the canvas' half-spectrum (N = canvas size: includes the
/// 1/N of the unnormalised inverse FFT).
Grid plateTransferSpectrum(const Tool& tool, const Canvas& canvas);

/// h_u = T ⊛ h on the canvas (T of the tool's plate), plans reused.
class PlateFilter {
 public:
  PlateFilter(const Tool& tool, const Canvas& canvas, bool measure);
  /// h_u from h (both canvas-sized); adds the 2 FFTs to *fft_count.
  void unfollowed(const Grid& h, Grid& h_u, long* fft_count);

 private:
  metrology::Fft2d fft_;
  Grid transfer_;  ///< T(|f|)/N on the half-spectrum (N = canvas size: includes the 1/N)
};

/// Outcome of one dwell point's contact.
struct ContactOutcome {
  bool contact = false;             ///< the pad touched valid material with F > 0
  bool partial = false;             ///< p ≥ 0 clamp active (re-balanced)
  double nominal_pressure_Pa = 0.0; ///< F/A_c
  double contact_fraction = 0.0;    ///< A_c / pad area
  double lifted_fraction = 0.0;     ///< share of A_c (χ-weighted) where p = 0
  bool converged = true;            ///< false: the partial-contact Newton loop hit its cap
};

/// Whether the blended footprint of `d` fits in the canvas (else it cannot touch the part).
bool footprintOnCanvas(const PadKernel& k, const Eigen::Vector2d& centre_px, const Canvas& c);

/// Reused buffers of removeExact (no allocation per dwell point).
struct ExactScratch {
  struct Pixel {
    Eigen::Index iy, ix;
    double a, b, hu, rx, ry, q;  ///< weight χ, K, h_u, offset from the centre [m], pressure [Pa]
  };
  std::vector<Pixel> pixels;
};

/// Solves the pad pressure of one dwell on the surface whose unfollowed part is h_u and adds the
/// Preston removal to `removal` (and subtracts it from *surface if non-null). Exact: full
/// footprint, p ≥ 0 with force balance (at most max_iterations Newton steps). Uses the canvas'
/// valid map.
ContactOutcome removeExact(const PadKernel& k, const PreparedDwell& d, const Grid& h_u,
                           const Canvas& canvas, double k_w, double k_p, int max_iterations,
                           Grid& removal, Grid* surface, ExactScratch& scratch);

/// State the pass driver hands to an engine.
struct EngineState {
  const SimulationOptions* options = nullptr;
  Canvas canvas;
  Prepared prepared;
  Grid h;        ///< current surface on the canvas (valid pixels only)
  Grid removal;  ///< cumulative removal on the canvas
  PressureStats pressure;
  double pressure_time_weight = 0.0;  ///< Σ dt over contacts (for the means)
  double on_part_time_weight = 0.0;   ///< Σ dt over contacts without overhang
  SimulationSummary summary;
  void record(const PreparedDwell& d, const ContactOutcome& outcome);
};

/// Runs the passes: prepares the state, hands each pass' dwell points (in path order) to
/// `process_pass`, records the pass, snapshots, calls the callback, fills the result.
SimulationResult runPasses(
    const SimulationOptions& options, const metrology::Surface& initial_surface,
    const toolpath::Path& path, std::span<const toolpath::PathError> errors,
    const PassCallback& callback, EngineType type,
    const std::function<void(EngineState&, std::span<const PreparedDwell>)>& process_pass);

}  // namespace smoothsim::removal::detail

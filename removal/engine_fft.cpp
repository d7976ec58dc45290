#include "removal/engine_fft.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "common/huge_pages.hpp"
#include "removal/box_plan.hpp"
#include "removal/engine_common.hpp"

namespace smoothsim::removal {
namespace {

using detail::BoxPlan;
using detail::Grid;
using detail::wrapKernel;
using metrology::ComplexGrid;

/// The image with a border of one zero pixel on every side (reads one pixel beyond the image
/// then need no bounds check and add exactly 0).
Grid zeroBordered(const Grid& image) {
  Grid g = Grid::Zero(image.rows() + 2, image.cols() + 2);
  g.block(1, 1, image.rows(), image.cols()) = image;
  return g;
}

/// A rectangle of canvas pixels: rows y0 .. y0+ny−1, columns x0 .. x0+nx−1.
struct Rect {
  Eigen::Index y0 = 0, x0 = 0, ny = 0, nx = 0;
};

/// The whole state of engine B for one run (built on the first pass, when the canvas exists).
class FftEngine {
 public:
  FftEngine(const SimulationOptions& options, detail::EngineState& st)
      : options_(options),
        kernel_(st.prepared.kernels.front()),
        fft_(st.canvas.ny, st.canvas.nx, options.engine.fft_measure),
        transfer_(detail::plateTransferSpectrum(options.tool, st.canvas)),
        h_u_(fft_.realBuffer()),
        tilt_(st.prepared.any_tilt),
        weight_bordered_(zeroBordered(kernel_.weight)),
        speed_bordered_(zeroBordered(kernel_.speed_weight)),
        box_grids_(kBoxGrids, 0),
        acc_block_(1, 0) {
    const detail::Canvas& c = st.canvas;
    const PadKernel& k = kernel_;
    const double inv_n = 1.0 / static_cast<double>(c.nx * c.ny);
    const double dA = c.dx * c.dy;
    // Correlations of the valid map with χ, ρ_x χ, ρ_y χ on the canvas, in the plan's buffers.
    fft_.executeForwardFrom(c.valid);
    ComplexGrid valid_hat;
    common::resizeWithHugePages(valid_hat, c.ny, c.nx / 2 + 1);
    valid_hat = fft_.spectrumBuffer();
    auto correlate = [&](const Grid& image, Grid& out) {
      wrapKernel(image, k.half_x, k.half_y, fft_.realBuffer());
      fft_.executeForward();
      fft_.spectrumBuffer() = valid_hat * fft_.spectrumBuffer().conjugate() * (inv_n * dA);
      common::resizeWithHugePages(out, c.ny, c.nx);
      fft_.executeInverseInto(out);
    };
    st.summary.fft_executions += 1;
    correlate(k.weight, area_);
    st.summary.fft_executions += 2;
    if (tilt_) {
      correlate(k.weight_x, moment_x_);
      correlate(k.weight_y, moment_y_);
      st.summary.fft_executions += 4;
    }
    const Eigen::Index ty = (c.ny + kTile - 1) / kTile, tx = (c.nx + kTile - 1) / kTile;
    tile_min_.setConstant(ty, tx, std::numeric_limits<double>::infinity());
    coarse_min_.setConstant((ty + kCoarse - 1) / kCoarse, (tx + kCoarse - 1) / kCoarse,
                            std::numeric_limits<double>::infinity());
  }

  void runPass(detail::EngineState& st, std::span<const detail::PreparedDwell> dwells) {
    const int lines_per_slice = options_.engine.lines_per_slice;
    const auto max_points = static_cast<std::size_t>(options_.engine.max_points_per_slice);
    for (std::size_t begin = 0; begin < dwells.size();) {
      std::size_t end = begin;
      int lines = 0;
      int last_line = std::numeric_limits<int>::min();
      while (end < dwells.size()) {
        if (dwells[end].line != last_line) {
          if (lines == lines_per_slice) break;
          ++lines;
          last_line = dwells[end].line;
        }
        if (max_points > 0 && end - begin == max_points) break;
        ++end;
      }
      runSlice(st, dwells.subspan(begin, end - begin));
      begin = end;
    }
  }

 private:
  static constexpr Eigen::Index kTile = 8;    ///< fine tile side [px]
  static constexpr Eigen::Index kCoarse = 4;  ///< fine tiles per coarse tile side

  /// The plan of an ny × nx box (made on first use; one per distinct slice extent). A path
  /// whose slices keep changing extent would pile up plans: beyond kMaxPlans they are dropped
  /// and rebuilt on demand (a raster needs 2–6).
  BoxPlan& plan(Eigen::Index ny, Eigen::Index nx) {
    static constexpr std::size_t kMaxPlans = 8;
    if (plans_.size() >= kMaxPlans && plans_.find({ny, nx}) == plans_.end()) plans_.clear();
    auto& slot = plans_[{ny, nx}];
    if (!slot) {
      slot = std::make_unique<BoxPlan>(kernel_, ny, nx, options_.engine.fft_measure, tilt_,
                                       kernel_.dx_m * kernel_.dy_m);
    }
    return *slot;
  }

  /// Minimum of h_u over the valid pixels of each kTile × kTile tile meeting `r` (+∞ if none),
  /// and of each kCoarse × kCoarse group of those tiles.
  void tileMinima(const detail::Canvas& c, const Rect& r) {
    const Eigen::Index ty0 = r.y0 / kTile, ty1 = (r.y0 + r.ny - 1) / kTile;
    const Eigen::Index tx0 = r.x0 / kTile, tx1 = (r.x0 + r.nx - 1) / kTile;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    tile_min_.block(ty0, tx0, ty1 - ty0 + 1, tx1 - tx0 + 1) = kInf;
    const Eigen::Index x_end = std::min(c.nx, (tx1 + 1) * kTile);
    for (Eigen::Index iy = ty0 * kTile; iy < std::min(c.ny, (ty1 + 1) * kTile); ++iy) {
      const double* valid = &c.valid(iy, 0);
      const double* h = &h_u_(iy, 0);
      double* row_min = &tile_min_(iy / kTile, 0);
      for (Eigen::Index tx = tx0; tx <= tx1; ++tx) {
        // Branch-free: an invalid pixel offers +∞ (as if skipped).
        double m = row_min[tx];
        for (Eigen::Index ix = tx * kTile; ix < std::min(x_end, (tx + 1) * kTile); ++ix) {
          m = std::min(m, valid[ix] != 0.0 ? h[ix] : kInf);
        }
        row_min[tx] = m;
      }
    }
    const Eigen::Index cy0 = ty0 / kCoarse, cy1 = ty1 / kCoarse;
    const Eigen::Index cx0 = tx0 / kCoarse, cx1 = tx1 / kCoarse;
    coarse_min_.block(cy0, cx0, cy1 - cy0 + 1, cx1 - cx0 + 1) = kInf;
    for (Eigen::Index ty = ty0; ty <= ty1; ++ty) {
      for (Eigen::Index tx = tx0; tx <= tx1; ++tx) {
        double& m = coarse_min_(ty / kCoarse, tx / kCoarse);
        m = std::min(m, tile_min_(ty, tx));
      }
    }
  }

  /// One valid pixel of a scanned tile of the footprint.
  struct TailPixel {
    double q;             ///< full-contact pressure q [Pa]
    std::int32_t iy, ix;  ///< canvas pixel
  };
  /// boxBound's terms of one tile column (x) or row (y): the pixel span, the squared distance
  /// of its nearest pixel from the pad centre [m²] and its smallest tilt lever [Pa].
  struct TileSpan {
    Eigen::Index lo, hi;
    double near2, lever;
  };
  /// A tile of the footprint (its pixels enter the tail once tau exceeds the bound).
  struct TileBox {
    double bound;  ///< lower bound of q over the tile's pad pixels [Pa]; +∞ once scanned
    Eigen::Index x0, x1, y0, y1;  ///< pixel box (inclusive), clipped to the kernel box
  };

  /// The per-point pressure field q(r) = base + k_w·h_u(r) + g·r (r from the pad centre), the
  /// kernel blend of the point and its full-contact normalisation.
  struct PointField {
    Eigen::Index ix0 = 0, iy0 = 0;
    double w[2][2] = {{0, 0}, {0, 0}};
    Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    double base = 0.0;   ///< p0 − k_w⟨h_u⟩ − g·r̄ [Pa]
    double sum_a = 0.0;  ///< Σ χ over valid pixels (A_c/dA)
  };

  /// Lower bound of q over the pad pixels of the pixel box [x0, x1] × [y0, y1] (h_u ≥ hmin
  /// there): base + k_w·hmin + the smallest tilt lever at the box corners; +∞ if the box has no
  /// valid pixel (hmin = +∞) or none within the pad's reach.
  static double boxBound(const PointField& f, const detail::Canvas& c, double reach, double k_w,
                         double hmin, Eigen::Index x0, Eigen::Index x1, Eigen::Index y0,
                         Eigen::Index y1) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if (!std::isfinite(hmin)) return kInf;
    const double rx0 = (static_cast<double>(x0) - f.centre_px.x()) * c.dx;
    const double rx1 = (static_cast<double>(x1) - f.centre_px.x()) * c.dx;
    const double ry0 = (static_cast<double>(y0) - f.centre_px.y()) * c.dy;
    const double ry1 = (static_cast<double>(y1) - f.centre_px.y()) * c.dy;
    const double near_x = rx0 > 0 ? rx0 : (rx1 < 0 ? rx1 : 0.0);
    const double near_y = ry0 > 0 ? ry0 : (ry1 < 0 ? ry1 : 0.0);
    if (near_x * near_x + near_y * near_y > reach * reach) return kInf;
    return f.base + k_w * hmin + std::min(f.g.x() * rx0, f.g.x() * rx1) +
           std::min(f.g.y() * ry0, f.g.y() * ry1);
  }

  /// The point's bilinear blend of a kernel image (χ or K, with a zero border: zeroBordered) at
  /// canvas pixel (iy, ix): Σ w[cy][cx]·image(iy − iy0 − cy, ix − ix0 − cx) in the order cy, cx
  /// (a tap beyond the image reads the border and adds exactly 0).
  static double blend(const PointField& f,
                      const Grid& bordered,
                      const PadKernel& k,
                      Eigen::Index iy,
                      Eigen::Index ix) {
    const Eigen::Index ky = iy - f.iy0 + k.half_y + 1, kx = ix - f.ix0 + k.half_x + 1;
    double v = 0.0;
    v += f.w[0][0] * bordered(ky, kx);
    v += f.w[0][1] * bordered(ky, kx - 1);
    v += f.w[1][0] * bordered(ky - 1, kx);
    v += f.w[1][1] * bordered(ky - 1, kx - 1);
    return v;
  }

  /// Offset c ≤ 0 with Σ χ·max(0, q + c) = F/dA (0 in full contact), solved on the tail of the
  /// footprint only: G(c) = c·Σχ + Σ_{q<−c} χ·(−q − c) is convex, piecewise linear and
  /// increasing with G(0) ≥ 0, so Newton from c = 0 decreases monotonically onto the root (as in
  /// detail::removeExact). A lower bound of q per tile (tile minimum of h_u, tilt lever at the
  /// tile corners) decides full contact without touching the pixels; otherwise tiles are
  /// scanned lazily so that the tail holds every pad pixel with q < tau, tau ≥ −c; the Newton
  /// sums run over the tail's pixels with q < tau only (the others cannot lift while −c < tau),
  /// in scan order, so they add the same terms in the same order as over the whole tail. Adds
  /// −k_p·dt·(q + c)·K on the lifted pixels to correction_ (box coordinates) and returns c;
  /// *partial is set when some pixel lifts; *converged is cleared when the Newton loop stops at
  /// EngineOptions::max_contact_iterations.
  double contactOffset(const PointField& f, const detail::PreparedDwell& d,
                       const detail::Canvas& c, const Rect& box, double k_w, double target,
                       bool* partial, double* lifted_a, bool* converged) {
    const PadKernel& k = kernel_;
    const Eigen::Index bx0 = f.ix0 - k.half_x, bx1 = f.ix0 + 1 + k.half_x;
    const Eigen::Index by0 = f.iy0 - k.half_y, by1 = f.iy0 + 1 + k.half_y;
    const double reach = k.reach_m + 0.5 * (c.dx + c.dy);
    // Coarse pass (kCoarse·kTile pixels a side): most full-contact points stop here.
    bool maybe_partial = false;
    const Eigen::Index coarse = kTile * kCoarse;
    for (Eigen::Index ty = by0 / coarse; ty <= by1 / coarse && !maybe_partial; ++ty) {
      const Eigen::Index y0 = std::max(by0, ty * coarse), y1 = std::min(by1, ty * coarse + coarse - 1);
      for (Eigen::Index tx = bx0 / coarse; tx <= bx1 / coarse; ++tx) {
        const Eigen::Index x0 = std::max(bx0, tx * coarse);
        const Eigen::Index x1 = std::min(bx1, tx * coarse + coarse - 1);
        if (boxBound(f, c, reach, k_w, coarse_min_(ty, tx), x0, x1, y0, y1) < 0.0) {
          maybe_partial = true;
          break;
        }
      }
    }
    *partial = false;
    if (!maybe_partial) return 0.0;
    // The fine tiles' bounds: boxBound with its column and row terms computed once each.
    boxes_.clear();
    auto spans = [](std::vector<TileSpan>& out, Eigen::Index b0, Eigen::Index b1, double centre,
                    double spacing, double g) {
      out.clear();
      for (Eigen::Index t = b0 / kTile; t <= b1 / kTile; ++t) {
        const Eigen::Index lo = std::max(b0, t * kTile), hi = std::min(b1, t * kTile + kTile - 1);
        const double r0 = (static_cast<double>(lo) - centre) * spacing;
        const double r1 = (static_cast<double>(hi) - centre) * spacing;
        const double near = r0 > 0 ? r0 : (r1 < 0 ? r1 : 0.0);
        out.push_back({lo, hi, near * near, std::min(g * r0, g * r1)});
      }
    };
    spans(columns_, bx0, bx1, f.centre_px.x(), c.dx, f.g.x());
    spans(rows_, by0, by1, f.centre_px.y(), c.dy, f.g.y());
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < rows_.size(); ++j) {
      const TileSpan& row = rows_[j];
      const Eigen::Index ty = by0 / kTile + static_cast<Eigen::Index>(j);
      for (std::size_t i = 0; i < columns_.size(); ++i) {
        const TileSpan& col = columns_[i];
        const double hmin = tile_min_(ty, bx0 / kTile + static_cast<Eigen::Index>(i));
        if (!std::isfinite(hmin) || col.near2 + row.near2 > reach * reach) continue;
        const double bound = f.base + k_w * hmin + col.lever + row.lever;
        boxes_.push_back({bound, col.lo, col.hi, row.lo, row.hi});
        lowest = std::min(lowest, bound);
      }
    }
    if (!(lowest < 0.0)) return 0.0;  // q ≥ 0 on the whole pad: full contact
    tail_.clear();
    std::size_t unscanned = boxes_.size();
    double tau = 0.0;
    // Scans the tiles whose bound is below new_tau into the tail and selects, in tail order,
    // the pixels that can lift (q < tau; all once every tile is scanned) with χ > 0 as the
    // candidates of the Newton sums.
    auto extend = [&](double new_tau) {
      tau = new_tau;
      for (const TileBox& t : boxes_) unscanned -= t.bound < tau ? 1 : 0;
      const double limit = unscanned > 0 ? tau : std::numeric_limits<double>::infinity();
      cand_q_.clear();
      cand_a_.clear();
      cand_px_.clear();
      auto select = [&](double q, Eigen::Index iy, Eigen::Index ix) {
        if (!(q < limit)) return;
        const double a = blend(f, weight_bordered_, k, iy, ix);
        if (a <= 0.0) return;
        cand_q_.push_back(q);
        cand_a_.push_back(a);
        cand_px_.push_back({static_cast<std::int32_t>(iy), static_cast<std::int32_t>(ix)});
      };
      for (const TailPixel& px : tail_) select(px.q, px.iy, px.ix);
      const bool keep = unscanned > 0;  // a later extend re-selects from the tail
      for (TileBox& t : boxes_) {
        if (!(t.bound < tau)) continue;
        t.bound = std::numeric_limits<double>::infinity();
        for (Eigen::Index iy = t.y0; iy <= t.y1; ++iy) {
          const double ry = (static_cast<double>(iy) - f.centre_px.y()) * c.dy;
          for (Eigen::Index ix = t.x0; ix <= t.x1; ++ix) {
            if (c.valid(iy, ix) == 0.0) continue;
            const double rx = (static_cast<double>(ix) - f.centre_px.x()) * c.dx;
            const double q = f.base + k_w * h_u_(iy, ix) + f.g.x() * rx + f.g.y() * ry;
            select(q, iy, ix);
            if (keep) {
              tail_.push_back({q, static_cast<std::int32_t>(iy), static_cast<std::int32_t>(ix)});
            }
          }
        }
      }
    };
    extend(0.0);
    double offset = 0.0;
    *converged = false;
    for (int iteration = 0; iteration < options_.engine.max_contact_iterations; ++iteration) {
      double g_value = offset * f.sum_a, slope = f.sum_a;
      const std::size_t n = cand_q_.size();
      const double* q = cand_q_.data();
      const double* a = cand_a_.data();
      for (std::size_t i = 0; i < n; ++i) {
        // Branch-free: a pixel in contact subtracts exactly +0 (t ≥ 0, a ≥ 0).
        const double t = q[i] + offset;
        const double lifts = t < 0.0 ? 1.0 : 0.0;
        g_value -= a[i] * t * lifts;
        slope -= a[i] * lifts;
      }
      if (g_value <= 1e-14 * target || slope <= 0.0) {
        *converged = true;
        break;
      }
      const double next = offset - g_value / slope;
      if (-next >= tau && unscanned > 0) {
        extend(1.5 * std::max(-next, tau));  // complete the tail first, then take the step
        continue;
      }
      offset = next;
    }
    const double scale = options_.process.preston_m2_per_N * d.dt_s;
    for (std::size_t i = 0; i < cand_q_.size(); ++i) {
      const double t = cand_q_[i] + offset;
      if (t <= 0.0) {
        const auto [iy, ix] = cand_px_[i];
        correction_(iy - box.y0, ix - box.x0) -= scale * t * blend(f, speed_bordered_, k, iy, ix);
        correction_rows_.first = std::min<Eigen::Index>(correction_rows_.first, iy - box.y0);
        correction_rows_.second = std::max<Eigen::Index>(correction_rows_.second, iy - box.y0);
        *lifted_a += cand_a_[i];
        *partial = *partial || t < 0.0;
      }
    }
    return offset;
  }

  /// The slice's footprint region (every pixel a pad of the slice can touch) and the FFT box
  /// around it.
  std::pair<Rect, Rect> sliceRegion(const detail::Canvas& c,
                                    std::span<const detail::PreparedDwell> dwells) const {
    Eigen::Index y_lo = c.ny, y_hi = -1, x_lo = c.nx, x_hi = -1;
    for (const detail::PreparedDwell& d : dwells) {
      if (!d.on_canvas || d.force_N <= 0.0 || d.dt_s <= 0.0) continue;
      const auto ix0 = static_cast<Eigen::Index>(std::floor(d.centre_px.x()));
      const auto iy0 = static_cast<Eigen::Index>(std::floor(d.centre_px.y()));
      x_lo = std::min(x_lo, ix0);
      x_hi = std::max(x_hi, ix0 + 1);
      y_lo = std::min(y_lo, iy0);
      y_hi = std::max(y_hi, iy0 + 1);
    }
    Rect region, box;
    if (y_hi < 0) return {region, box};
    region.y0 = y_lo - kernel_.half_y;
    region.x0 = x_lo - kernel_.half_x;
    region.ny = y_hi - y_lo + 1 + 2 * kernel_.half_y;
    region.nx = x_hi - x_lo + 1 + 2 * kernel_.half_x;
    auto side = [](Eigen::Index need, Eigen::Index canvas) {
      const Eigen::Index n = detail::goodFftSize(need);
      return n < canvas ? n : canvas;
    };
    box.ny = side(region.ny, c.ny);
    box.nx = side(region.nx, c.nx);
    box.y0 = std::clamp(region.y0 - (box.ny - region.ny) / 2, Eigen::Index{0}, c.ny - box.ny);
    box.x0 = std::clamp(region.x0 - (box.nx - region.nx) / 2, Eigen::Index{0}, c.nx - box.nx);
    return {region, box};
  }

  void runSlice(detail::EngineState& st, std::span<const detail::PreparedDwell> dwells) {
    const detail::Canvas& c = st.canvas;
    const double k_w = options_.tool.winklerStiffness();
    const double k_p = options_.process.preston_m2_per_N;
    const double dA = c.dx * c.dy;
    ++st.summary.slices;
    const auto [region, box] = sliceRegion(c, dwells);
    if (region.ny == 0) {
      for (const detail::PreparedDwell& d : dwells) st.record(d, {});
      return;
    }
    // Region and box offsets relative to the box.
    const Eigen::Index ry = region.y0 - box.y0, rx = region.x0 - box.x0;
    BoxPlan& bp = plan(box.ny, box.nx);
    metrology::Fft2d& fft = bp.fft;
    // The box grids as views of their slots (zero between slices; re-seated Maps, Eigen's
    // placement-new idiom).
    Eigen::Map<Grid>* grids[kBoxGrids] = {&d_w_,        &d_t_,  &d_gx_,       &d_gy_,
                                          &correction_, &conv_, &mean_field_, &mean_input_};
    box_grids_.reserve(box.ny * box.nx);
    acc_block_.reserve(box.ny * (box.nx / 2 + 1));
    for (int i = 0; i < kBoxGrids; ++i) {
      new (grids[i]) Eigen::Map<Grid>(box_grids_.view(i, box.ny, box.nx));
    }
    splat_rows_.assign(static_cast<std::size_t>(box.ny), 0);
    correction_rows_ = {box.ny, -1};

    // The held surface: h_u = T ⊛ h on the canvas; M = Σ valid·h_u·χ(· − g)·dA on the box
    // (input restricted to the region, so the wrap cannot alias).
    fft_.executeForwardFrom(st.h);
    fft_.spectrumBuffer() *= transfer_;
    fft_.executeInverse();
    zeroOutside(mean_input_, ry, rx, region.ny, region.nx);
    mean_input_.block(ry, rx, region.ny, region.nx) =
        h_u_.block(region.y0, region.x0, region.ny, region.nx) *
        c.valid.block(region.y0, region.x0, region.ny, region.nx);
    fft.executeForwardFrom(mean_input_);
    fft.spectrumBuffer() *= bp.chi_conj;
    fft.executeInverseInto(mean_field_);
    st.summary.fft_executions += 4;
    tileMinima(c, region);

    for (const detail::PreparedDwell& d : dwells) {
      if (!d.on_canvas || d.force_N <= 0.0 || d.dt_s <= 0.0) {
        st.record(d, {});
        continue;
      }
      PointField f;
      f.ix0 = static_cast<Eigen::Index>(std::floor(d.centre_px.x()));
      f.iy0 = static_cast<Eigen::Index>(std::floor(d.centre_px.y()));
      f.centre_px = d.centre_px;
      const double fx = d.centre_px.x() - static_cast<double>(f.ix0);
      const double fy = d.centre_px.y() - static_cast<double>(f.iy0);
      f.w[0][0] = (1 - fx) * (1 - fy);
      f.w[0][1] = fx * (1 - fy);
      f.w[1][0] = (1 - fx) * fy;
      f.w[1][1] = fx * fy;
      double a_c = 0.0, sum_h = 0.0, mx = 0.0, my = 0.0;
      for (int cy = 0; cy < 2; ++cy) {
        for (int cx = 0; cx < 2; ++cx) {
          const Eigen::Index gx = f.ix0 + cx, gy = f.iy0 + cy;
          const double area = area_(gy, gx);
          a_c += f.w[cy][cx] * area;
          sum_h += f.w[cy][cx] * mean_field_(gy - box.y0, gx - box.x0);
          if (tilt_) {
            mx += f.w[cy][cx] * (moment_x_(gy, gx) +
                                 (static_cast<double>(gx) - d.centre_px.x()) * c.dx * area);
            my += f.w[cy][cx] * (moment_y_(gy, gx) +
                                 (static_cast<double>(gy) - d.centre_px.y()) * c.dy * area);
          }
        }
      }
      if (a_c <= 1e-9 * kernel_.area_m2) {
        st.record(d, {});
        continue;
      }
      const double p0 = d.force_N / a_c;
      const Eigen::Vector2d centroid(mx / a_c, my / a_c);
      f.g = d.gradient_Pa_per_m;
      f.base = p0 - k_w * sum_h / a_c - f.g.dot(centroid);
      f.sum_a = a_c / dA;
      bool partial = false, converged = true;
      double lifted_a = 0.0;
      const double offset = contactOffset(f, d, c, box, k_w, d.force_N / dA, &partial, &lifted_a,
                                          &converged);
      if (partial) ++st.summary.exact_points;
      const double base = f.base + offset;
      for (int cy = 0; cy < 2; ++cy) {
        for (int cx = 0; cx < 2; ++cx) {
          const Eigen::Index gx = f.ix0 + cx, gy = f.iy0 + cy;
          const double lever = f.g.x() * (static_cast<double>(gx) - d.centre_px.x()) * c.dx +
                               f.g.y() * (static_cast<double>(gy) - d.centre_px.y()) * c.dy;
          const double wt = f.w[cy][cx] * d.dt_s;
          const Eigen::Index by = gy - box.y0, bx = gx - box.x0;
          splat_rows_[static_cast<std::size_t>(by)] = 1;
          d_w_(by, bx) += wt * (base + lever);
          d_t_(by, bx) += wt;
          if (tilt_) {
            d_gx_(by, bx) += wt * f.g.x();
            d_gy_(by, bx) += wt * f.g.y();
          }
        }
      }
      st.record(d, {true, partial, p0, a_c / kernel_.area_m2, lifted_a / f.sum_a, converged});
    }

    // R = k_p·valid·[D_w ⊛ K + D_gx ⊛ ρ_xK + D_gy ⊛ ρ_yK + k_w·h_u·(D_t ⊛ K)] + the lifted-pixel
    // corrections, on the region.
    // (The spectra are summed in the order D_w, D_gx, D_gy; the last sum is formed in place.)
    fft.executeForwardFrom(d_w_);
    if (tilt_) {
      Eigen::Map<ComplexGrid> acc = acc_block_.view(0, box.ny, box.nx / 2 + 1);
      acc = fft.spectrumBuffer() * bp.k_hat;
      fft.executeForwardFrom(d_gx_);
      acc += fft.spectrumBuffer() * bp.kx_hat;
      fft.executeForwardFrom(d_gy_);
      fft.spectrumBuffer() = acc + fft.spectrumBuffer() * bp.ky_hat;
      st.summary.fft_executions += 2;
    } else {
      fft.spectrumBuffer() *= bp.k_hat;
    }
    fft.executeInverseInto(conv_);
    fft.executeForwardFrom(d_t_);
    fft.spectrumBuffer() *= bp.k_hat;
    Eigen::Map<Grid>& dt_k = mean_input_;  // (free again)
    fft.executeInverseInto(dt_k);
    st.summary.fft_executions += 4;
    for (Eigen::Index iy = 0; iy < region.ny; ++iy) {
      const Eigen::Index cy = region.y0 + iy, by = ry + iy;
      for (Eigen::Index ix = 0; ix < region.nx; ++ix) {
        const Eigen::Index cx = region.x0 + ix, bx = rx + ix;
        const double dz =
            k_p * c.valid(cy, cx) * (conv_(by, bx) + k_w * h_u_(cy, cx) * dt_k(by, bx)) +
            correction_(by, bx);
        st.h(cy, cx) -= dz;
        st.removal(cy, cx) += dz;
      }
    }
    // Back to zero for the next slice: only the rows this one wrote.
    for (Eigen::Index by = 0; by < box.ny; ++by) {
      if (!splat_rows_[static_cast<std::size_t>(by)]) continue;
      for (Eigen::Map<Grid>* g : {&d_w_, &d_t_, &d_gx_, &d_gy_}) g->row(by).setZero();
    }
    if (correction_rows_.second >= correction_rows_.first) {
      correction_.middleRows(correction_rows_.first,
                             correction_rows_.second - correction_rows_.first + 1)
          .setZero();
    }
  }

  /// Sets g to zero outside its ny × nx block at (y0, x0) (which the caller then overwrites).
  static void zeroOutside(Eigen::Map<Grid>& g, Eigen::Index y0, Eigen::Index x0, Eigen::Index ny,
                          Eigen::Index nx) {
    g.topRows(y0).setZero();
    g.bottomRows(g.rows() - y0 - ny).setZero();
    g.block(y0, 0, ny, x0).setZero();
    g.block(y0, x0 + nx, ny, g.cols() - x0 - nx).setZero();
  }

  const SimulationOptions& options_;
  const PadKernel& kernel_;  ///< the one pad kernel (feed-direction averaged)
  metrology::Fft2d fft_;     ///< canvas-sized plan for the plate filter
  Grid transfer_;            ///< T/N on the canvas half-spectrum
  Eigen::Map<Grid> h_u_;     ///< T ⊛ h of the held surface: fft_'s real buffer (canvas)
  bool tilt_;
  std::map<std::pair<Eigen::Index, Eigen::Index>, std::unique_ptr<BoxPlan>> plans_;
  Grid area_;                 ///< A(g) = Σ valid·χ(· − g)·dA (canvas)
  Grid moment_x_, moment_y_;  ///< Σ valid·ρ·χ(· − g)·dA (canvas)
  Grid tile_min_, coarse_min_;  ///< h_u minima per fine / coarse tile
  Grid weight_bordered_, speed_bordered_;  ///< χ and K with a zero border (blend)
  static constexpr int kBoxGrids = 8;
  detail::GridBlock<double> box_grids_;  ///< the slots of the box grids below (grow only)
  detail::GridBlock<std::complex<double>> acc_block_;  ///< the summed removal spectrum
  // On the slice's box: the splatted distributions, the lifted-pixel corrections, D_w ⊛ K +
  // D_gx ⊛ ρ_xK + D_gy ⊛ ρ_yK, the pad means M and their input valid·h_u (then D_t ⊛ K).
  Eigen::Map<Grid> d_w_{nullptr, 0, 0}, d_t_{nullptr, 0, 0}, d_gx_{nullptr, 0, 0};
  Eigen::Map<Grid> d_gy_{nullptr, 0, 0}, correction_{nullptr, 0, 0}, conv_{nullptr, 0, 0};
  Eigen::Map<Grid> mean_field_{nullptr, 0, 0}, mean_input_{nullptr, 0, 0};
  std::vector<char> splat_rows_;  ///< box rows the slice's splats wrote (to zero after it)
  std::pair<Eigen::Index, Eigen::Index> correction_rows_{0, -1};  ///< first, last row it wrote
  std::vector<TileBox> boxes_;
  std::vector<TileSpan> columns_, rows_;
  std::vector<TailPixel> tail_;          ///< the scanned pixels of the current point, in scan order
  std::vector<double> cand_q_, cand_a_;  ///< q and χ of the tail pixels that can lift
  std::vector<std::pair<std::int32_t, std::int32_t>> cand_px_;  ///< their canvas (iy, ix)
};

}  // namespace

SimulationResult simulateFft(const SimulationOptions& options,
                             const metrology::Surface& initial_surface,
                             const toolpath::Path& path,
                             std::span<const toolpath::PathError> errors,
                             const PassCallback& callback) {
  std::unique_ptr<FftEngine> engine;
  auto process_pass = [&](detail::EngineState& st, std::span<const detail::PreparedDwell> dwells) {
    if (!engine) engine = std::make_unique<FftEngine>(options, st);
    engine->runPass(st, dwells);
  };
  return detail::runPasses(options, initial_surface, path, errors, callback, EngineType::kFft,
                           process_pass);
}

}  // namespace smoothsim::removal

#include "removal/engine_fft.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "removal/engine_common.hpp"

namespace smoothsim::removal {
namespace {

using detail::Grid;
using metrology::ComplexGrid;

/// Places a kernel image into a canvas-sized grid with its centre at (0, 0), wrapped.
Grid wrapKernel(const Grid& image, Eigen::Index half_x, Eigen::Index half_y,
                const detail::Canvas& c) {
  Grid g = Grid::Zero(c.ny, c.nx);
  for (Eigen::Index iy = 0; iy < image.rows(); ++iy) {
    const Eigen::Index y = ((iy - half_y) % c.ny + c.ny) % c.ny;
    for (Eigen::Index ix = 0; ix < image.cols(); ++ix) {
      const Eigen::Index x = ((ix - half_x) % c.nx + c.nx) % c.nx;
      g(y, x) += image(iy, ix);
    }
  }
  return g;
}

/// The whole state of engine B for one run (built on the first pass, when the canvas exists).
class FftEngine {
 public:
  FftEngine(const SimulationOptions& options, detail::EngineState& st)
      : options_(options),
        fft_(st.canvas.ny, st.canvas.nx, options.engine.fft_measure),
        plate_(options.tool, st.canvas, options.engine.fft_measure),
        inv_n_(1.0 / static_cast<double>(st.canvas.nx * st.canvas.ny)) {
    const detail::Canvas& c = st.canvas;
    const bool tilt = st.prepared.any_tilt;
    for (const PadKernel& k : st.prepared.kernels) {
      KernelSpectra s;
      s.k = spectrum(wrapKernel(k.speed_weight, k.half_x, k.half_y, c), st) * inv_n_;
      if (tilt) {
        s.kx = spectrum(wrapKernel(k.speed_weight_x, k.half_x, k.half_y, c), st) * inv_n_;
        s.ky = spectrum(wrapKernel(k.speed_weight_y, k.half_x, k.half_y, c), st) * inv_n_;
      }
      spectra_.push_back(std::move(s));
    }
    // χ is the same for every feed direction (it does not depend on the velocity).
    const PadKernel& k0 = st.prepared.kernels.front();
    const double dA = c.dx * c.dy;
    chi_conj_ = spectrum(wrapKernel(k0.weight, k0.half_x, k0.half_y, c), st).conjugate() *
                (inv_n_ * dA);
    const ComplexGrid valid_hat = spectrum(c.valid, st);
    area_ = inverse(valid_hat * chi_conj_, st);
    if (tilt) {
      const ComplexGrid wx = spectrum(wrapKernel(k0.weight_x, k0.half_x, k0.half_y, c), st);
      const ComplexGrid wy = spectrum(wrapKernel(k0.weight_y, k0.half_x, k0.half_y, c), st);
      moment_x_ = inverse(valid_hat * wx.conjugate() * (inv_n_ * dA), st);
      moment_y_ = inverse(valid_hat * wy.conjugate() * (inv_n_ * dA), st);
    }
    d_w_.assign(spectra_.size(), Grid());
    d_t_.assign(spectra_.size(), Grid());
    d_gx_.assign(spectra_.size(), Grid());
    d_gy_.assign(spectra_.size(), Grid());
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
  struct KernelSpectra {
    ComplexGrid k, kx, ky;  ///< FFT/N of K, ρ_x K, ρ_y K
  };

  ComplexGrid spectrum(const Grid& g, detail::EngineState& st) {
    fft_.realBuffer() = g;
    fft_.executeForward();
    ++st.summary.fft_executions;
    return fft_.spectrumBuffer();
  }
  Grid inverse(const ComplexGrid& s, detail::EngineState& st) {
    fft_.spectrumBuffer() = s;
    fft_.executeInverse();
    ++st.summary.fft_executions;
    return fft_.realBuffer();
  }

  static constexpr Eigen::Index kTile = 16;

  /// Minimum of h_u over the valid pixels of each kTile × kTile tile (+∞ if none).
  void tileMinima(const Grid& h_u, const detail::Canvas& c) {
    const Eigen::Index ty = (c.ny + kTile - 1) / kTile, tx = (c.nx + kTile - 1) / kTile;
    tile_min_ = Grid::Constant(ty, tx, std::numeric_limits<double>::infinity());
    for (Eigen::Index iy = 0; iy < c.ny; ++iy) {
      for (Eigen::Index ix = 0; ix < c.nx; ++ix) {
        if (c.valid(iy, ix) == 0.0) continue;
        double& m = tile_min_(iy / kTile, ix / kTile);
        m = std::min(m, h_u(iy, ix));
      }
    }
  }
  double boxMinimum(Eigen::Index x0, Eigen::Index x1, Eigen::Index y0, Eigen::Index y1) const {
    return tile_min_.block(y0 / kTile, x0 / kTile, y1 / kTile - y0 / kTile + 1,
                           x1 / kTile - x0 / kTile + 1)
        .minCoeff();
  }

  /// Lower bound of the pressure q over the pad: the minimum of p0 − k_w⟨h_u⟩ + k_w·h_u +
  /// g·(r − r̄) over the valid pixels within the kernel's reach (a superset of the footprint).
  static double footprintMinimum(const detail::PreparedDwell& d, const PadKernel& k,
                                 const Grid& h_u, const detail::Canvas& c, double k_w,
                                 double base, const Eigen::Vector2d& centroid) {
    const auto ix0 = static_cast<Eigen::Index>(std::floor(d.centre_px.x()));
    const auto iy0 = static_cast<Eigen::Index>(std::floor(d.centre_px.y()));
    const double reach2 = (k.reach_m + c.dx + c.dy) * (k.reach_m + c.dx + c.dy);
    const Eigen::Vector2d& g = d.gradient_Pa_per_m;
    double q_min = std::numeric_limits<double>::infinity();
    for (Eigen::Index iy = iy0 - k.half_y; iy <= iy0 + 1 + k.half_y; ++iy) {
      const double ry = (static_cast<double>(iy) - d.centre_px.y()) * c.dy;
      for (Eigen::Index ix = ix0 - k.half_x; ix <= ix0 + 1 + k.half_x; ++ix) {
        const double rx = (static_cast<double>(ix) - d.centre_px.x()) * c.dx;
        if (c.valid(iy, ix) == 0.0 || rx * rx + ry * ry > reach2) continue;
        q_min = std::min(q_min, k_w * h_u(iy, ix) + g.x() * (rx - centroid.x()) +
                                    g.y() * (ry - centroid.y()));
      }
    }
    return base + q_min;
  }

  void runSlice(detail::EngineState& st, std::span<const detail::PreparedDwell> dwells) {
    const detail::Canvas& c = st.canvas;
    const double k_w = options_.tool.winklerStiffness();
    const double k_p = options_.process.preston_m2_per_N;
    const bool tilt = st.prepared.any_tilt;
    ++st.summary.slices;

    // The held surface: h_u = T ⊛ h and M(g) = Σ valid·h_u·χ(· − g)·dA.
    const ComplexGrid h_hat = spectrum(st.h, st);
    plate_.unfollowedFromSpectrum(h_hat, h_u_, &st.summary.fft_executions);
    const Grid mean_field = inverse(spectrum(h_u_ * c.valid, st) * chi_conj_, st);
    tileMinima(h_u_, c);

    std::vector<char> used(spectra_.size(), 0);
    std::vector<const detail::PreparedDwell*> exact;
    for (const detail::PreparedDwell& d : dwells) {
      if (!d.on_canvas || d.force_N <= 0.0 || d.dt_s <= 0.0) {
        st.record(d, {});
        continue;
      }
      const PadKernel& k = st.prepared.kernels[static_cast<std::size_t>(d.kernel)];
      const auto ix0 = static_cast<Eigen::Index>(std::floor(d.centre_px.x()));
      const auto iy0 = static_cast<Eigen::Index>(std::floor(d.centre_px.y()));
      const double fx = d.centre_px.x() - static_cast<double>(ix0);
      const double fy = d.centre_px.y() - static_cast<double>(iy0);
      const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
      const Eigen::Index gx[4] = {ix0, ix0 + 1, ix0, ix0 + 1};
      const Eigen::Index gy[4] = {iy0, iy0, iy0 + 1, iy0 + 1};
      double a_c = 0.0, sum_h = 0.0, mx = 0.0, my = 0.0;
      for (int j = 0; j < 4; ++j) {
        const double area = area_(gy[j], gx[j]);
        a_c += w[j] * area;
        sum_h += w[j] * mean_field(gy[j], gx[j]);
        if (tilt) {
          mx += w[j] * (moment_x_(gy[j], gx[j]) +
                        (static_cast<double>(gx[j]) - d.centre_px.x()) * c.dx * area);
          my += w[j] * (moment_y_(gy[j], gx[j]) +
                        (static_cast<double>(gy[j]) - d.centre_px.y()) * c.dy * area);
        }
      }
      if (a_c <= 1e-9 * k.area_m2) {
        st.record(d, {});
        continue;
      }
      const double p0 = d.force_N / a_c;
      const double mean_hu = sum_h / a_c;
      const Eigen::Vector2d centroid(mx / a_c, my / a_c);
      const Eigen::Vector2d& g = d.gradient_Pa_per_m;
      const double low = boxMinimum(ix0 - k.half_x, ix0 + 1 + k.half_x, iy0 - k.half_y,
                                    iy0 + 1 + k.half_y);
      const double p_bound =
          p0 + k_w * (low - mean_hu) - g.norm() * (k.reach_m + centroid.norm());
      if (p_bound < 0.0 && footprintMinimum(d, k, h_u_, c, k_w, p0 - k_w * mean_hu, centroid) < 0.0) {
        exact.push_back(&d);
        continue;
      }
      const auto key = static_cast<std::size_t>(d.kernel);
      if (!used[key]) {
        used[key] = 1;
        for (auto* grid : {&d_w_[key], &d_t_[key], &d_gx_[key], &d_gy_[key]}) {
          if (grid->size() == 0) *grid = Grid::Zero(c.ny, c.nx);
        }
      }
      const double base = p0 - k_w * mean_hu - g.dot(centroid);
      for (int j = 0; j < 4; ++j) {
        const double lever = g.x() * (static_cast<double>(gx[j]) - d.centre_px.x()) * c.dx +
                             g.y() * (static_cast<double>(gy[j]) - d.centre_px.y()) * c.dy;
        const double wt = w[j] * d.dt_s;
        d_w_[key](gy[j], gx[j]) += wt * (base + lever);
        d_t_[key](gy[j], gx[j]) += wt;
        if (tilt) {
          d_gx_[key](gy[j], gx[j]) += wt * g.x();
          d_gy_[key](gy[j], gx[j]) += wt * g.y();
        }
      }
      st.record(d, {true, false, p0});
    }

    Grid removal = Grid::Zero(c.ny, c.nx);
    bool any_linear = false;
    ComplexGrid s1, s2;
    for (std::size_t key = 0; key < spectra_.size(); ++key) {
      if (!used[key]) continue;
      const KernelSpectra& ks = spectra_[key];
      ComplexGrid term1 = spectrum(d_w_[key], st) * ks.k;
      if (tilt) {
        term1 += spectrum(d_gx_[key], st) * ks.kx;
        term1 += spectrum(d_gy_[key], st) * ks.ky;
      }
      ComplexGrid term2 = spectrum(d_t_[key], st) * ks.k;
      if (!any_linear) {
        s1 = std::move(term1);
        s2 = std::move(term2);
        any_linear = true;
      } else {
        s1 += term1;
        s2 += term2;
      }
      for (auto* grid : {&d_w_[key], &d_t_[key], &d_gx_[key], &d_gy_[key]}) grid->setZero();
    }
    if (any_linear) {
      removal = k_p * c.valid * (inverse(s1, st) + k_w * h_u_ * inverse(s2, st));
    }
    for (const detail::PreparedDwell* d : exact) {
      const detail::ContactOutcome outcome = detail::removeExact(
          st.prepared.kernels[static_cast<std::size_t>(d->kernel)], *d, h_u_, c, k_w, k_p,
          removal, nullptr, scratch_);
      ++st.summary.exact_points;
      st.record(*d, outcome);
    }
    st.h -= removal;
    st.removal += removal;
  }

  const SimulationOptions& options_;
  metrology::Fft2d fft_;
  detail::PlateFilter plate_;
  double inv_n_;
  std::vector<KernelSpectra> spectra_;
  ComplexGrid chi_conj_;  ///< conj(FFT(χ))·dA/N: correlation with the contact weight
  Grid area_;             ///< A(g) = Σ valid·χ(· − g)·dA
  Grid moment_x_, moment_y_;  ///< Σ valid·ρ·χ(· − g)·dA
  Grid h_u_;
  Grid tile_min_;
  detail::ExactScratch scratch_;
  std::vector<Grid> d_w_, d_t_, d_gx_, d_gy_;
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

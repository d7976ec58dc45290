#include "removal/engine_common.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/huge_pages.hpp"

namespace smoothsim::removal::detail {

Eigen::Index goodFftSize(Eigen::Index n) {
  for (Eigen::Index m = std::max<Eigen::Index>(n, 1);; ++m) {
    Eigen::Index r = m;
    for (const Eigen::Index p : {2, 3, 5, 7}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

Grid zeroGrid(Eigen::Index ny, Eigen::Index nx) {
  Grid g;
  common::resizeWithHugePages(g, ny, nx);
  g.setZero();
  return g;
}

Canvas makeCanvas(const metrology::Surface& surface, double reach_m) {
  Canvas c;
  c.dx = surface.dx_m;
  c.dy = surface.dy_m;
  c.x0 = surface.x0_m;
  c.y0 = surface.y0_m;
  const auto mx = static_cast<Eigen::Index>(std::ceil(reach_m / c.dx)) + 3;
  const auto my = static_cast<Eigen::Index>(std::ceil(reach_m / c.dy)) + 3;
  c.nx = goodFftSize(surface.nx() + 2 * mx);
  c.ny = goodFftSize(surface.ny() + 2 * my);
  c.ox = (c.nx - surface.nx()) / 2;
  c.oy = (c.ny - surface.ny()) / 2;
  c.valid = zeroGrid(c.ny, c.nx);
  c.valid.block(c.oy, c.ox, surface.ny(), surface.nx()) = surface.valid.cast<double>();
  return c;
}

Grid embed(const metrology::Surface& surface, const Canvas& canvas) {
  Grid g = zeroGrid(canvas.ny, canvas.nx);
  g.block(canvas.oy, canvas.ox, surface.ny(), surface.nx()) =
      surface.valid.select(surface.height_m, 0.0);
  return g;
}

Grid extract(const Grid& canvas_grid, const metrology::Surface& like, const Canvas& canvas) {
  return canvas_grid.block(canvas.oy, canvas.ox, like.ny(), like.nx());
}

Prepared prepareDwells(const SimulationOptions& options, const toolpath::Path& path,
                       std::span<const toolpath::PathError> errors, const Canvas& canvas) {
  const Tool& tool = options.tool;
  const double k_t = tool.tiltStiffness();
  const double feed = path.feed_m_per_s;
  if (!(std::isfinite(feed) && feed >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("simulate: path.feed_m_per_s = {} must be finite and >= 0", feed));
  }
  Prepared out;
  out.dwells.reserve(path.points.size());
  // One kernel: the speed is averaged over the feed direction (PadKernel).
  out.kernels.push_back(makePadKernel(tool, feed, canvas.dx, canvas.dy));
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const toolpath::DwellPoint& p = path.points[i];
    if (!(std::isfinite(p.dwell_s) && p.dwell_s >= 0.0)) {
      throw std::invalid_argument(fmt::format(
          "simulate: path point {} has dwell_s = {}, expected finite and >= 0", i, p.dwell_s));
    }
    const toolpath::PathError e = errors.empty() ? toolpath::PathError{} : errors[i];
    Eigen::Vector3d n = p.normal.norm() > 0 ? p.normal.normalized() : Eigen::Vector3d::UnitZ();
    Eigen::Vector3d t = p.feed_direction - p.feed_direction.dot(n) * n;
    t = t.norm() > 1e-12 ? t.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d across = n.cross(t);
    const Eigen::Vector3d actual = p.position_m + e.along_m * t + e.across_m * across;

    PreparedDwell d;
    d.centre_px = canvas.toPixel(actual.head<2>());
    d.dt_s = p.dwell_s;
    d.force_N = headForce(tool, e.normal_m);
    d.pass = p.pass;
    d.line = p.line;
    if (!tool.gimballed) {
      // Tilt about t_across by θ_along presses the +t side in; tilt about t_along by θ_across
      // lifts the +(n×t) side (right-hand rotations of the tool axis, toolpath/path.hpp).
      const Eigen::Vector2d t_xy = t.head<2>().norm() > 0 ? t.head<2>().normalized()
                                                          : Eigen::Vector2d::UnitX();
      const Eigen::Vector2d a_xy(-t_xy.y(), t_xy.x());
      d.gradient_Pa_per_m = k_t * (e.tilt_along_rad * t_xy - e.tilt_across_rad * a_xy);
      if (d.gradient_Pa_per_m.squaredNorm() > 0) out.any_tilt = true;
    }
    d.kernel = 0;
    d.on_canvas = footprintOnCanvas(out.kernels.front(), d.centre_px, canvas);
    out.dwells.push_back(d);
  }
  return out;
}

Grid plateTransferSpectrum(const Tool& tool, const Canvas& canvas) {
  const Eigen::Index half = canvas.nx / 2 + 1;
  Grid transfer;
  common::resizeWithHugePages(transfer, canvas.ny, half);
  const double inv_n = 1.0 / static_cast<double>(canvas.nx * canvas.ny);
  for (Eigen::Index iy = 0; iy < canvas.ny; ++iy) {
    const double fy = metrology::fftFrequency(iy, canvas.ny, canvas.dy);
    for (Eigen::Index ix = 0; ix < half; ++ix) {
      const double fx = static_cast<double>(ix) / (static_cast<double>(canvas.nx) * canvas.dx);
      transfer(iy, ix) = plateTransferAtFrequency(tool, std::hypot(fx, fy)) * inv_n;
    }
  }
  return transfer;
}

PlateFilter::PlateFilter(const Tool& tool, const Canvas& canvas, bool measure)
    : fft_(canvas.ny, canvas.nx, measure), transfer_(plateTransferSpectrum(tool, canvas)) {}

void PlateFilter::unfollowed(const Grid& h, Grid& h_u, long* fft_count) {
  fft_.realBuffer() = h;
  fft_.executeForward();
  fft_.spectrumBuffer() *= transfer_;
  fft_.executeInverse();
  h_u = fft_.realBuffer();
  *fft_count += 2;
}

bool footprintOnCanvas(const PadKernel& k, const Eigen::Vector2d& centre_px, const Canvas& c) {
  if (!centre_px.allFinite()) return false;
  const double ix0 = std::floor(centre_px.x());
  const double iy0 = std::floor(centre_px.y());
  return ix0 - static_cast<double>(k.half_x) >= 0.0 &&
         ix0 + 1.0 + static_cast<double>(k.half_x) < static_cast<double>(c.nx) &&
         iy0 - static_cast<double>(k.half_y) >= 0.0 &&
         iy0 + 1.0 + static_cast<double>(k.half_y) < static_cast<double>(c.ny);
}

ContactOutcome removeExact(const PadKernel& k, const PreparedDwell& d, const Grid& h_u,
                           const Canvas& canvas, double k_w, double k_p, int max_iterations,
                           Grid& removal, Grid* surface, ExactScratch& scratch) {
  ContactOutcome out;
  if (!d.on_canvas || d.force_N <= 0.0 || d.dt_s <= 0.0) return out;
  const auto ix0 = static_cast<Eigen::Index>(std::floor(d.centre_px.x()));
  const auto iy0 = static_cast<Eigen::Index>(std::floor(d.centre_px.y()));
  const double fx = d.centre_px.x() - static_cast<double>(ix0);
  const double fy = d.centre_px.y() - static_cast<double>(iy0);
  const double w[2][2] = {{(1 - fx) * (1 - fy), fx * (1 - fy)}, {(1 - fx) * fy, fx * fy}};

  auto& pixels = scratch.pixels;
  pixels.clear();
  double sum_a = 0.0, sum_ah = 0.0, sum_ax = 0.0, sum_ay = 0.0;
  for (Eigen::Index iy = iy0 - k.half_y; iy <= iy0 + 1 + k.half_y; ++iy) {
    for (Eigen::Index ix = ix0 - k.half_x; ix <= ix0 + 1 + k.half_x; ++ix) {
      if (canvas.valid(iy, ix) == 0.0) continue;
      double a = 0.0, b = 0.0;
      for (int cy = 0; cy < 2; ++cy) {
        const Eigen::Index ky = iy - (iy0 + cy) + k.half_y;
        if (ky < 0 || ky >= k.weight.rows()) continue;
        for (int cx = 0; cx < 2; ++cx) {
          const Eigen::Index kx = ix - (ix0 + cx) + k.half_x;
          if (kx < 0 || kx >= k.weight.cols()) continue;
          a += w[cy][cx] * k.weight(ky, kx);
          b += w[cy][cx] * k.speed_weight(ky, kx);
        }
      }
      if (a <= 0.0) continue;
      const double rx = (static_cast<double>(ix) - d.centre_px.x()) * canvas.dx;
      const double ry = (static_cast<double>(iy) - d.centre_px.y()) * canvas.dy;
      pixels.push_back({iy, ix, a, b, h_u(iy, ix), rx, ry, 0.0});
      sum_a += a;
      sum_ah += a * h_u(iy, ix);
      sum_ax += a * rx;
      sum_ay += a * ry;
    }
  }
  const double dA = canvas.dx * canvas.dy;
  if (sum_a * dA <= 1e-9 * k.area_m2) return out;
  out.contact = true;
  const double p0 = d.force_N / (sum_a * dA);
  out.nominal_pressure_Pa = p0;
  out.contact_fraction = sum_a * dA / k.area_m2;
  const double mean_hu = sum_ah / sum_a;
  const double cx_bar = sum_ax / sum_a, cy_bar = sum_ay / sum_a;
  double q_min = p0;
  for (ExactScratch::Pixel& px : pixels) {
    px.q = p0 + k_w * (px.hu - mean_hu) + d.gradient_Pa_per_m.x() * (px.rx - cx_bar) +
           d.gradient_Pa_per_m.y() * (px.ry - cy_bar);
    q_min = std::min(q_min, px.q);
  }
  double offset = 0.0;
  if (q_min < 0.0) {
    // Partial contact: the pad approaches rigidly by offset/k_w until Σ a·max(0, q + offset)·dA
    // = F again. f(c) = Σ a·max(0, q + c) − F/dA is convex, piecewise linear and increasing with
    // f(0) ≥ 0, so Newton from c = 0 decreases monotonically onto the root and stops exactly
    // once the contact set no longer changes.
    out.partial = true;
    const double target = d.force_N / dA;
    out.converged = false;
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
      double f = -target, slope = 0.0;
      for (const ExactScratch::Pixel& px : pixels) {
        if (px.q + offset > 0.0) {
          f += px.a * (px.q + offset);
          slope += px.a;
        }
      }
      if (slope <= 0.0 || f <= 1e-14 * target) {
        out.converged = true;
        break;
      }
      offset -= f / slope;
    }
  }
  const double scale = k_p * d.dt_s;
  double lifted = 0.0;
  for (const ExactScratch::Pixel& px : pixels) {
    if (px.q + offset <= 0.0) lifted += px.a;
    const double dz = scale * std::max(0.0, px.q + offset) * px.b;
    removal(px.iy, px.ix) += dz;
    if (surface) (*surface)(px.iy, px.ix) -= dz;
  }
  out.lifted_fraction = lifted / sum_a;
  return out;
}

void EngineState::record(const PreparedDwell& d, const ContactOutcome& outcome) {
  ++summary.dwell_points;
  if (summary.dwell_points == 1) {
    pressure.min_force_N = pressure.max_force_N = d.force_N;
  }
  pressure.min_force_N = std::min(pressure.min_force_N, d.force_N);
  pressure.max_force_N = std::max(pressure.max_force_N, d.force_N);
  if (d.force_N <= 0.0) {
    ++pressure.lift_off_points;
    return;
  }
  if (!outcome.contact) {
    ++pressure.off_part_points;
    return;
  }
  if (pressure.contact_points == 0) {
    pressure.min_nominal_pressure_Pa = pressure.max_nominal_pressure_Pa =
        outcome.nominal_pressure_Pa;
  }
  ++pressure.contact_points;
  if (outcome.partial) ++pressure.partial_contact_points;
  if (!outcome.converged) ++summary.unconverged_contacts;
  pressure.min_nominal_pressure_Pa =
      std::min(pressure.min_nominal_pressure_Pa, outcome.nominal_pressure_Pa);
  pressure.max_nominal_pressure_Pa =
      std::max(pressure.max_nominal_pressure_Pa, outcome.nominal_pressure_Pa);
  pressure.mean_pressure_Pa += d.dt_s * outcome.nominal_pressure_Pa;
  pressure.mean_contact_fraction += d.dt_s * outcome.contact_fraction;
  pressure.mean_lifted_fraction += d.dt_s * outcome.lifted_fraction;
  pressure_time_weight += d.dt_s;
  if (outcome.contact_fraction < 0.99) {
    ++pressure.overhang_points;
  } else {
    pressure.mean_on_part_pressure_Pa += d.dt_s * outcome.nominal_pressure_Pa;
    on_part_time_weight += d.dt_s;
  }
}

namespace {

void validateInputs(const SimulationOptions& options, const metrology::Surface& s,
                    const toolpath::Path& path, std::span<const toolpath::PathError> errors) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("simulate: options: " + error);
  if (s.nx() < 1 || s.ny() < 1 || s.valid.rows() != s.ny() || s.valid.cols() != s.nx()) {
    throw std::invalid_argument(fmt::format(
        "simulate: initial surface must be non-empty with a mask of its shape, got heights "
        "{} x {} and mask {} x {}",
        s.ny(), s.nx(), s.valid.rows(), s.valid.cols()));
  }
  if (!(s.dx_m > 0.0 && s.dy_m > 0.0)) {
    throw std::invalid_argument(
        fmt::format("simulate: surface spacing {} x {} m must be positive", s.dx_m, s.dy_m));
  }
  if (!s.valid.select(s.height_m, 0.0).allFinite()) {
    throw std::invalid_argument("simulate: initial surface has non-finite heights");
  }
  if (!errors.empty() && errors.size() != path.points.size()) {
    throw std::invalid_argument(fmt::format(
        "simulate: errors must be empty or one per path point: expected {}, got {}",
        path.points.size(), errors.size()));
  }
}

void splatDwell(const PreparedDwell& d, const Canvas& c, Grid& dwell_canvas) {
  if (!d.on_canvas) return;
  const auto ix0 = static_cast<Eigen::Index>(std::floor(d.centre_px.x()));
  const auto iy0 = static_cast<Eigen::Index>(std::floor(d.centre_px.y()));
  const double fx = d.centre_px.x() - static_cast<double>(ix0);
  const double fy = d.centre_px.y() - static_cast<double>(iy0);
  const double density = d.dt_s / (c.dx * c.dy);
  dwell_canvas(iy0, ix0) += (1 - fx) * (1 - fy) * density;
  dwell_canvas(iy0, ix0 + 1) += fx * (1 - fy) * density;
  dwell_canvas(iy0 + 1, ix0) += (1 - fx) * fy * density;
  dwell_canvas(iy0 + 1, ix0 + 1) += fx * fy * density;
}

PassRecord passRecord(int pass, double time_s, const EngineState& st) {
  PassRecord r;
  r.pass = pass;
  r.process_time_s = time_s;
  const Grid& v = st.canvas.valid;
  const double n = v.sum();
  if (n <= 0) return r;
  const double h_mean = (st.h * v).sum() / n;
  r.surface_rms_m = std::sqrt((((st.h - h_mean) * v).square()).sum() / n);
  r.surface_pv_m = (v > 0).select(st.h, -1e300).maxCoeff() - (v > 0).select(st.h, 1e300).minCoeff();
  r.removal_mean_m = (st.removal * v).sum() / n;
  r.removal_rms_m = std::sqrt((((st.removal - r.removal_mean_m) * v).square()).sum() / n);
  r.removed_volume_m3 = (st.removal * v).sum() * st.canvas.dx * st.canvas.dy;
  return r;
}

metrology::Surface surfaceFromState(const EngineState& st, const metrology::Surface& like) {
  metrology::Surface s = like;
  s.height_m = like.valid.select(extract(st.h, like, st.canvas), 0.0);
  return s;
}

}  // namespace

SimulationResult runPasses(
    const SimulationOptions& options, const metrology::Surface& initial_surface,
    const toolpath::Path& path, std::span<const toolpath::PathError> errors,
    const PassCallback& callback, EngineType type,
    const std::function<void(EngineState&, std::span<const PreparedDwell>)>& process_pass) {
  const auto start = std::chrono::steady_clock::now();
  validateInputs(options, initial_surface, path, errors);
  EngineState st;
  st.options = &options;
  // Reach of the largest kernel: pad radius + orbit + one rim pixel (PadKernel::reach_m).
  const double reach = options.tool.padRadius() + options.tool.orbit_radius_m +
                       std::max(initial_surface.dx_m, initial_surface.dy_m);
  st.canvas = makeCanvas(initial_surface, reach);
  st.prepared = prepareDwells(options, path, errors, st.canvas);
  st.h = embed(initial_surface, st.canvas);
  st.removal = zeroGrid(st.canvas.ny, st.canvas.nx);
  st.summary.engine = type;

  SimulationResult result;
  Grid dwell_canvas = zeroGrid(st.canvas.ny, st.canvas.nx);
  for (const PreparedDwell& d : st.prepared.dwells) splatDwell(d, st.canvas, dwell_canvas);

  const auto& dwells = st.prepared.dwells;
  double time_s = 0.0;
  int passes_done = 0;
  const int every = options.engine.snapshot_every_passes;
  for (std::size_t begin = 0; begin < dwells.size();) {
    std::size_t end = begin;
    while (end < dwells.size() && dwells[end].pass == dwells[begin].pass) {
      time_s += dwells[end].dt_s;
      ++end;
    }
    process_pass(st, std::span<const PreparedDwell>(dwells).subspan(begin, end - begin));
    ++passes_done;
    const PassRecord record = passRecord(dwells[begin].pass, time_s, st);
    st.summary.passes.push_back(record);
    const bool last = end == dwells.size();
    const bool want_snapshot = every > 0 && (passes_done % every == 0 || last);
    if (want_snapshot) {
      result.snapshots.push_back({record.pass, surfaceFromState(st, initial_surface)});
    }
    if (callback && !callback(record)) {
      st.summary.termination = Termination::kUserRequestedStop;
      st.summary.message = fmt::format("stopped by the callback after pass {}", record.pass);
      break;
    }
    begin = end;
  }
  if (st.summary.termination == Termination::kCompleted) {
    st.summary.message = fmt::format("completed {} passes, {} dwell points", passes_done,
                                     st.summary.dwell_points);
  }
  if (st.pressure_time_weight > 0.0) {
    st.pressure.mean_pressure_Pa /= st.pressure_time_weight;
    st.pressure.mean_contact_fraction /= st.pressure_time_weight;
    st.pressure.mean_lifted_fraction /= st.pressure_time_weight;
  }
  if (st.on_part_time_weight > 0.0) {
    st.pressure.mean_on_part_pressure_Pa /= st.on_part_time_weight;
  }

  result.final_surface = surfaceFromState(st, initial_surface);
  result.removal_m = initial_surface.valid.select(extract(st.removal, initial_surface, st.canvas),
                                                  0.0);
  result.dwell_s_per_m2 = extract(dwell_canvas, initial_surface, st.canvas);
  result.pressure = st.pressure;
  result.summary = std::move(st.summary);
  result.summary.time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace smoothsim::removal::detail

// Removal engine benchmarks (numbers in BENCHMARKS.md, "Removal" section):
//  - one Experiment I group with engine B: Φ150 part, 0.2 mm grid, the default process (Φ40 pad,
//    8 mm pitch, 0.5 mm step, 20 mm/s, 10 passes, 20 mm overrun) — target < 10 s;
//  - engine B vs engine A side by side on the same mid-size case (Φ60 part, 0.25 mm grid,
//    Φ20 pad, 2 passes, path errors with tilt) — target B ≥ 20× faster.

#include <benchmark/benchmark.h>

#include <vector>

#include "removal/initial_surface.hpp"
#include "removal/planar_raster.hpp"
#include "removal/simulate.hpp"

namespace {

using namespace smoothsim;
using namespace smoothsim::removal;

void BM_ExperimentIGroup_EngineB(benchmark::State& state) {
  const InitialSurfaceSpec spec = InitialSurfaceSpec::ExperimentI();  // Φ150, 0.2 mm
  const metrology::Surface part = makeInitialSurface(spec);
  SimulationOptions o;  // the default process
  PlanarRasterSpec rs;
  rs.half_width_m = 0.5 * spec.part_diameter_m + o.process.overrun_m;
  rs.pitch_m = o.process.pitch_m;
  rs.step_m = o.process.step_m;
  rs.feed_m_per_s = o.process.feed_m_per_s;
  rs.passes = o.process.passes;
  const toolpath::Path path = planarRaster(rs);
  std::vector<toolpath::PathError> errors(path.points.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const Eigen::Vector3d& q = path.points[i].position_m;
    errors[i].normal_m = 0.3e-3 + 2e-3 * q.x();
    errors[i].across_m = 0.2e-3;
    // No tilt: with δθ = 5e-6 rad (k_w·δθ·R = 2 kPa) the 300 nm ripple troughs at the unloaded
    // rim lose contact and ~45 % of the points need the exact contact solve (see BENCHMARKS.md).
  }
  for (auto _ : state) {
    const SimulationResult r = simulate(o, part, path, errors);
    benchmark::DoNotOptimize(r.removal_m.data());
    state.counters["dwell_points"] = static_cast<double>(r.summary.dwell_points);
    state.counters["slices"] = static_cast<double>(r.summary.slices);
    state.counters["exact_points"] = static_cast<double>(r.summary.exact_points);
    state.counters["grid_px"] = static_cast<double>(part.nx() * part.ny());
  }
}
BENCHMARK(BM_ExperimentIGroup_EngineB)->Unit(benchmark::kSecond)->Iterations(1);

struct MidSizeCase {
  metrology::Surface part;
  toolpath::Path path;
  std::vector<toolpath::PathError> errors;
  SimulationOptions options;
};

MidSizeCase midSizeCase() {
  MidSizeCase c;
  InitialSurfaceSpec spec = InitialSurfaceSpec::ExperimentI();
  spec.part_diameter_m = 60e-3;
  spec.spacing_m = 0.25e-3;
  c.part = makeInitialSurface(spec);
  c.options.tool.pad_diameter_m = 20e-3;
  c.options.tool.spring_stiffness_N_per_m = 800.0;
  PlanarRasterSpec rs;
  rs.half_width_m = 40e-3;
  rs.pitch_m = 4e-3;
  rs.step_m = 0.5e-3;
  rs.passes = 2;
  rs.rotate_passes = true;
  c.path = planarRaster(rs);
  c.errors.resize(c.path.points.size());
  for (std::size_t i = 0; i < c.errors.size(); ++i) {
    const Eigen::Vector3d& q = c.path.points[i].position_m;
    c.errors[i].normal_m = 0.3e-3 + 10e-3 * q.x();
    c.errors[i].across_m = 0.2e-3;
    c.errors[i].tilt_along_rad = 5e-6;
  }
  return c;
}

void BM_MidSize(benchmark::State& state) {
  MidSizeCase c = midSizeCase();
  c.options.engine.type = state.range(0) == 0 ? EngineType::kFft : EngineType::kExact;
  for (auto _ : state) {
    const SimulationResult r = simulate(c.options, c.part, c.path, c.errors);
    benchmark::DoNotOptimize(r.removal_m.data());
    state.counters["dwell_points"] = static_cast<double>(r.summary.dwell_points);
    state.counters["ffts"] = static_cast<double>(r.summary.fft_executions);
  }
  state.SetLabel(state.range(0) == 0 ? "engine B (FFT)" : "engine A (exact)");
}
BENCHMARK(BM_MidSize)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();

// Metrology core speed (issue 3): band-pass + statistics + 1-D PSD of a 2048 × 2048 map against
// the FFTW floor (one forward + one inverse 2-D real FFT of the same size, planned once).
// Target: pipeline < 0.5 s and pipeline / floor ≤ 1.5 (issue 19 item 4; issue 3 asked ≤ 3).
// Numbers go into BENCHMARKS.md.
#include "common/random.hpp"
#include "common/units.hpp"
#include "metrology/aperture.hpp"
#include "metrology/bandpass.hpp"
#include "metrology/evaluate.hpp"
#include "metrology/fft.hpp"
#include "metrology/psd.hpp"
#include "metrology/statistics.hpp"
#include "metrology/surface.hpp"

#include "bench/fftw_floor.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace mt = smoothsim::metrology;

namespace {

constexpr Eigen::Index kN = 2048;
constexpr double kDx = 0.1e-3;  // 204.8 mm map, a Φ200 mm part

// A Φ200 mm part: 4 mm ripple + seeded noise, piston/tilt already removed; outside invalid.
const mt::Surface& testMap() {
  static const mt::Surface s = [] {
    mt::Surface m = mt::makeCenteredSurface(kN, kN, kDx, kDx);
    m.valid = mt::circularMask(m, {0.0, 0.0}, 200e-3);
    smoothsim::common::Rng rng(1);
    for (Eigen::Index iy = 0; iy < kN; ++iy) {
      for (Eigen::Index ix = 0; ix < kN; ++ix) {
        const double z = 50e-9 * std::sin(smoothsim::common::kTwoPi * m.x(ix) / 4e-3) + 2e-9 * rng.normal();
        m.height_m(iy, ix) = m.valid(iy, ix) ? z : 0.0;
      }
    }
    return m;
  }();
  return s;
}

// The floor: FFTW r2c + c2r of 2048 × 2048 through the plan's own buffers (no copies).
void BM_FftwForwardInverse2048(benchmark::State& state) {
  mt::Fft2d fft(kN, kN, /*measure=*/true);
  for (auto _ : state) {
    state.PauseTiming();
    fft.realBuffer() = testMap().height_m;  // c2r scaled the last result by N: start afresh
    state.ResumeTiming();
    fft.executeForward();
    fft.executeInverse();
    benchmark::DoNotOptimize(fft.realBuffer().data());
  }
}
BENCHMARK(BM_FftwForwardInverse2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// Band-pass (planned once, applied per iteration) + PV/rms/mean over the aperture + 1-D PSD
// over rows of the band-passed surface inside the aperture (what evaluate does with the paper's
// settings and PsdSource::kEvaluated); the floor is measured in the same iteration, so the ratio
// is side by side.
void BM_BandpassStatsPsd2048(benchmark::State& state) {
  const mt::Surface& map = testMap();
  mt::Fft2d floor(kN, kN, /*measure=*/true);  // planned first, as BM_FftwForwardInverse2048
  mt::BandpassFilter filter(kN, kN, kDx, kDx, mt::BandpassOptions{}, /*measure_plan=*/true);
  const mt::Mask aperture = mt::circularMask(map, {0.0, 0.0}, 160e-3);
  mt::Psd1dEngine psd_engine(kN, kN);
  mt::Surface filtered;
  // Warm-up: the first pass touches the fresh buffers (page faults are slow on these machines);
  // the timed passes show the steady state of a planned, reused pipeline.
  filter.apply(map, filtered);
  benchmark::DoNotOptimize(psd_engine.compute(filtered, aperture).psd_m2m.data());
  smoothsim::bench::againstFftwFloor(state, floor, map.height_m, [&] {
    filter.apply(map, filtered);
    const mt::Statistics st = mt::statistics(filtered, aperture);
    const mt::Psd1d psd = psd_engine.compute(filtered, aperture);
    benchmark::DoNotOptimize(st.rms_m);
    benchmark::DoNotOptimize(psd.psd_m2m.data());
  });
}
BENCHMARK(BM_BandpassStatsPsd2048)->Unit(benchmark::kMillisecond)->UseManualTime()->MinTime(2.0);

// Metrology's FFT convolution alone (the band-pass: copy in, r2c, annulus mask, c2r, copy out)
// against the raw r2c + c2r of the same size and flags (FFTW_MEASURE, plans made once), side by
// side.
void BM_BandpassVsFftw2048(benchmark::State& state) {
  const mt::Surface& map = testMap();
  mt::Fft2d floor(kN, kN, /*measure=*/true);
  mt::BandpassFilter filter(kN, kN, kDx, kDx, mt::BandpassOptions{}, /*measure_plan=*/true);
  mt::Surface filtered;
  filter.apply(map, filtered);  // warm-up (first touch of the buffers)
  smoothsim::bench::againstFftwFloor(state, floor, map.height_m, [&] {
    filter.apply(map, filtered);
    benchmark::DoNotOptimize(filtered.height_m.data());
  });
}
BENCHMARK(BM_BandpassVsFftw2048)->Unit(benchmark::kMillisecond)->UseManualTime()->MinTime(2.0);

// The pieces, for the profile of the pipeline.
void BM_Bandpass2048(benchmark::State& state) {
  mt::BandpassFilter filter(kN, kN, kDx, kDx, mt::BandpassOptions{}, true);
  mt::Surface filtered;
  filter.apply(testMap(), filtered);  // warm-up (first touch of the buffers)
  for (auto _ : state) {
    filter.apply(testMap(), filtered);
    benchmark::DoNotOptimize(filtered.height_m.data());
  }
}
BENCHMARK(BM_Bandpass2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Statistics2048(benchmark::State& state) {
  const mt::Mask aperture = mt::circularMask(testMap(), {0.0, 0.0}, 160e-3);
  for (auto _ : state) benchmark::DoNotOptimize(mt::statistics(testMap(), aperture).rms_m);
}
BENCHMARK(BM_Statistics2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Psd1dRows2048(benchmark::State& state) {
  mt::Psd1dEngine engine(kN, kN);
  benchmark::DoNotOptimize(engine.compute(testMap()).psd_m2m.data());  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(engine.compute(testMap()).psd_m2m.data());
}
BENCHMARK(BM_Psd1dRows2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// The one-shot psd1d: plans and allocates its 2048² buffers on every call (first-touch cost).
void BM_Psd1dRowsOneShot2048(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(mt::psd1d(testMap()).psd_m2m.data());
}
BENCHMARK(BM_Psd1dRowsOneShot2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// PVr (37-term Fringe Zernike fit over ~2.0e6 aperture pixels): not part of the target above.
void BM_Pvr2048(benchmark::State& state) {
  const mt::Mask aperture = mt::circularMask(testMap(), {0.0, 0.0}, 160e-3);
  const mt::UnitDisk disk{{0.0, 0.0}, 80e-3};
  for (auto _ : state) benchmark::DoNotOptimize(mt::pvr(testMap(), aperture, disk).pvr_m);
}
BENCHMARK(BM_Pvr2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole `evaluate` (piston/tilt removal, band-pass planned per call, stats, PVr, PSD).
void BM_Evaluate2048(benchmark::State& state) {
  mt::EvaluateOptions o;
  o.aperture = mt::ApertureSpec::fraction(0.8);
  o.psd_source = mt::PsdSource::kEvaluated;
  for (auto _ : state) benchmark::DoNotOptimize(mt::evaluate(testMap(), o).statistics.rms_m);
}
BENCHMARK(BM_Evaluate2048)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();

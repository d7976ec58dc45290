#pragma once
// The FFTW floor of our FFT convolutions (issue 9): a raw r2c + c2r of the same size and planner
// flags, planned once, through the plan's own buffers, timed side by side with ours.

#include "bench/timing.hpp"
#include "metrology/fft.hpp"

#include <benchmark/benchmark.h>

namespace smoothsim::bench {

/// sideBySide (timing.hpp) of `ours()` against forward + inverse of `input` (copied into the
/// plan's buffer untimed before each floor; c2r destroys its input). `measure`: FFTW_MEASURE,
/// else FFTW_ESTIMATE, as ours uses.
template <typename Ours>
void againstFftwFloor(benchmark::State& state, metrology::Fft2d& fft,
                      const metrology::RealGrid& input, Ours ours);

template <typename Ours>
void againstFftwFloor(benchmark::State& state, const metrology::RealGrid& input, bool measure,
                      Ours ours) {
  metrology::Fft2d fft(input.rows(), input.cols(), measure);
  againstFftwFloor(state, fft, input, ours);
}

/// As above with the floor's plan made by the caller (of input's size), e.g. before ours is
/// planned: FFTW_MEASURE shares measured sub-plans (wisdom) between the plans of one process, so
/// the plan made first is measured on its own.
template <typename Ours>
void againstFftwFloor(benchmark::State& state, metrology::Fft2d& fft,
                      const metrology::RealGrid& input, Ours ours) {
  sideBySide(
      state, [&] { fft.realBuffer() = input; },
      [&] {
        fft.executeForward();
        fft.executeInverse();
        benchmark::DoNotOptimize(fft.realBuffer().data());
      },
      ours);
}

}  // namespace smoothsim::bench

#pragma once
// Timing helpers shared by the benchmarks: wall clock and the CPU time of the calling thread,
// and a side-by-side runner (ours and its floor in the same iteration, so both see the same
// machine load). The machine is shared (2 cores, several engineers building), so each figure
// records both clocks; CPU time is robust against other processes, wall time is what a user waits.

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

namespace smoothsim::bench {

/// CPU time of this thread [s].
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Wall and thread-CPU seconds since construction (or the last restart()).
class Stopwatch {
 public:
  Stopwatch() { restart(); }
  void restart() {
    wall0_ = std::chrono::steady_clock::now();
    cpu0_ = threadCpuSeconds();
  }
  [[nodiscard]] double wallSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }
  [[nodiscard]] double cpuSeconds() const { return threadCpuSeconds() - cpu0_; }

 private:
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_ = 0.0;
};

/// Per benchmark iteration: `prepare()` (untimed), then `floor()` and `ours()`, each timed. Sets
/// the counters floor_ms, ours_ms (mean wall), floor_cpu_ms, cpu_ms (mean thread CPU), ratio
/// (ours/floor, wall) and cpu_ratio (ours/floor, CPU); the iteration time is ours' wall time (use
/// with UseManualTime()).
template <typename Prepare, typename Floor, typename Ours>
void sideBySide(benchmark::State& state, Prepare prepare, Floor floor, Ours ours) {
  double floor_wall = 0.0, floor_cpu = 0.0, ours_wall = 0.0, ours_cpu = 0.0;
  for (auto _ : state) {
    prepare();
    Stopwatch watch;
    floor();
    const double fw = watch.wallSeconds(), fc = watch.cpuSeconds();
    watch.restart();
    ours();
    const double ow = watch.wallSeconds(), oc = watch.cpuSeconds();
    floor_wall += fw;
    floor_cpu += fc;
    ours_wall += ow;
    ours_cpu += oc;
    state.SetIterationTime(ow);
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["floor_ms"] = 1e3 * floor_wall / n;
  state.counters["ours_ms"] = 1e3 * ours_wall / n;
  state.counters["floor_cpu_ms"] = 1e3 * floor_cpu / n;
  state.counters["cpu_ms"] = 1e3 * ours_cpu / n;
  state.counters["ratio"] = ours_wall / floor_wall;
  state.counters["cpu_ratio"] = ours_cpu / floor_cpu;
}

}  // namespace smoothsim::bench

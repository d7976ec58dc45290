#pragma once
// Elapsed wall time for the time_s fields of results and progress messages.

#include <chrono>

namespace smoothsim {

using Clock = std::chrono::steady_clock;

/// Seconds from `t0` to now (steady clock).
inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace smoothsim

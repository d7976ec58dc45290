#include "removal/process.hpp"

#include <cmath>

#include <fmt/format.h>

#include "removal/tool.hpp"

namespace smoothsim::removal {

bool Process::IsValid(const Tool& tool, std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(preston_m2_per_N, 1e-15, 1e-10)) {
    return fail(fmt::format("preston_m2_per_N: {} outside [1e-15, 1e-10]", preston_m2_per_N));
  }
  if (!in(feed_m_per_s, 0.0, 1.0)) {
    return fail(fmt::format("feed_m_per_s: {} outside [0, 1]", feed_m_per_s));
  }
  if (!(pitch_m > 0.0 && pitch_m <= tool.pad_diameter_m)) {
    return fail(fmt::format("pitch_m: {} outside (0, pad diameter {}]", pitch_m,
                            tool.pad_diameter_m));
  }
  if (!(step_m > 0.0 && step_m <= pitch_m)) {
    return fail(fmt::format("step_m: {} outside (0, pitch {}]", step_m, pitch_m));
  }
  if (passes < 1 || passes > 1000) return fail(fmt::format("passes: {} outside [1, 1000]", passes));
  if (!in(overrun_m, 0.0, 2.0 * tool.pad_diameter_m)) {
    return fail(fmt::format("overrun_m: {} outside [0, 2 × pad diameter {}]", overrun_m,
                            tool.pad_diameter_m));
  }
  return true;
}

}  // namespace smoothsim::removal

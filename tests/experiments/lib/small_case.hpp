#pragma once
// A small experiment case for the pipeline tests: Experiment III's Φ80 part, BC only, at a
// coarse grid and path (structure and invariants, not the paper's numbers).

#include <algorithm>
#include <cmath>
#include <string>

#include "experiments/lib/pipeline.hpp"

namespace smoothsim::experiments::test {

inline ExperimentConfig smallCase() {
  ExperimentConfig c = loadExperimentConfig(std::string(SMOOTHSIM_TEST_DATA_DIR) +
                                            "/../../experiments/configs/exp3.toml");
  c.groups.resize(1);
  c.calibration_poses = 40;
  c.removal.surface.spacing_m = 0.4e-3;  // > background_min_period / 2
  c.removal.path.step_m = 2e-3;
  c.removal.path.pitch_m = 10e-3;
  c.removal.path.passes = 2;
  c.removal.options.engine.fft_measure = false;
  return c;
}

/// max |a − b| over the valid pixels of b, relative to max |b|.
inline double maxRelativeDifference(const metrology::Surface& a, const metrology::Surface& b) {
  double diff = 0.0, scale = 0.0;
  for (Eigen::Index i = 0; i < b.height_m.size(); ++i) {
    if (!b.valid.data()[i]) continue;
    diff = std::max(diff, std::abs(a.height_m.data()[i] - b.height_m.data()[i]));
    scale = std::max(scale, std::abs(b.height_m.data()[i]));
  }
  return diff / scale;
}

}  // namespace smoothsim::experiments::test

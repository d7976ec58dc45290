#pragma once
// toolpath.json of `smoothsim toolpath` (also its --json): the path-error statistics of each
// group over the clear aperture (and with the overrun), workspace RMSE of its model, and the
// settings the run used (part, raster, placement, calibration), units in the key names.

#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/lib/pipeline.hpp"

namespace smoothsim::experiments {

/// The result object: experiment, dwell-point counts, process time, workspace BC RMSE,
/// settings (fidelity "quick" or "default") and one entry per executed group (BC first).
nlohmann::json toolpathResultJson(const ExperimentSetup& setup, const std::vector<GroupResult>& runs,
                                  bool quick);

}  // namespace smoothsim::experiments

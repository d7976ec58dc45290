#pragma once
// Position-error metrics of paper eq. 14 (RMSE, Mean, Max) over a set of measurements.

#include "calibration/measurement.hpp"

#include <vector>

namespace smoothsim::calibration {

struct ErrorMetrics {
  double rmse_m = 0.0;  ///< sqrt(1/n Σ‖P_i − P'_i‖²)
  double mean_m = 0.0;  ///< 1/n Σ‖P_i − P'_i‖
  double max_m = 0.0;   ///< max ‖P_i − P'_i‖
};

/// Metrics of a list of per-point error norms [m]; all zero for an empty list.
ErrorMetrics errorMetrics(const std::vector<double>& errors_m);

}  // namespace smoothsim::calibration

#include "calibration/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace smoothsim::calibration {

ErrorMetrics errorMetrics(const std::vector<double>& errors_m) {
  ErrorMetrics m;
  if (errors_m.empty()) return m;
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors_m) {
    sum += e;
    sum_sq += e * e;
    m.max_m = std::max(m.max_m, e);
  }
  const double n = static_cast<double>(errors_m.size());
  m.rmse_m = std::sqrt(sum_sq / n);
  m.mean_m = sum / n;
  return m;
}

}  // namespace smoothsim::calibration

#include "experiments/lib/parameter_table.hpp"

#include <cmath>

namespace smoothsim::experiments {

std::vector<ParameterRow> parameterTable(const calibration::ComparisonResult& r, std::size_t method,
                                         const calibration::CalibrationProblem& reference) {
  std::vector<ParameterRow> rows;
  const auto& first = r.cases.front();
  const std::size_t n = first.parameter_names.size();
  for (std::size_t k = 0; k < n; ++k) {
    ParameterRow row;
    row.name = first.parameter_names[k];
    row.length = reference.isLength(static_cast<int>(k));
    std::vector<double> v, e;
    for (const auto& c : r.cases) {
      if (c.parameter_names != first.parameter_names) continue;
      v.push_back(c.methods[method].x[static_cast<Eigen::Index>(k)]);
      e.push_back(c.methods[method].combination_error[static_cast<Eigen::Index>(k)]);
      row.truth = c.true_combinations[static_cast<Eigen::Index>(k)];
    }
    for (double a : v) row.mean += a / static_cast<double>(v.size());
    for (double a : v) row.std += (a - row.mean) * (a - row.mean);
    row.std = v.size() > 1 ? std::sqrt(row.std / static_cast<double>(v.size() - 1)) : 0.0;
    for (double a : e) {
      row.error_mean += a / static_cast<double>(e.size());
      row.error_rms += a * a / static_cast<double>(e.size());
    }
    row.error_rms = std::sqrt(row.error_rms);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace smoothsim::experiments

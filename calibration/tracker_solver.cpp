#include "calibration/tracker_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

namespace smoothsim::calibration {

bool TrackerSolveOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!std::visit([&](const auto& o) { return o.IsValid(error); }, identifier)) return false;
  if (!(huber_threshold_m >= 0.0 && std::isfinite(huber_threshold_m))) {
    return fail(fmt::format("TrackerSolveOptions.huber_threshold_m = {} must be >= 0", huber_threshold_m));
  }
  if (max_irls_iterations < 1) {
    return fail(fmt::format("TrackerSolveOptions.max_irls_iterations = {} must be >= 1", max_irls_iterations));
  }
  if (!(irls_weight_tolerance > 0.0)) {
    return fail(fmt::format("TrackerSolveOptions.irls_weight_tolerance = {} must be > 0", irls_weight_tolerance));
  }
  return true;
}

TrackerSolveSummary solveTracker(const TrackerSolveOptions& options, IdentificationProblem& problem,
                                 Eigen::VectorXd* x) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const auto start = std::chrono::steady_clock::now();
  TrackerSolveSummary out;
  const bool robust = options.huber_threshold_m > 0.0;
  problem.setWeights(std::vector<double>(problem.train().size(), 1.0));
  for (int round = 1; round <= (robust ? options.max_irls_iterations : 1); ++round) {
    out.summary = solve(options.identifier, problem, x);
    out.irls_iterations = round;
    if (!robust) break;
    const std::vector<double> w = huberWeights(problem.trainErrors(*x), options.huber_threshold_m);
    double change = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) change = std::max(change, std::abs(w[i] - problem.weights()[i]));
    problem.setWeights(w);
    if (change <= options.irls_weight_tolerance) break;
  }
  const std::vector<double> e = problem.trainErrors(*x);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (problem.weights()[i] < 1.0) out.outliers.push_back({static_cast<int>(i), e[i], problem.weights()[i]});
  }
  std::sort(out.outliers.begin(), out.outliers.end(),
            [](const Outlier& a, const Outlier& b) { return a.error_m > b.error_m; });
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace smoothsim::calibration

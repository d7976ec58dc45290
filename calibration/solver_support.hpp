#pragma once
// Internal helpers shared by the identifiers (not part of the public interface).

#include "calibration/identifier.hpp"

#include <chrono>
#include <string>

namespace smoothsim::calibration::detail {

/// Counts evaluations, keeps the per-iteration records, calls the progress callback and fills the
/// Summary bookkeeping at the end.
class SolveTracker {
 public:
  SolveTracker(const IdentificationProblem& problem, const CommonOptions& common, std::string method,
               Summary* summary);
  /// The objective (train RMSE) at x; counts one evaluation.
  double cost(const Eigen::VectorXd& x);
  /// Adds one Jacobian evaluation to the count.
  void countJacobian() { ++summary_->jacobian_evaluations; }
  /// Counts `n` objective-equivalent evaluations done outside cost() (e.g. residuals()).
  void countEvaluations(long n) { summary_->evaluations += n; }
  /// Appends a record for `iteration` with the current best point.
  void record(int iteration, const Eigen::VectorXd& best_x, double best_cost);
  /// Fills termination, message, final RMSEs, iterations_to_converge and time.
  void finish(Termination termination, const std::string& message, const Eigen::VectorXd& best_x,
              double best_cost);
  [[nodiscard]] const IdentificationProblem& problem() const { return problem_; }

 private:
  const IdentificationProblem& problem_;
  const CommonOptions& common_;
  Summary* summary_;
  std::chrono::steady_clock::time_point start_;
};

/// Relative change test |old − new| ≤ tol·old.
inline bool smallRelativeChange(double old_cost, double new_cost, double tol) {
  return std::abs(old_cost - new_cost) <= tol * old_cost;
}

/// Throws std::invalid_argument("<Struct>.<field> ...") when !options.IsValid.
template <typename Options>
void checkOptions(const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
}

Summary solveLm(const LmOptions& options, const IdentificationProblem& problem, Eigen::VectorXd* x);
Summary solveIlm(const IlmOptions& options, const IdentificationProblem& problem, Eigen::VectorXd* x);
Summary solveCilm(const CilmOptions& options, const IdentificationProblem& problem, Eigen::VectorXd* x);
Summary solveIpso(const IpsoOptions& options, const IdentificationProblem& problem, Eigen::VectorXd* x);
Summary solveGaMsaa(const GaMsaaOptions& options, const IdentificationProblem& problem,
                    Eigen::VectorXd* x);
Summary solveEkfQibas(const EkfQibasOptions& options, const IdentificationProblem& problem,
                      Eigen::VectorXd* x);

}  // namespace smoothsim::calibration::detail

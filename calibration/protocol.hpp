#pragma once
// The paper's comparison protocol (§3.2.1): from the measured poses draw `cases` random subsets of
// `samples_per_case` (uniformly, without replacement within a case), split each 80/20 into train
// and test, identify with every method from the nominal model, and evaluate RMSE/Mean/Max (eq. 14)
// on the test points; BC (before compensation, the nominal model) first.

#include "calibration/identifier.hpp"
#include "calibration/problem.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace smoothsim::calibration {

struct ProtocolOptions {
  int cases = 10;               ///< ≥ 1 (paper §3.2.1: 10)
  int samples_per_case = 150;   ///< ≥ 2 (paper: 150)
  double train_fraction = 0.8;  ///< (0, 1) (paper: 80 % train / 20 % test)
  std::uint64_t seed = 1;       ///< draws the cases and seeds the stochastic identifiers
  ParameterMask mask = ParameterMask::Paper();
  ProblemOptions problem;
  /// Identifiers to run, in table order (default: methodNames() = LM, M1..M5).
  std::vector<IdentifierOptions> methods = defaultMethods();
  /// Progress: (case index, method name, its Summary) after each solve; may be empty. With
  /// threads > 1 it is called from the worker threads, one call at a time, in completion order.
  std::function<void(int, const std::string&, const Summary&)> progress;
  /// The (case, method) solves run as independent tasks on this many threads (≥ 1;
  /// common/parallel_for.hpp). The cases are drawn first, in order, and each solve has its own
  /// seed, so every result but the times is the same for any thread count.
  int threads = 1;
  bool IsValid(std::string* error) const;
  static std::vector<IdentifierOptions> defaultMethods();
};

struct CaseResult {
  std::vector<int> train_indices, test_indices;  ///< into the measurement set
  ErrorMetrics before;                           ///< BC on the test points
  std::vector<double> before_point_errors_m;     ///< BC per test point
  IdentifiabilityReport identifiability;
  std::vector<std::string> parameter_names;      ///< free parameters of this case
  struct Method {
    Summary summary;
    ErrorMetrics test;
    std::vector<double> point_errors_m;  ///< per test point after compensation
    Eigen::VectorXd x;                   ///< identified errors (paper sign)
    Eigen::VectorXd combination_error;   ///< x − C·x_true per free parameter (if truth known)
  };
  std::vector<Method> methods;  ///< in ProtocolOptions::methods order
  Eigen::VectorXd true_combinations;  ///< C·x_true (empty when no truth)
};

struct MetricStats {
  double mean = 0.0, std = 0.0;  ///< over cases (std: sample standard deviation, n − 1)
};

struct MethodStats {
  std::string method;
  MetricStats rmse_m, mean_m, max_m, iterations, iterations_to_converge, time_s;
};

struct ComparisonResult {
  std::vector<CaseResult> cases;
  MethodStats before;                ///< BC row (iterations/time zero)
  std::vector<MethodStats> methods;  ///< per method, ProtocolOptions::methods order
};

/// Runs the protocol on `measurements` with the measurement-frame nominal `model`. `x_true`
/// (39-entry layout, paper sign) is optional: when given, each case reports the recovery error of
/// the identifiable combinations (Table 4). Throws std::invalid_argument on bad options or too few
/// measurements.
ComparisonResult runComparison(const kinematics::RobotModel& model,
                               const MeasurementSet& measurements,
                               const ProtocolOptions& options,
                               const kinematics::ParamVector* x_true = nullptr);

}  // namespace smoothsim::calibration

#pragma once
// Solving an IdentificationProblem with a robust (Huber) loss: any of the six identifiers of
// identifier.hpp inside an iteratively reweighted least-squares loop (IRLS, the weights are the
// problem's per-measurement weights). Without a Huber threshold it is one plain solve().

#include "calibration/identifier.hpp"
#include "calibration/problem.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace smoothsim::calibration {

struct TrackerSolveOptions {
  IdentifierOptions identifier = IlmOptions{};  ///< the method and its options (identifier.hpp)
  double huber_threshold_m = 0.0;  ///< Huber k [m]; 0 = plain least squares; ≥ 0 (typical:
                                   ///< 2–3× the expected residual RMS, Huber 1964: 1.345σ)
  int max_irls_iterations = 20;    ///< reweighting rounds, ≥ 1
  double irls_weight_tolerance = 1e-4;  ///< stop when no weight changes by more than this, > 0
  bool IsValid(std::string* error) const;
};

/// A down-weighted training measurement (weight < 1 at the end).
struct Outlier {
  int index = 0;          ///< into problem.train()
  double error_m = 0.0;   ///< ‖prediction − measurement‖ at the solution [m]
  double weight = 1.0;    ///< final Huber weight
};

struct TrackerSolveSummary {
  Summary summary;                    ///< the last identifier run (records, termination, time)
  int irls_iterations = 0;            ///< 1 without Huber
  double time_s = 0.0;                ///< total wall time
  std::vector<Outlier> outliers;      ///< sorted by decreasing error
};

/// Minimises Σ w_i‖e_i‖² (w = Huber weights, recomputed from the errors after each solve) from
/// the start x (usually 0); every IRLS round restarts the identifier from the previous solution.
/// Sets the problem's weights (they stay set on return).
TrackerSolveSummary solveTracker(const TrackerSolveOptions& options, IdentificationProblem& problem,
                                 Eigen::VectorXd* x);

}  // namespace smoothsim::calibration

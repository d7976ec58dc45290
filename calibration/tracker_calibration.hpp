#pragma once
// The whole tracker calibration as one call (what `smoothsim calibrate` runs): initial frame
// registration on the nominal kinematics (registration.hpp), then the joint identification of
// frames, robot errors and the chosen non-geometric terms, and K-fold cross-validation of it.
//
// Every data set (one or several reflectors, any term set, with or without the Huber loss) is one
// IdentificationProblem (problem.hpp) solved by the chosen identifier of identifier.hpp, inside
// IRLS for the Huber loss (tracker_solver.hpp).

#include "calibration/identifier.hpp"
#include "calibration/registration.hpp"
#include "calibration/tracker_model.hpp"
#include "calibration/problem.hpp"
#include "calibration/tracker_solver.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace smoothsim::calibration {

enum class TermSet {
  kFrames,                   ///< tracker_T_base and reflectors only, nominal DH
  kGeometric,                ///< frames + DH errors (+ Hayati β), reduced to the identifiable set
  kGeometricCompliance,      ///< + gravity compliance of J2/J3
  kGeometricComplianceGain,  ///< + joint transmission-ratio errors
};

/// "frames", "geometric", "geometric+compliance", "geometric+compliance+gain"; the parser throws
/// std::invalid_argument listing them.
const char* toString(TermSet terms);
TermSet termSetByName(const std::string& name);

struct TrackerCalibrationOptions {
  std::string method = "CILM";  ///< identifier name as identifier.hpp methodNames()
  TermSet terms = TermSet::kGeometric;
  double huber_threshold_m = 0.0;  ///< Huber k [m], 0 = least squares, ≥ 0
  std::uint64_t seed = 1;          ///< for the stochastic identifiers
  int max_iterations = 0;          ///< identifier iterations; 0 = the method's default, ≥ 0
                                   ///< (GA-MSAA keeps its GA share, EKF-QIBAS ≥ 2 needed)
  RegistrationOptions registration;
  ProblemOptions problem;
  bool IsValid(std::string* error) const;
};

struct TrackerCalibrationResult {
  RegistrationSummary registration;
  TrackerModel model;                    ///< the identified model
  Summary summary;                       ///< of the identifier (per-iteration records)
  IdentifiabilityReport identifiability;
  std::vector<std::string> free_parameters;  ///< names, units in the name
  Eigen::VectorXd x;                     ///< identified free vector (paper sign)
  int irls_iterations = 0;
  std::vector<Outlier> outliers;         ///< indices into the training set
  std::vector<double> train_errors_m;    ///< per training measurement at the solution
  double time_s = 0.0;                   ///< registration + identification
};

/// The identification problem calibrateTracker solves: start = `nominal` with the registered
/// tracker_T_base and reflector centres (base at the chain's identity, tool = reflector 0), mask =
/// the DH groups of `terms` plus base and reflectors, non-geometric candidates of `terms`.
/// Throws as the IdentificationProblem constructor (and on a registration without reflectors).
IdentificationProblem trackerProblem(const kinematics::RobotModel& nominal,
                                     const RegistrationSummary& registration,
                                     const MeasurementSet& train, const MeasurementSet& test,
                                     TermSet terms, const ProblemOptions& options = {});

/// Registers, builds the problem, solves. `test` (may be empty) is tracked per iteration.
/// Throws std::invalid_argument on invalid options, unknown methods, or too few measurements
/// (fewer than the free parameters).
TrackerCalibrationResult calibrateTracker(const kinematics::RobotModel& nominal,
                                          const MeasurementSet& train, const MeasurementSet& test,
                                          const TrackerCalibrationOptions& options);

struct CrossValidation {
  int folds = 0;
  std::vector<double> fold_test_rmse_m;  ///< per fold
  std::vector<double> fold_time_s;       ///< calibration time per fold
  std::vector<double> test_errors_m;     ///< every measurement once, as a held-out point
  double rmse_m = 0.0, mean_m = 0.0, max_m = 0.0;  ///< pooled over all held-out points
  double mean_fold_rmse_m = 0.0, std_fold_rmse_m = 0.0;
};

/// K-fold cross-validation over poses: measurements with identical joint angles (the reflectors
/// of one pose) always fall in the same fold; the poses are shuffled with `fold_seed`. Each fold
/// is calibrated from scratch (registration included) on the other K − 1. 2 ≤ K ≤ poses.
CrossValidation crossValidateTracker(const kinematics::RobotModel& nominal,
                                     const MeasurementSet& measurements,
                                     const TrackerCalibrationOptions& options, int folds,
                                     std::uint64_t fold_seed);

/// Fold index (0..K−1) of every measurement, as crossValidateTracker uses it.
std::vector<int> poseFolds(const MeasurementSet& measurements, int folds, std::uint64_t fold_seed);

}  // namespace smoothsim::calibration

#pragma once
// The files of `smoothsim experiment calibration` (paper §3.2, Fig 4–6, Table 4) besides its
// JSON: calibration.h5 (settings, true and identified parameters per case, identifiability,
// per-point test errors, convergence curves) and the figures (RMSE/Mean/Max/time bars,
// convergence curves and per-point errors of case 1), each as PNG, SVG and CSV.

#include <cstdint>
#include <filesystem>
#include <string>

#include "calibration/problem.hpp"
#include "calibration/protocol.hpp"
#include "calibration/scenario.hpp"

namespace smoothsim::experiments {

/// What the comparison ran with (written as attributes of calibration.h5).
struct CalibrationRunSettings {
  std::string scenario;             ///< scenario name (paper_tx200, geometric_only)
  std::uint64_t scenario_seed = 0;  ///< seed of the scenario (true robot, tracker data)
  std::uint64_t seed = 0;           ///< seed of the case draws and the stochastic identifiers
  int cases = 0;                    ///< protocol cases
  int samples_per_case = 0;         ///< samples per case (80/20 split)
};

/// A parameter value in display units: mm for a length (`length`), deg for an angle.
double displayValue(double value, bool length);

/// DIR/rmse_bars, mean_bars, max_bars, time_bars, convergence_train, convergence_test (case 1)
/// and point_errors, each as .png, .svg and .csv (metrology/io/plot.hpp writeBarChart/LinePlot).
void writeCalibrationFigures(const std::filesystem::path& dir,
                             const calibration::ComparisonResult& result);

/// calibration.h5 at `file`, atomically; parameters in display units (displayValue).
void writeCalibrationH5(const std::filesystem::path& file,
                        const CalibrationRunSettings& settings,
                        const calibration::PaperScenario& scenario,
                        const calibration::ComparisonResult& result,
                        const calibration::CalibrationProblem& reference);

}  // namespace smoothsim::experiments

#pragma once
// Table 4 of the paper (§3.2): per free parameter, the mean and std over the protocol's cases of
// one method's identified value, beside the true identifiable combination and the recovery error.

#include <cstddef>
#include <string>
#include <vector>

#include "calibration/problem.hpp"
#include "calibration/protocol.hpp"

namespace smoothsim::experiments {

struct ParameterRow {
  std::string name;
  bool length = false;  ///< a length [m] (else an angle [rad])
  double truth = 0, mean = 0, std = 0, error_mean = 0, error_rms = 0;  ///< SI
};

/// The rows of method `method` (index into r.methods) over the cases whose free parameter set is
/// the first case's (the cases share the mask on samples of one workspace); std is the sample
/// std (0 for one case). `reference` says which parameters are lengths.
std::vector<ParameterRow> parameterTable(const calibration::ComparisonResult& r, std::size_t method,
                                         const calibration::CalibrationProblem& reference);

}  // namespace smoothsim::experiments

// `[calibration] second_smr_mm` through the experiments' own wiring (prepareExperiment →
// executeGroup, issue 15 item 4): with one reflector on the tool axis Δa5/Δθ5 and Δd5/Δα5 are
// collinear and merge, and the compensated tool axis tilts more than BC's; a second reflector
// 100 mm up the axis frees the two offsets and brings the compensated tilt over the Exp I part
// below 0.3 mrad.

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "calibration/problem.hpp"
#include "experiments/lib/pipeline.hpp"
#include "kinematics/parameters.hpp"

namespace {

namespace ex = smoothsim::experiments;
namespace calib = smoothsim::calibration;
namespace param = smoothsim::kinematics::param;

const std::string kExp1 = std::string(SMOOTHSIM_TEST_DATA_DIR) + "/../../experiments/configs/exp1.toml";

/// Δa5 and Δd5 (the offsets a reflector on axis 6 cannot tell from Δθ5, Δα5): their status.
std::vector<calib::ParameterStatus> wristOffsets(const calib::IdentificationProblem& problem) {
  std::vector<calib::ParameterStatus> out;
  for (const calib::ParameterReport& p : problem.identifiability().parameters) {
    if (p.index == param::kA + 4 || p.index == param::kD + 4) out.push_back(p.status);
  }
  return out;
}

}  // namespace

TEST_CASE("a second reflector 100 mm up the tool frees Δa5, Δd5 and brings the compensated "
          "tilt over the Exp I part below 0.3 mrad", "[e2e]") {
  ex::ExperimentConfig config = ex::loadExperimentConfig(kExp1);
  // The x raster over the part: path errors do not depend on the number of passes, and the
  // raster turns between passes (the true geometric model's own tilt differs between them).
  config.removal.path.passes = 1;
  ex::RunOptions run;
  run.quick = true;  // coarser dwell step: fewer points, the same part
  const std::size_t m5 = 3;
  REQUIRE(config.groups.at(m5).method == "CILM");

  const ex::ExperimentSetup one = ex::prepareExperiment(config, run);
  config.second_smr_mm = 100;
  const ex::ExperimentSetup two = ex::prepareExperiment(config, run);
  CHECK(two.problem->numParameters() == one.problem->numParameters() + 2);
  using S = calib::ParameterStatus;
  CHECK(wristOffsets(*one.problem) == std::vector<S>{S::kMerged, S::kMerged});
  CHECK(wristOffsets(*two.problem) == std::vector<S>{S::kFree, S::kFree});

  const ex::GroupResult bc = ex::executeGroup(one, 0);
  const ex::GroupResult m5_one = ex::executeGroup(one, m5);
  const ex::GroupResult m5_two = ex::executeGroup(two, m5);
  INFO("tilt rms over the part [mrad]: BC " << bc.path_errors.tilt_rms_rad * 1e3 << ", M5 one "
       "reflector " << m5_one.path_errors.tilt_rms_rad * 1e3 << ", two reflectors "
       << m5_two.path_errors.tilt_rms_rad * 1e3);
  CHECK(m5_one.path_errors.tilt_rms_rad > bc.path_errors.tilt_rms_rad);
  CHECK(m5_two.path_errors.tilt_rms_rad < 0.3e-3);
  CHECK(m5_two.path_errors.position_rms_m < bc.path_errors.position_rms_m);
}

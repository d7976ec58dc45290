// runExperiments (experiments/lib/run_experiments.cpp) on threads: two small experiments with a
// BC and a compensated group, under both height references and with the error budget, give on
// two and three threads exactly (bit for bit) what one thread gives, in the same order; and a
// failing experiment fails the run with the message one thread gives.

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/lib/pipeline.hpp"
#include "tests/experiments/lib/small_case.hpp"
#include "toolpath/error_budget.hpp"

namespace {

using namespace smoothsim::experiments;
namespace tp = smoothsim::toolpath;
using smoothsim::experiments::test::smallCase;

/// smallCase with its first two groups (BC, CILM) and its own seeds.
ExperimentConfig twoGroups(std::uint64_t scenario_seed) {
  ExperimentConfig c = loadExperimentConfig(std::string(SMOOTHSIM_TEST_DATA_DIR) +
                                            "/../../experiments/configs/exp3.toml");
  const ExperimentConfig small = smallCase();
  c.groups.resize(2);
  c.calibration_poses = small.calibration_poses;
  c.removal.surface.spacing_m = small.removal.surface.spacing_m;
  c.removal.path = small.removal.path;
  c.removal.options.engine.fft_measure = false;
  for (auto& [reference, options] : c.removal_fitted) options.engine.fft_measure = false;
  c.scenario_seed = scenario_seed;
  return c;
}

bool sameSurface(const smoothsim::metrology::Surface& a, const smoothsim::metrology::Surface& b) {
  return a.height_m.rows() == b.height_m.rows() && a.height_m.cols() == b.height_m.cols() &&
         (a.height_m.array() == b.height_m.array()).all() && (a.valid == b.valid).all();
}

}  // namespace

TEST_CASE("runExperiments: threads give one thread's results bit for bit", "[parallel]") {
  const std::vector<ExperimentConfig> configs{twoGroups(7), twoGroups(8)};
  RunOptions run;
  run.budget = true;
  const std::vector<tp::HeightReference> both{tp::HeightReference::kNominal,
                                              tp::HeightReference::kTouchOff};
  const std::vector<ExperimentResult> one = runExperiments(configs, run, both, 1);
  REQUIRE(one.size() == 4);  // config-major, reference-minor
  CHECK(one[0].config.height_reference == tp::HeightReference::kNominal);
  CHECK(one[1].config.height_reference == tp::HeightReference::kTouchOff);
  CHECK(one[2].scenario_seed == 8);
  for (const int threads : {2, 3}) {
    INFO(threads << " threads");
    const std::vector<ExperimentResult> many = runExperiments(configs, run, both, threads);
    REQUIRE(many.size() == one.size());
    for (std::size_t r = 0; r < one.size(); ++r) {
      CHECK(many[r].config.height_reference == one[r].config.height_reference);
      CHECK(many[r].calibration_bc_rmse_m == one[r].calibration_bc_rmse_m);
      REQUIRE(many[r].groups.size() == 2);
      for (std::size_t g = 0; g < 2; ++g) {
        const GroupResult& a = one[r].groups[g];
        const GroupResult& b = many[r].groups[g];
        INFO("result " << r << " group " << a.config.name);
        CHECK(b.config.name == a.config.name);
        CHECK(b.calibration_test_rmse_m == a.calibration_test_rmse_m);
        CHECK(b.path_errors.en_mean_m == a.path_errors.en_mean_m);
        CHECK(b.path_errors.tilt_rms_rad == a.path_errors.tilt_rms_rad);
        CHECK(sameSurface(b.initial, a.initial));
        CHECK(sameSurface(b.final_surface, a.final_surface));
        CHECK(b.final_eval.statistics.pv_m == a.final_eval.statistics.pv_m);
        CHECK(b.final_eval.statistics.rms_m == a.final_eval.statistics.rms_m);
        REQUIRE(a.final_eval.psd);
        REQUIRE(b.final_eval.psd);
        CHECK((b.final_eval.psd->psd_m2m.array() == a.final_eval.psd->psd_m2m.array()).all());
        REQUIRE(b.budget.size() == tp::budgetVariants().size());
        for (std::size_t v = 0; v < b.budget.size(); ++v) {
          CHECK(b.budget[v].variant == std::string(tp::budgetVariants()[v].name));
          CHECK(b.budget[v].variant == a.budget[v].variant);
          CHECK(b.budget[v].final_rms_m == a.budget[v].final_rms_m);
          CHECK(b.budget[v].final_pv_m == a.budget[v].final_pv_m);
        }
        CHECK(b.time_s > 0.0);
      }
    }
  }
  // The compensated group really differs from BC (the comparison above is not of equal parts).
  CHECK(one[0].groups[1].path_errors.en_mean_m != one[0].groups[0].path_errors.en_mean_m);
}

TEST_CASE("runExperiments: a failing experiment fails the run as on one thread", "[parallel]") {
  std::vector<ExperimentConfig> configs{twoGroups(7), twoGroups(8)};
  configs[1].part.position_mm = {3000.0, 0.0, 600.0};  // out of the robot's reach
  std::string one_thread;
  try {
    runExperiments(configs, {}, {}, 1);
  } catch (const std::invalid_argument& e) {
    one_thread = e.what();
  }
  REQUIRE_THAT(one_thread, Catch::Matchers::Contains("out of reach"));
  CHECK_THROWS_WITH(runExperiments(configs, {}, {}, 2), one_thread);
}

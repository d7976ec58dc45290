// Realisations of `experiment run --realisations N` (experiments/lib/realisations.hpp) through
// the sweep runner with the file store (experiments/io/realisation_store.hpp): seeds derived
// from the base seed (never wrapping), the statistics against closed forms, realisation 0 = the
// plain run, records independent of the thread count, and a rerun into the same folder reuses
// the stored realisations of the same inputs.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "experiments/io/realisation_store.hpp"
#include "experiments/lib/realisations.hpp"
#include "experiments/lib/simulate_config.hpp"

namespace {

namespace fs = std::filesystem;
namespace ex = smoothsim::experiments;
using nlohmann::json;

const fs::path kConfigs = fs::path(SMOOTHSIM_TEST_DATA_DIR) / "../../experiments/configs";

ex::RealisationPlan planOf(const std::string& experiment, int n) {
  ex::RealisationPlan plan;
  const std::string path = (kConfigs / experiment).string();
  plan.configs.push_back(ex::loadExperimentConfig(path));
  plan.config_texts.push_back(ex::readConfigText(path));
  plan.run.quick = true;
  plan.realisations = n;
  return plan;
}

/// The record without its timing (the only field that differs between runs).
json untimed(json record) {
  record.erase("time_s");
  return record;
}

}  // namespace

TEST_CASE("realisation seeds: 0 is the plain run, r >= 1 derived from the base seed, no wrap") {
  ex::RealisationPlan plan = planOf("exp3.toml", 3);
  CHECK_FALSE(ex::realisationRunOptions(plan, 0, 0).seed.has_value());
  const std::uint64_t base = plan.configs[0].scenario_seed;
  CHECK(*ex::realisationRunOptions(plan, 0, 2).seed == base + 2 * ex::kRealisationSeedStride);
  CHECK(ex::realisationCaseId(plan, 2) == "expIII-r002");
  CHECK(ex::realisationInputsHash(plan, 1) != ex::realisationInputsHash(plan, 2));
  plan.run.seed = 7;
  CHECK(*ex::realisationRunOptions(plan, 0, 0).seed == 7);
  CHECK(*ex::realisationRunOptions(plan, 0, 1).seed == 7 + ex::kRealisationSeedStride);
  plan.run.seed = std::numeric_limits<std::uint64_t>::max() - 1500;
  CHECK_NOTHROW(ex::realisationRunOptions(plan, 0, 1));
  CHECK_THROWS_WITH(ex::realisationRunOptions(plan, 0, 2),
                    Catch::Contains("realisation 2 of Experiment III") &&
                        Catch::Contains("exceeds the largest seed"));
}

TEST_CASE("realisation statistics: reductions within each realisation, t-interval, paper inside") {
  ex::RealisationPlan plan = planOf("exp3.toml", 2);
  // Two realisations: BC 60 / 40 nm rms, CILM 45 / 36 nm → reductions 0.25 and 0.10.
  auto record = [](double bc, double cilm) {
    return json{{"scenario_seed", 1},
                {"groups",
                 {{{"final_rms_nm", bc}, {"final_pv_nm", 10 * bc}},
                  {{"final_rms_nm", cilm}, {"final_pv_nm", 10 * cilm}}}}};
  };
  const std::vector<json> blocks = ex::realisationStatistics(plan, {record(60, 45), record(40, 36)});
  REQUIRE(blocks.size() == 1);
  const json& g = blocks[0]["groups"][1];
  CHECK(g["final_rms_reduction_vs_bc_values"] == json({0.25, 0.1}));
  CHECK(g["final_rms_reduction_vs_bc_mean"].get<double>() == Approx(0.175));
  const double s = 0.15 / std::sqrt(2.0);  // sample std of {0.25, 0.10}
  CHECK(g["final_rms_reduction_vs_bc_std"].get<double>() == Approx(s));
  // t(0.975, 1) = 12.7062047: the half-width of the mean's interval is t·s/√2.
  CHECK(g["final_rms_reduction_vs_bc_ci95_high"].get<double>() ==
        Approx(0.175 + 12.7062047 * s / std::sqrt(2.0)));
  const double paper = (63.304 - 56.826) / 63.304;  // Exp III's published rms reduction
  CHECK(g["paper_final_rms_reduction_vs_bc"].get<double>() == Approx(paper));
  CHECK(g["paper_final_rms_reduction_vs_bc_in_ci95"].get<bool>());
  CHECK(g["final_rms_nm_mean"].get<double>() == Approx(40.5));
  CHECK_FALSE(blocks[0]["groups"][0].contains("final_rms_reduction_vs_bc_mean"));  // BC itself
}

TEST_CASE("realisations: realisation 0 is the plain run, records independent of the thread "
          "count, a rerun reuses the stored ones", "[e2e]") {
  const fs::path dir =
      fs::temp_directory_path() / ("smoothsim_realisations_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ex::MpiSession mpi;  // not under mpirun: one process of rank 0
  ex::SweepRunOptions one_thread;

  ex::RealisationPlan two = planOf("exp3.toml", 2);
  const ex::RealisationRun first = ex::runRealisations(two, ex::realisationStore(two, dir), one_thread, mpi);
  REQUIRE(first.records.size() == 2);
  CHECK(first.reused == 0);
  const ex::ExperimentResult plain = ex::runExperiment(two.configs[0], two.run);
  CHECK(untimed(first.records[0]) == untimed(ex::realisationRecord(two, 0, plain)));
  CHECK((first.plain.at(0).groups.at(1).final_surface.height_m ==
         plain.groups.at(1).final_surface.height_m).all());
  CHECK(first.records[1]["scenario_seed"] == two.configs[0].scenario_seed + ex::kRealisationSeedStride);
  CHECK(first.records[1]["groups"][0]["final_rms_nm"] != first.records[0]["groups"][0]["final_rms_nm"]);
  CHECK(fs::exists(dir / "realisations" / "expIII-r001.json"));

  // Three realisations on two threads into the same folder: r1 comes from the store, r0 (the
  // plain run, always computed) and r2 are computed; r0 on two threads = r0 on one.
  ex::RealisationPlan three = planOf("exp3.toml", 3);
  ex::SweepRunOptions two_threads;
  two_threads.threads = 2;
  const ex::RealisationRun second =
      ex::runRealisations(three, ex::realisationStore(three, dir), two_threads, mpi);
  CHECK(second.reused == 1);
  CHECK(untimed(second.records[0]) == untimed(first.records[0]));
  CHECK(untimed(second.records[1]) == untimed(first.records[1]));
  CHECK(second.records[2]["scenario_seed"] ==
        three.configs[0].scenario_seed + 2 * ex::kRealisationSeedStride);

  // A stored file that is not the case's record is an error naming it.
  std::ofstream(dir / "realisations" / "expIII-r001.json") << "{\"case_id\": \"expIII-r009\"}";
  CHECK_THROWS_WITH(ex::runRealisations(three, ex::realisationStore(three, dir), one_thread, mpi),
                    Catch::Contains("expIII-r001.json: not the record of realisation expIII-r001"));
  fs::remove_all(dir);
}

// summary.json under several height references and with the error budget (experiments/io/
// summary.hpp, experiments/lib/budget.hpp) on a small case: every group under each reference,
// labelled, each reference's reductions against its own BC, and the nominal entry identical to
// a plain run's.

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "experiments/io/budget_report.hpp"
#include "experiments/io/summary.hpp"
#include "tests/experiments/lib/small_case.hpp"

namespace {

using namespace smoothsim::experiments;
namespace tp = smoothsim::toolpath;

/// The entry without timing fields (they differ between two runs).
nlohmann::json withoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("time_s");
    j.erase("removal_time_s");
    for (auto& [k, v] : j.items()) v = withoutTimes(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = withoutTimes(v);
  }
  return j;
}

}  // namespace

TEST_CASE("summary: both references and the budget; the nominal entry is a plain run's",
          "[touch_off][budget]") {
  ExperimentConfig config = smoothsim::experiments::test::smallCase();
  GroupConfig truth;
  truth.name = "TRUTH";
  truth.method = "true-geometry";
  truth.surface_seed = 7;
  config.groups.push_back(truth);
  RunOptions run;
  run.budget = true;
  const auto both = runExperimentUnder(
      config, run, {tp::HeightReference::kNominal, tp::HeightReference::kTouchOff});
  const nlohmann::json s = summaryJson(both, false);
  REQUIRE(s["experiments"].size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const nlohmann::json& e = s["experiments"][k];
    const std::string ref = k == 0 ? "nominal" : "touch_off";
    CHECK(e["height_reference"] == ref);
    REQUIRE(e["groups"].size() == 2);
    for (const auto& g : e["groups"]) {
      CHECK(g["height_reference"] == ref);
      CHECK(g.contains("touch_off") == (k == 1));
      for (const char* v : {"ideal", "no_normal_offset", "no_normal_variation", "no_lateral",
                            "no_tilt"}) {
        CHECK(g["budget"][v]["final_rms_nm"].is_number());
        CHECK(g["budget"][v]["final_pv_nm"].is_number());
      }
    }
    CHECK(e["groups"][0]["reduction_vs_bc"]["final_rms"] == 0.0);  // against its own BC
    const auto& split = e["groups"][1]["budget_vs_bc"]["final_rms_nm"];
    CHECK(split["difference"].get<double>() ==
          Approx(e["groups"][0]["final_rms_nm"].get<double>() -
                 e["groups"][1]["final_rms_nm"].get<double>()));
    CHECK(budgetTableHtml(e).find("no_normal_variation") != std::string::npos);
  }
  // The BC touch-off found the robot's normal error at the part centre (mm scale here).
  CHECK(std::abs(s["experiments"][1]["groups"][0]["touch_off"]["normal_error_mm"].get<double>()) >
        0.01);

  RunOptions plain;
  const nlohmann::json alone = summaryJson({runExperiment(config, plain)}, false);
  nlohmann::json nominal = s["experiments"][0];
  for (auto& g : nominal["groups"]) {
    g.erase("budget");
    g.erase("budget_vs_bc");
  }
  CHECK(withoutTimes(nominal) == withoutTimes(alone["experiments"][0]));
  CHECK(budgetTableHtml(alone["experiments"][0]).empty());
}

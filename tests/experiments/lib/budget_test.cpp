// The error budget (experiments/lib/budget.hpp) on a small case through the pipeline: its ideal
// variant is the run with zero path error, taking the components out one after another lands on
// it too, the offset-free variant does not depend on the height reference, and the attribution
// adds up to the BC-vs-group difference.

#include <catch2/catch.hpp>

#include <string>

#include "experiments/lib/budget.hpp"
#include "tests/experiments/lib/small_case.hpp"
#include "toolpath/error_budget.hpp"

namespace {

using namespace smoothsim::experiments;
namespace tp = smoothsim::toolpath;
using smoothsim::experiments::test::maxRelativeDifference;
using smoothsim::experiments::test::smallCase;

const BudgetOutcome& outcome(const GroupResult& g, const std::string& variant) {
  for (const BudgetOutcome& o : g.budget) {
    if (o.variant == variant) return o;
  }
  FAIL("no budget variant " << variant);
  return g.budget.front();
}

}  // namespace

TEST_CASE("budget: ideal = zero path error = every component removed; offset-free variant "
          "independent of the height reference", "[budget]") {
  const ExperimentSetup setup = prepareExperiment(smallCase(), {});
  const auto& options = setup.config.removal.options;
  GroupResult bc = executeGroup(setup, 0);
  REQUIRE(bc.path_errors.en_std_m > 1e-6);  // the scenario's robot: every component present
  REQUIRE(bc.path_errors.tilt_rms_rad > 1e-5);
  smoothGroup(setup, options, &bc);
  runBudget(setup, options, &bc);
  REQUIRE(bc.budget.size() == tp::budgetVariants().size());

  GroupResult zero;
  zero.config = bc.config;
  zero.errors.assign(setup.path.points.size(), tp::PathError{});
  smoothGroup(setup, options, &zero);
  CHECK(outcome(bc, "ideal").final_rms_m == zero.final_eval.statistics.rms_m);
  CHECK(outcome(bc, "ideal").final_pv_m == zero.final_eval.statistics.pv_m);

  // One component after the other (offset, variation, lateral, tilt) leaves no error either.
  tp::Execution stripped = bc.execution;
  for (const tp::BudgetVariant& v : tp::budgetVariants()) {
    if (v.name != "ideal") stripped = tp::withoutComponents(bc.path, stripped, v.removed);
  }
  GroupResult one_by_one;
  one_by_one.config = bc.config;
  one_by_one.errors = pathErrors(stripped);
  smoothGroup(setup, options, &one_by_one);
  CHECK(maxRelativeDifference(one_by_one.final_surface, zero.final_surface) < 1e-12);
  // ... and each single component does change the part (the variants are not all the ideal).
  for (const BudgetOutcome& o : bc.budget) {
    INFO(o.variant);
    if (o.variant != "ideal") CHECK(o.final_rms_m != outcome(bc, "ideal").final_rms_m);
  }

  // A touch-off shifts e_n by a constant: without the offset both references are the same path.
  GroupResult touched = referencedGroup(setup, bc, tp::HeightReference::kTouchOff);
  smoothGroup(setup, options, &touched);
  runBudget(setup, options, &touched);
  CHECK(outcome(touched, "no_normal_offset").final_rms_m ==
        Approx(outcome(bc, "no_normal_offset").final_rms_m).epsilon(1e-9));
  CHECK(outcome(touched, "no_normal_variation").final_rms_m !=
        outcome(bc, "no_normal_variation").final_rms_m);

  // The split of BC − group adds up (part + components + interaction).
  for (const auto statistic : {BudgetStatistic::kPv, BudgetStatistic::kRms}) {
    const BudgetAttribution a = attributeDifference(bc, touched, statistic);
    double sum = a.part_m + a.interaction_m;
    for (const auto& [name, value] : a.components_m) sum += value;
    CHECK(a.components_m.size() == 4);
    CHECK(a.part_m == 0.0);  // the same part under both references
    CHECK(sum == Approx(a.difference_m).margin(1e-15));
  }
  GroupResult no_budget = bc;
  no_budget.budget.clear();
  CHECK_THROWS_AS(attributeDifference(no_budget, bc, BudgetStatistic::kRms), std::invalid_argument);
}

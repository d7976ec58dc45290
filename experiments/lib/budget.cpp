#include "experiments/lib/budget.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "toolpath/error_budget.hpp"

namespace smoothsim::experiments {
namespace {

double statisticOf(double pv_m, double rms_m, BudgetStatistic s) {
  return s == BudgetStatistic::kPv ? pv_m : rms_m;
}

double variantStatistic(const GroupResult& g, const std::string& variant, BudgetStatistic s) {
  for (const BudgetOutcome& o : g.budget) {
    if (o.variant == variant) return statisticOf(o.final_pv_m, o.final_rms_m, s);
  }
  throw std::invalid_argument(
      fmt::format("error budget: group {} has no variant '{}' (run with the budget)",
                  g.config.name, variant));
}

/// d_k(X) per component (variant "no_<k>"), and I(X).
std::pair<std::vector<std::pair<std::string, double>>, double> effects(const GroupResult& g,
                                                                      BudgetStatistic s) {
  const double full = statisticOf(g.final_eval.statistics.pv_m, g.final_eval.statistics.rms_m, s);
  double rest = full - variantStatistic(g, "ideal", s);
  std::vector<std::pair<std::string, double>> d;
  for (const toolpath::BudgetVariant& v : toolpath::budgetVariants()) {
    if (v.name == "ideal") continue;
    const std::string name(v.name);
    d.emplace_back(name.substr(3), full - variantStatistic(g, name, s));  // "no_" + component
    rest -= d.back().second;
  }
  return {d, rest};
}

}  // namespace

BudgetOutcome budgetOutcome(const ExperimentSetup& setup, const removal::SimulationOptions& options,
                            const GroupResult& group, const toolpath::BudgetVariant& v,
                            const ProgressFn& progress) {
  if (progress) {
    progress(fmt::format("Experiment {} group {}: error budget, {}", setup.config.id,
                         group.config.name, v.name));
  }
  GroupResult variant;
  variant.config = group.config;
  variant.errors = pathErrors(toolpath::withoutComponents(group.path, group.execution, v.removed));
  smoothGroup(setup, options, &variant);
  return {std::string(v.name), variant.final_eval.statistics.pv_m,
          variant.final_eval.statistics.rms_m};
}

void runBudget(const ExperimentSetup& setup, const removal::SimulationOptions& options,
               GroupResult* group, const ProgressFn& progress) {
  group->budget.clear();
  for (const toolpath::BudgetVariant& v : toolpath::budgetVariants()) {
    group->budget.push_back(budgetOutcome(setup, options, *group, v, progress));
  }
}

BudgetAttribution attributeDifference(const GroupResult& bc, const GroupResult& group,
                                      BudgetStatistic statistic) {
  BudgetAttribution a;
  const auto s = [&](const GroupResult& g) {
    return statisticOf(g.final_eval.statistics.pv_m, g.final_eval.statistics.rms_m, statistic);
  };
  a.difference_m = s(bc) - s(group);
  a.part_m = variantStatistic(bc, "ideal", statistic) - variantStatistic(group, "ideal", statistic);
  const auto [d_bc, i_bc] = effects(bc, statistic);
  const auto [d_g, i_g] = effects(group, statistic);
  for (std::size_t k = 0; k < d_bc.size(); ++k) {
    a.components_m.emplace_back(d_bc[k].first, d_bc[k].second - d_g[k].second);
  }
  a.interaction_m = i_bc - i_g;
  return a;
}

}  // namespace smoothsim::experiments

#pragma once
// The error budget of a group (issue 15 item 2, `experiment run --budget`): its removal rerun
// with one component of its path error taken out at a time (toolpath/error_budget.hpp: the
// constant normal offset, the normal variation, the lateral errors, the tilt) and with none left
// (ideal), and how the BC-vs-compensated difference of a final statistic splits over them.
//
// Attribution of a final statistic S (PV or rms) between BC and a group G:
//   effect of component k on a group X:   d_k(X) = S(X) − S(X without k)
//   interaction of X:                      I(X) = [S(X) − S_ideal(X)] − Σ_k d_k(X)
//   S(BC) − S(G) = [S_ideal(BC) − S_ideal(G)]          (part: each group is its own part)
//                + Σ_k [d_k(BC) − d_k(G)]               (what component k explains)
//                + [I(BC) − I(G)]                        (interactions: the residual of the sum)
// The identity holds exactly by construction; the interaction term is what one-at-a-time
// removal cannot assign to a single component (e.g. a normal offset that matters only together
// with the tilt that unloads one side of the pad).

#include <string>
#include <vector>

#include "experiments/lib/pipeline.hpp"
#include "toolpath/error_budget.hpp"

namespace smoothsim::experiments {

/// The removal of `group` (executed, under its height reference) rerun with `options` and the
/// components `variant` removes taken out of its path error, through smoothGroup() (the group's
/// own part and path): its final statistics. Independent of the group's own smoothing (only its
/// execution is read), so the variants of every group may run on threads (runExperiments).
BudgetOutcome budgetOutcome(const ExperimentSetup& setup, const removal::SimulationOptions& options,
                            const GroupResult& group, const toolpath::BudgetVariant& variant,
                            const ProgressFn& progress = {});

/// budgetOutcome() for every toolpath::budgetVariants() variant, one after another: fills
/// group->budget in the variants' order.
void runBudget(const ExperimentSetup& setup, const removal::SimulationOptions& options,
               GroupResult* group, const ProgressFn& progress = {});

/// Which final statistic an attribution splits.
enum class BudgetStatistic { kPv, kRms };

struct BudgetAttribution {
  double difference_m = 0.0;   ///< S(BC) − S(G)
  double part_m = 0.0;         ///< S_ideal(BC) − S_ideal(G)
  /// (component, d_k(BC) − d_k(G)) for normal_offset, normal_variation, lateral, tilt
  std::vector<std::pair<std::string, double>> components_m;
  double interaction_m = 0.0;  ///< I(BC) − I(G)
};

/// The split of S(bc) − S(group) (header comment). Throws std::invalid_argument when either has
/// no budget (runBudget not run).
BudgetAttribution attributeDifference(const GroupResult& bc, const GroupResult& group,
                                      BudgetStatistic statistic);

}  // namespace smoothsim::experiments

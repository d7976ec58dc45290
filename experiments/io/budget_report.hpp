#pragma once
// The error-budget table of one experiment in the report (experiments/lib/budget.hpp), from its
// summary.json entry.

#include <string>

#include <nlohmann/json.hpp>

namespace smoothsim::experiments {

/// HTML: per group the final rms of the full run and of each budget variant, and for each
/// compensated group how BC − group splits (part, each component, interaction); "" when the
/// experiment ran without the budget.
std::string budgetTableHtml(const nlohmann::json& experiment);

}  // namespace smoothsim::experiments

#include "experiments/io/budget_report.hpp"

#include <fmt/format.h>

#include "toolpath/error_budget.hpp"

namespace smoothsim::experiments {
namespace {

using nlohmann::json;

std::string nm(const json& v) { return v.is_number() ? fmt::format("{:.3f}", v.get<double>()) : "–"; }

}  // namespace

std::string budgetTableHtml(const json& experiment) {
  const json& groups = experiment["groups"];
  if (groups.empty() || !groups.front().contains("budget")) return "";
  const std::vector<std::string> components{"normal_offset", "normal_variation", "lateral", "tilt"};
  std::string h = "<h3>Error budget (final rms nm)</h3>\n<table><tr><th>group</th><th>full</th>";
  for (const toolpath::BudgetVariant& v : toolpath::budgetVariants()) {
    h += fmt::format("<th>{}</th>", v.name);
  }
  h += "<th>BC − group</th><th>part</th>";
  for (const std::string& c : components) h += fmt::format("<th>{} explains</th>", c);
  h += "<th>interaction</th></tr>\n";
  for (const json& g : groups) {
    h += fmt::format("<tr><td class=l>{}</td><td>{}</td>", g["name"].get<std::string>(),
                     nm(g["final_rms_nm"]));
    for (const toolpath::BudgetVariant& v : toolpath::budgetVariants()) {
      h += fmt::format("<td>{}</td>", nm(g["budget"][std::string(v.name)]["final_rms_nm"]));
    }
    const json split = g.contains("budget_vs_bc") ? g["budget_vs_bc"]["final_rms_nm"] : json();
    h += fmt::format("<td>{}</td><td>{}</td>", nm(split.is_object() ? split["difference"] : json()),
                     nm(split.is_object() ? split["part"] : json()));
    for (const std::string& c : components) {
      h += fmt::format("<td>{}</td>", nm(split.is_object() ? split[c] : json()));
    }
    h += fmt::format("<td>{}</td></tr>\n", nm(split.is_object() ? split["interaction"] : json()));
  }
  h += "</table><p>Each variant reruns the group's removal on its own part with one component of "
       "its path error removed (no_normal_offset: e_n minus its mean over the part; "
       "no_normal_variation: e_n = its mean; no_lateral; no_tilt; ideal: none left). d_k = full − "
       "no_k is what component k adds to the group's final rms; BC − group = part (ideal BC − "
       "ideal group: the parts differ) + Σ_k [d_k(BC) − d_k(group)] (what k explains) + "
       "interaction (the residual of that sum: what one-at-a-time removal cannot assign).</p>\n";
  return h;
}

}  // namespace smoothsim::experiments

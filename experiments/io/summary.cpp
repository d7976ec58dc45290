#include "experiments/io/summary.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "experiments/lib/config_keys.hpp"
#include "experiments/lib/budget.hpp"
#include "experiments/lib/part_placement.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

using nlohmann::json;

json optional(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
/// A length [m] in mm, or null (not applicable).
json optionalMm(const std::optional<double>& v_m) { return v_m ? json(*v_m * 1e3) : json(nullptr); }

/// (BC − value)/BC, null when either is missing or BC is 0.
json reduction(const json& bc, const json& value) {
  if (!bc.is_number() || !value.is_number() || bc.get<double>() == 0.0) return nullptr;
  return (bc.get<double>() - value.get<double>()) / bc.get<double>();
}

/// groups[].budget: final PV/rms per variant; nothing without a budget.
json budgetJson(const GroupResult& g) {
  json b = json::object();
  for (const BudgetOutcome& o : g.budget) {
    b[o.variant] = {{"final_pv_nm", o.final_pv_m * 1e9}, {"final_rms_nm", o.final_rms_m * 1e9}};
  }
  return b;
}

/// groups[].budget_vs_bc: how each component explains BC − group (experiments/lib/budget.hpp).
json budgetVsBcJson(const GroupResult& bc, const GroupResult& g) {
  json out;
  for (const auto& [key, statistic] : {std::pair{"final_pv_nm", BudgetStatistic::kPv},
                                       std::pair{"final_rms_nm", BudgetStatistic::kRms}}) {
    const BudgetAttribution a = attributeDifference(bc, g, statistic);
    json j = {{"difference", a.difference_m * 1e9}, {"part", a.part_m * 1e9}};
    for (const auto& [component, value] : a.components_m) j[component] = value * 1e9;
    j["interaction"] = a.interaction_m * 1e9;
    out[key] = j;
  }
  return out;
}

}  // namespace

json summaryJson(const std::vector<ExperimentResult>& results, bool quick) {
  json root;
  root["tool"] = fmt::format("smoothsim {} experiment run", kVersion);
  root["git_revision"] = kGitRevision;
  root["fidelity"] = quick ? "quick" : "default";
  root["conventions"] = {
      {"statistics",
       "PV = max − min, rms = standard deviation about the mean (population), over the aperture "
       "pixels of the surface after piston/tilt removal (least squares over all valid pixels) and "
       "the brick-wall FFT band-pass"},
      {"cross_section", "profile through the aperture centre across the whole aperture, of the "
                        "same band-passed surface; PV/rms over its samples"},
      {"path_en_rms_mm", "rms of the normal path error e_n over the dwell points in the clear "
                         "aperture (toolpath::pathErrorStatistics), √(mean of squares)"},
      {"reductions", "(BC − group)/BC of the final PV or rms, against the BC group under the "
                     "same height reference; 'paper' from the paper's values"},
      {"height_reference", "nominal: the part placed by the nominal model (the paper's NC code); "
                           "touch_off: the normal error at the touch-off point taken off every "
                           "dwell point (toolpath/touch_off.hpp)"},
      {"budget", "final PV/rms with one path-error component removed (experiments/lib/budget.hpp); "
                 "budget_vs_bc splits BC − group into part (ideal BC − ideal group), each "
                 "component's d_k(BC) − d_k(group) with d_k = final − final without k, and "
                 "interaction = the residual of that sum"}};
  json experiments = json::array();
  for (const ExperimentResult& r : results) {
    const ExperimentConfig& c = r.config;
    json e;
    e["id"] = c.id;
    e["title"] = c.title;
    e["height_reference"] = toolpath::heightReferenceName(c.height_reference);
    e["config"] = c.path;
    e["time_s"] = r.time_s;
    e["settings_used"] = effectiveSettings(c);  // every key, config units (config_keys.hpp)
    e["fit"] = c.fit;
    e["calibration_bc_test_rmse_mm"] = optionalMm(r.calibration_bc_rmse_m);
    {
      const Eigen::Vector3d t = r.placement.base_T_part.translation() * 1e3;
      const Eigen::Vector3d a = partOrientationDeg(r.placement);
      e["part_placement"] = {{"position_mm", {t.x(), t.y(), t.z()}},
                             {"orientation_xyz_deg", {a.x(), a.y(), a.z()}}};
    }
    e["path_source"] = c.removal.path_file.empty()
                           ? "pattern " + std::get<std::string>(keyValue(*findConfigKey("path.pattern"), c))
                           : c.removal.path_file;
    if (r.start_surface) {
      const removal::MeasuredSurfaceSummary& m = r.start_surface->measured.summary;
      json coefficients = json::array();
      for (const double v : m.removed_coefficients_m) coefficients.push_back(v * 1e9);
      e["start_surface"] = {
          {"file", r.start_surface->file},
          {"format", r.start_surface->format},
          {"map_px", {m.map_nx, m.map_ny}},
          {"map_invalid_px", m.map_invalid},
          {"removed_terms", c.removal.surface_file.remove},
          {"removed_coefficients_nm", coefficients},
          {"resample_method", metrology::resampleMethodName(m.method)},
          {"spacing_ratio", m.spacing_ratio},
          {"part_px", m.part_pixels},
          {"clear_aperture_px", m.aperture_pixels},
          {"filled_px", m.filled_pixels},
          {"filled_in_clear_aperture_px", m.filled_in_aperture}};
    }
    if (c.true_model_file) {  // [robot] true_model (experiments/lib/robot_setup.hpp)
      e["true_model"] = {{"robot", c.true_model_file->robot},
                         {"file", c.true_model_file->path},
                         {"terms", c.true_model_file->term_set}};
    }
    json groups = json::array();
    for (const GroupResult& g : r.groups) {
      json j;
      j["name"] = g.config.name;
      j["method"] = g.config.model_file ? "model" : g.config.method;
      if (g.config.model_file) {  // [[group]] model (experiments/lib/robot_setup.hpp)
        j["model_file"] = g.config.model_file->path;
        j["model_terms"] = g.config.model_file->term_set;
      }
      j["role"] = g.config.baseline() ? "baseline (BC; the fit target)" : "prediction";
      j["surface_seed"] = g.config.surface_seed;
      j["height_reference"] = toolpath::heightReferenceName(g.height_reference);
      if (g.touch_off) {
        j["touch_off"] = {{"xy_mm", {g.touch_off->xy_m.x() * 1e3, g.touch_off->xy_m.y() * 1e3}},
                          {"normal_error_mm", g.touch_off->normal_error_m * 1e3}};
      }
      j["calibration_test_rmse_mm"] = optionalMm(g.calibration_test_rmse_m);
      if (!g.calibration_test_rmse_m) {
        j["calibration_test_rmse_note"] =
            "not applicable: no simulated tracker measurements of this robot to test the model on "
            "(a model file's own fit record holds its RMSE)";
      }
      j["initial_pv_nm"] = g.initial_eval.statistics.pv_m * 1e9;
      j["initial_rms_nm"] = g.initial_eval.statistics.rms_m * 1e9;
      j["final_pv_nm"] = g.final_eval.statistics.pv_m * 1e9;
      j["final_rms_nm"] = g.final_eval.statistics.rms_m * 1e9;
      j["initial_cross_pv_nm"] = g.initial_cross.pv_m * 1e9;
      j["initial_cross_rms_nm"] = g.initial_cross.rms_m * 1e9;
      j["cross_pv_nm"] = g.final_cross.pv_m * 1e9;
      j["cross_rms_nm"] = g.final_cross.rms_m * 1e9;
      const auto& pe = g.path_errors;
      j["path_en_rms_mm"] = pe.en_rms_m * 1e3;
      j["path_en_mean_mm"] = pe.en_mean_m * 1e3;
      j["path_en_std_mm"] = pe.en_std_m * 1e3;
      j["path_et_rms_mm"] = pe.et_rms_m * 1e3;
      j["path_tilt_rms_urad"] = pe.tilt_rms_rad * 1e6;
      j["path_position_rms_mm"] = pe.position_rms_m * 1e3;
      j["dwell_points"] = g.execution.summary.n_points;
      j["ik_failures"] = g.execution.summary.n_failed;
      j["lift_off_points"] = g.pressure.lift_off_points;
      j["partial_contact_points"] = g.pressure.partial_contact_points;
      j["mean_pressure_kPa"] = g.pressure.mean_pressure_Pa * 1e-3;
      j["mean_on_part_pressure_kPa"] = g.pressure.mean_on_part_pressure_Pa * 1e-3;
      j["overhang_points"] = g.pressure.overhang_points;
      j["mean_contact_fraction"] = g.pressure.mean_contact_fraction;
      j["mean_lifted_fraction"] = g.pressure.mean_lifted_fraction;
      j["removal_time_s"] = g.removal.time_s;
      j["time_s"] = g.time_s;
      if (!g.budget.empty()) {
        j["budget"] = budgetJson(g);
        if (&g != &r.groups.front()) j["budget_vs_bc"] = budgetVsBcJson(r.groups.front(), g);
      }
      j["paper"] = {{"initial_pv_nm", optional(g.config.paper.initial_pv_nm)},
                    {"initial_rms_nm", optional(g.config.paper.initial_rms_nm)},
                    {"final_pv_nm", optional(g.config.paper.final_pv_nm)},
                    {"final_rms_nm", optional(g.config.paper.final_rms_nm)},
                    {"cross_pv_nm", optional(g.config.paper.cross_pv_nm)},
                    {"cross_rms_nm", optional(g.config.paper.cross_rms_nm)}};
      groups.push_back(j);
    }
    const json& bc = groups.front();
    for (json& j : groups) {
      j["reduction_vs_bc"] = {
          {"final_pv", reduction(bc["final_pv_nm"], j["final_pv_nm"])},
          {"final_rms", reduction(bc["final_rms_nm"], j["final_rms_nm"])},
          {"cross_pv", reduction(bc["cross_pv_nm"], j["cross_pv_nm"])},
          {"cross_rms", reduction(bc["cross_rms_nm"], j["cross_rms_nm"])},
          {"paper_final_pv", reduction(bc["paper"]["final_pv_nm"], j["paper"]["final_pv_nm"])},
          {"paper_final_rms", reduction(bc["paper"]["final_rms_nm"], j["paper"]["final_rms_nm"])},
          {"paper_cross_pv", reduction(bc["paper"]["cross_pv_nm"], j["paper"]["cross_pv_nm"])},
          {"paper_cross_rms", reduction(bc["paper"]["cross_rms_nm"], j["paper"]["cross_rms_nm"])}};
    }
    e["groups"] = groups;
    experiments.push_back(e);
  }
  root["experiments"] = experiments;
  return root;
}

std::string summaryTable(const json& summary) {
  auto num = [](const json& v, const char* f = "{:8.2f}") {
    return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>()) : std::string("       –");
  };
  auto pct = [](const json& v) {
    return v.is_number() ? fmt::format("{:+6.1f}%", 100.0 * v.get<double>()) : std::string("     –");
  };
  std::string s;
  for (const json& e : summary["experiments"]) {
    s += fmt::format("Experiment {} ({} fidelity; height reference {}; nm, band-passed, "
                     "aperture {:.0f} %; paper in [brackets])\n",
                     e["id"].get<std::string>(), summary["fidelity"].get<std::string>(),
                     textOr(e, "height_reference"),
                     100.0 * e["settings_used"]["metrology.aperture_fraction"].get<double>());
    s += "  group  en_rms_mm  initial PV [paper]  initial rms [paper]   final PV [paper]   "
         "final rms [paper]   cross PV [paper]   cross rms [paper]  ΔPV vs BC [paper]  Δrms [paper]\n";
    for (const json& g : e["groups"]) {
      const json& p = g["paper"];
      const json& d = g["reduction_vs_bc"];
      s += fmt::format(
          "  {:<5}  {:9.4f}  {} [{}]  {} [{}]  {} [{}]  {} [{}]  {} [{}]  {} [{}]  {} [{}]  {} [{}]\n",
          g["name"].get<std::string>(), g["path_en_rms_mm"].get<double>(), num(g["initial_pv_nm"]),
          num(p["initial_pv_nm"]), num(g["initial_rms_nm"]), num(p["initial_rms_nm"]),
          num(g["final_pv_nm"]), num(p["final_pv_nm"]), num(g["final_rms_nm"]),
          num(p["final_rms_nm"]), num(g["cross_pv_nm"]), num(p["cross_pv_nm"]),
          num(g["cross_rms_nm"]), num(p["cross_rms_nm"]), pct(d["final_pv"]),
          pct(d["paper_final_pv"]), pct(d["final_rms"]), pct(d["paper_final_rms"]));
    }
  }
  return s;
}

}  // namespace smoothsim::experiments

namespace smoothsim::experiments {

std::string textOr(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return "?";
  return j[key].get_ref<const std::string&>();
}

namespace {
/// An experiment entry's height reference; summaries from before it existed are nominal.
std::string referenceOf(const nlohmann::json& experiment) {
  return experiment.contains("height_reference") ? textOr(experiment, "height_reference")
                                                 : std::string("nominal");
}
}  // namespace

const std::vector<std::string>& checkedMetrics() {
  static const std::vector<std::string> k{"initial_pv_nm", "initial_rms_nm", "final_pv_nm",
                                          "final_rms_nm",  "cross_pv_nm",    "cross_rms_nm",
                                          "path_en_rms_mm"};
  return k;
}

std::vector<Deviation> compareSummaries(const nlohmann::json& baseline, const nlohmann::json& run,
                                        double rtol, double atol) {
  if (!(std::isfinite(rtol) && rtol >= 0) || !(std::isfinite(atol) && atol >= 0)) {
    throw std::invalid_argument(
        fmt::format("check: rtol {} / atol {} must be finite and >= 0", rtol, atol));
  }
  for (const auto* j : {&baseline, &run}) {
    if (!j->is_object() || !j->contains("experiments") || !(*j)["experiments"].is_array()) {
      throw std::invalid_argument("check: not a summary.json (no \"experiments\" array)");
    }
  }
  auto find = [](const nlohmann::json& array, const char* key,
                 const std::string& value) -> const nlohmann::json* {
    for (const auto& e : array) {
      if (e.contains(key) && e[key] == value) return &e;
    }
    return nullptr;
  };
  std::vector<Deviation> out;
  for (const auto& be : baseline["experiments"]) {
    const std::string id = textOr(be, "id");
    const nlohmann::json* re = nullptr;  // same id and height reference (absent: nominal)
    for (const auto& e : run["experiments"]) {
      if (textOr(e, "id") == id && referenceOf(e) == referenceOf(be)) {
        re = &e;
        break;
      }
    }
    for (const auto& bg : be["groups"]) {
      const std::string name = textOr(bg, "name");
      const nlohmann::json* rg = re ? find((*re)["groups"], "name", name) : nullptr;
      for (const std::string& m : checkedMetrics()) {
        if (!bg.contains(m) || !bg[m].is_number()) continue;
        const double b = bg[m].get<double>();
        const std::string where = fmt::format(
            "Experiment {}{} / {} / {}", id,
            referenceOf(be) == "nominal" ? "" : " (" + referenceOf(be) + ")", name, m);
        if (!rg || !rg->contains(m) || !(*rg)[m].is_number()) {
          out.push_back({where, b, 0.0, "missing in the run"});
          continue;
        }
        const double r = (*rg)[m].get<double>();
        if (!(std::abs(r - b) <= rtol * std::abs(b) + atol)) {
          out.push_back({where, b, r, "beyond tolerance"});
        }
      }
    }
  }
  return out;
}

}  // namespace smoothsim::experiments

#include "experiments/io/toolpath_summary.hpp"

#include <numbers>

#include "experiments/lib/groups.hpp"
#include "smoothsim/git_revision.hpp"
#include "toolpath/smoothing_path.hpp"

namespace smoothsim::experiments {
namespace {

namespace tp = smoothsim::toolpath;
using nlohmann::json;

json statsJson(const tp::PathErrorStatistics& s) {
  return {{"n_points", s.n_points},
          {"n_failed", s.n_failed},
          {"en_mean_mm", s.en_mean_m * 1e3},
          {"en_std_mm", s.en_std_m * 1e3},
          {"en_rms_mm", s.en_rms_m * 1e3},
          {"en_max_mm", s.en_max_m * 1e3},
          {"et_rms_mm", s.et_rms_m * 1e3},
          {"et_max_mm", s.et_max_m * 1e3},
          {"along_mean_mm", s.along_mean_m * 1e3},
          {"across_mean_mm", s.across_mean_m * 1e3},
          {"tilt_rms_mrad", s.tilt_rms_rad * 1e3},
          {"tilt_max_mrad", s.tilt_max_rad * 1e3},
          {"position_rms_mm", s.position_rms_m * 1e3},
          {"position_max_mm", s.position_max_m * 1e3}};
}

json settingsJson(const ExperimentSetup& s, bool quick) {
  const ExperimentConfig& c = s.config;
  const tp::PathOptions& p = c.removal.path;
  const Eigen::Vector3d part_mm = s.placement.base_T_part.translation() * 1e3;
  return {{"experiment", c.id},
          {"config", c.path},
          {"fidelity", quick ? "quick" : "default"},
          {"part", {{"vertex_radius_mm", c.asphere.vertex_radius_m * 1e3},
                    {"conic", c.asphere.conic},
                    {"aperture_mm", c.asphere.aperture_diameter_m * 1e3},
                    {"sense", c.asphere.sense == tp::SurfaceSense::kConcave ? "concave" : "convex"}}},
          {"raster", {{"pitch_mm", p.pitch_m * 1e3}, {"step_mm", p.step_m * 1e3},
                      {"feed_mm_per_s", p.feed_m_per_s * 1e3}, {"overrun_mm", p.overrun_m * 1e3},
                      {"passes", p.passes}, {"pass_rotation_deg", p.pass_rotation_rad * 180.0 / std::numbers::pi}}},
          {"placement", {{"part_position_mm", {part_mm.x(), part_mm.y(), part_mm.z()}},
                         {"tool_length_mm", s.placement.flange_T_tool.translation().z() * 1e3},
                         {"tool_x_along_feed", s.placement.tool_x_along_feed}}},
          {"calibration", {{"scenario", c.scenario}, {"scenario_seed", c.scenario_seed},
                           {"poses", c.calibration_poses}, {"train_fraction", c.train_fraction},
                           {"smr_at_tool_point", c.smr_at_tool_point},
                           {"second_smr_mm", c.second_smr_mm}}},
          {"git_revision", kGitRevision}};
}

}  // namespace

json toolpathResultJson(const ExperimentSetup& s, const std::vector<GroupResult>& runs,
                        bool quick) {
  const tp::Path& path = s.path;
  json groups = json::array();
  for (const GroupResult& r : runs) {
    json g = statsJson(r.path_errors);
    g["group"] = r.config.name;
    g["method"] = r.config.method;
    g["path_en_rms_mm"] = r.path_errors.en_rms_m * 1e3;  // as summary.json of `experiment run`
    g["with_overrun"] = statsJson(tp::pathErrorStatistics(path, r.execution, false));
    g["position_rms_reduction_vs_bc"] =
        runs.front().path_errors.position_rms_m / r.path_errors.position_rms_m;
    g["execution_time_s"] = r.execution.summary.time_s;
    // TRUTH is not identified from the tracker; nothing to test on under a true model / file
    if (r.config.method != kMethodTrueGeometry && r.calibration_test_rmse_m &&
        s.calibration_bc_rmse_m) {
      g["workspace_rmse_mm"] = *r.calibration_test_rmse_m * 1e3;
      g["workspace_rmse_reduction_vs_bc"] = *s.calibration_bc_rmse_m / *r.calibration_test_rmse_m;
      g["identify_time_s"] = r.identify_time_s;
    }
    groups.push_back(std::move(g));
  }
  return {{"experiment", s.config.id},
          {"n_points", static_cast<int>(path.points.size())},
          {"n_points_aperture", runs.front().path_errors.n_points},
          {"process_time_s", tp::processTime(path)},
          {"statistics_over", "dwell points inside the clear aperture"},
          {"workspace_bc_rmse_mm", s.calibration_bc_rmse_m ? json(*s.calibration_bc_rmse_m * 1e3)
                                                           : json(nullptr)},
          {"settings", settingsJson(s, quick)},
          {"groups", groups}};
}

}  // namespace smoothsim::experiments

// `smoothsim toolpath`: the smoothing path of one experiment run through the simulated TX200,
// before compensation (BC) and compensated with identified models (paper §4.1, Fig 7–9).
// Thin: the experiment's config (+ the raster flags) → prepareExperiment and executeGroup, the
// same wiring as `experiment run` (experiments/lib/pipeline.hpp) → statistics on stdout or
// --json (experiments/io/toolpath_summary.hpp), toolpath.h5, the figures and toolpath.json in
// --out.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/io/toolpath_figures.hpp"
#include "experiments/io/toolpath_h5.hpp"
#include "experiments/io/toolpath_summary.hpp"
#include "experiments/lib/groups.hpp"
#include "experiments/lib/pipeline.hpp"
#include "common/io/atomic_file.hpp"
#include "toolpath/smoothing_path.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

namespace tp = smoothsim::toolpath;
namespace fs = std::filesystem;
using nlohmann::json;

struct Args {
  std::string experiment;
  std::vector<std::string> groups;  // empty: the config's groups
  std::string out_dir;
  std::string config_dir = "experiments/configs";
  std::vector<std::string> configs;
  bool quick = false;
  bool json_output = false;
  bool force = false;
  bool convex = false;
  // Overrides of the config's [process] raster keys and [calibration] second_smr_mm.
  std::optional<double> pitch_mm, step_mm, feed_mm_per_s, overrun_mm, second_smr_mm;
  std::optional<int> passes;
  std::optional<std::uint64_t> seed;
  double exaggeration = 20.0;
};

/// The experiment's config after --quick / --seed (effectiveConfig, as `experiment run`), then
/// the raster and reflector flags (so they hold under --quick too).
ExperimentConfig toolpathConfig(const Args& a) {
  if (a.configs.size() > 1) throw UsageError("toolpath: --config: give one config file");
  RunOptions options;
  options.quick = a.quick;
  options.seed = a.seed;
  ExperimentConfig c = effectiveConfig(
      loadExperimentConfig(a.configs.empty()
                               ? experimentConfigFiles(a.experiment, a.config_dir).front()
                               : a.configs.front()),
      options);
  if (a.convex) c.asphere.sense = tp::SurfaceSense::kConvex;
  tp::PathOptions& process = c.removal.path;
  if (a.pitch_mm) process.pitch_m = *a.pitch_mm * 1e-3;
  if (a.step_mm) process.step_m = *a.step_mm * 1e-3;
  if (a.feed_mm_per_s) process.feed_m_per_s = *a.feed_mm_per_s * 1e-3;
  if (a.overrun_mm) process.overrun_m = *a.overrun_mm * 1e-3;
  if (a.passes) process.passes = *a.passes;
  if (a.second_smr_mm) {
    if (!(*a.second_smr_mm >= 0.0)) {
      throw std::invalid_argument(fmt::format("--second-smr-mm {}: expected >= 0 (0 = one reflector)",
                                              *a.second_smr_mm));
    }
    c.second_smr_mm = *a.second_smr_mm;
  }
  return c;
}

/// Indices into config.groups of the requested groups (BC first, never twice), canonical names;
/// a group the config does not have is appended (its identifier seed follows its index).
std::vector<std::size_t> selectGroups(ExperimentConfig& c, const std::vector<std::string>& asked) {
  std::vector<std::size_t> chosen{0};  // BC: the reference of every comparison
  for (std::size_t i = 0; i < c.groups.size(); ++i) {
    if (const auto g = findGroup(c.groups[i].name)) c.groups[i].name = std::string(g->name);
    if (asked.empty() && i > 0) chosen.push_back(i);
  }
  for (const std::string& name : asked) {
    const GroupName g = groupByName(name, "--group");
    std::size_t i = 0;
    while (i < c.groups.size() && c.groups[i].name != g.name) ++i;
    if (i == c.groups.size()) {
      GroupConfig extra;
      extra.name = g.name;
      extra.method = g.method;
      c.groups.push_back(extra);
    }
    if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) chosen.push_back(i);
  }
  return chosen;
}

void printTable(const ExperimentSetup& s, const std::vector<GroupResult>& runs) {
  std::printf("Exp %s: %zu dwell points (%d in the aperture), process time %.1f s\n",
              s.config.id.c_str(), s.path.points.size(), runs.front().path_errors.n_points,
              tp::processTime(s.path));
  std::printf("%-6s %-14s %10s %10s %10s %10s %12s %12s\n", "group", "model", "en_rms_mm",
              "en_max_mm", "et_rms_mm", "tilt_mrad", "pos_rms_mm", "ws_rmse_mm");
  for (const GroupResult& r : runs) {
    const tp::PathErrorStatistics& e = r.path_errors;
    std::printf("%-6s %-14s %10.4f %10.4f %10.4f %10.4f %12.4f %12.4f\n", r.config.name.c_str(),
                r.config.method.c_str(), e.en_rms_m * 1e3, e.en_max_m * 1e3, e.et_rms_m * 1e3,
                e.tilt_rms_rad * 1e3, e.position_rms_m * 1e3,
                r.calibration_test_rmse_m ? *r.calibration_test_rmse_m * 1e3 : std::nan(""));
  }
}

void run(const Args& a) {
  std::optional<OutputDirectory> output;  // locked for the run
  if (!a.out_dir.empty()) output.emplace(a.out_dir, a.force);
  ExperimentConfig config = toolpathConfig(a);
  const std::vector<std::size_t> chosen = selectGroups(config, a.groups);
  const ExperimentSetup setup = prepareExperiment(config, RunOptions{});  // already effective
  std::vector<GroupResult> runs;
  for (const std::size_t index : chosen) {
    runs.push_back(executeGroup(setup, index));
    if (runs.back().execution.summary.n_failed > 0) {
      throw std::runtime_error(fmt::format("toolpath of Exp {} group {}: {}", setup.config.id,
                                           runs.back().config.name,
                                           runs.back().execution.summary.message));
    }
  }
  json result = toolpathResultJson(setup, runs, a.quick);
  if (!a.out_dir.empty()) {
    const fs::path dir(a.out_dir);
    writeToolpathH5(dir / "toolpath.h5", setup.path, runs, result["settings"].dump());
    json files = {"toolpath.h5"};
    for (const std::string& f :
         writeToolpathFigures(dir, setup.path, runs, tp::worldTPart(setup.controller, setup.placement),
                              a.exaggeration, setup.config.id)) {
      files.push_back(f);
    }
    files.push_back("toolpath.json");
    result["files"] = files;
    result["fig7_exaggeration"] = a.exaggeration;
    smoothsim::io::writeTextAtomically(dir / "toolpath.json", result.dump(2) + "\n");
  }
  if (a.json_output) return printJson(result);
  printTable(setup, runs);
  if (!a.out_dir.empty()) std::printf("written to %s\n", a.out_dir.c_str());
}

}  // namespace

void addToolpathCommand(CLI::App& parent) {
  const auto [cmd, args] = addCommand<Args>(
      parent, "toolpath",
      "Run the raster smoothing path of Experiment I, II or III through the simulated TX200 "
      "before compensation and compensated with identified models (paper §4.1, Fig 7-9), wired "
      "exactly as `experiment run` (the experiment's config: scenario, tracker poses, 80/20 "
      "split, raster). Writes toolpath.h5, fig7_*/fig8_*/fig9_* PNGs (fig9: e_n, |e_t| and "
      "tool-axis tilt maps) and toolpath.json to --out; prints error statistics over the clear "
      "aperture.",
      run);
  cmd->add_option("--experiment", args->experiment, "Experiment: I, II or III (its config)")
      ->required()
      ->check(CLI::IsMember({"I", "II", "III"}));
  cmd->add_option("--group", args->groups,
                  "Groups to run (repeatable, any case): BC (always run), M1 (ILM), M2 (IPSO), "
                  "M3 (GA-MSAA), M4 (EKF-QIBAS), M5 (CILM), LM, TRUTH (compensation with the "
                  "true geometric model); a method name works too. Default: the config's groups");
  addOutOption(cmd, args->out_dir,
               "Output directory (created; must be empty, or --force); no files without it");
  addForceFlag(cmd, args->force);
  addJsonFlag(cmd, args->json_output);
  addExperimentConfigOptions(cmd, args->config_dir, args->configs, args->quick);
  addSeedOption(cmd, args->seed, "Replace the scenario seed (as `experiment run --seed`)");
  cmd->add_flag("--convex", args->convex, "Convex part (z = -sag); default: the config's sense");
  cmd->add_option("--pitch-mm", args->pitch_mm, "Raster line pitch [mm] (default: process.pitch_mm)");
  cmd->add_option("--step-mm", args->step_mm, "Dwell-point step along a line [mm] (process.step_mm)");
  cmd->add_option("--feed-mm-per-s", args->feed_mm_per_s, "Feed speed [mm/s] (process.feed_mm_per_s)");
  cmd->add_option("--overrun-mm", args->overrun_mm, "Overrun beyond the aperture [mm] (process.overrun_mm)");
  cmd->add_option("--passes", args->passes, "Number of passes (process.passes)");
  cmd->add_option("--second-smr-mm", args->second_smr_mm,
                  "A second reflector this many mm up the tool axis from the first, measured at "
                  "every calibration pose, so the identification sees the flange orientation "
                  "(calibration.second_smr_mm; 0 = the paper's single reflector)");
  cmd->add_option("--exaggeration", args->exaggeration,
                  "Factor on the path deviations in the Fig 7 plots")
      ->capture_default_str();
}

}  // namespace smoothsim::cli

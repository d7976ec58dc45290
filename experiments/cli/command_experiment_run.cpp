// `smoothsim experiment run I|II|III|all`: the paper's smoothing Experiments I–III end to end
// (experiments/lib/pipeline.hpp), written to DIR/summary.json with a table on stdout.

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/cli/realisations_run.hpp"
#include "experiments/io/realisation_report.hpp"
#include "experiments/io/report.hpp"
#include "experiments/io/summary.hpp"
#include "experiments/lib/pipeline.hpp"
#include "common/io/atomic_file.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

struct RunArgs {
  std::string which = "all";
  std::string out_dir = "out/experiments";
  std::string config_dir = "experiments/configs";
  std::vector<std::string> configs;
  bool quick = false;
  bool quiet = false;
  bool json = false;
  bool force = false;
  std::optional<std::uint64_t> seed;  // replaces every seed when given
  int realisations = 0;               // --realisations N (0: not given, a plain run)
  int threads = 0;                    // --threads; 0: not given (every core)
  std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels;
  std::string height_reference;       // nominal, touch_off or both; empty: each config's own
  bool budget = false;
};

/// The references of --height-reference ("both": nominal, then touch_off); none = the config's.
std::vector<toolpath::HeightReference> references(const std::string& choice) {
  if (choice == "both") return {toolpath::HeightReference::kNominal, toolpath::HeightReference::kTouchOff};
  if (choice.empty()) return {};
  return {toolpath::parseHeightReference(choice, "--height-reference")};
}

void runCommand(const RunArgs& a) {
  const std::vector<std::string> files =
      a.configs.empty() ? experimentConfigFiles(a.which, a.config_dir) : a.configs;
  const ProgressFn progress = stderrProgress(a.quiet);
  RunOptions run;
  run.quick = a.quick;
  run.seed = a.seed;
  run.budget = a.budget;
  const std::vector<toolpath::HeightReference> chosen = references(a.height_reference);

  std::unique_ptr<OutputDirectory> output;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ExperimentResult> results;
  nlohmann::json summary;
  if (a.realisations > 0) {
    std::optional<std::vector<ExperimentResult>> plain = runWithRealisations(
        {a.realisations, a.threads, a.quiet, a.force, a.out_dir, a.max_grid_pixels}, files, run,
        chosen, &output, &summary);
    if (!plain) return;  // an MPI rank > 0: rank 0 writes
    results = std::move(*plain);
  } else {
    std::vector<ExperimentConfig> configs;
    for (const std::string& f : files) {
      configs.push_back(loadExperimentConfig(f, a.max_grid_pixels));  // fail early
    }
    output = std::make_unique<OutputDirectory>(a.out_dir, a.force);  // locked for the run
    results = runExperiments(configs, run, chosen, threadCount(a.threads), progress);
    summary = summaryJson(results, a.quick);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string summary_path = a.out_dir + "/summary.json";
  smoothsim::io::writeTextAtomically(summary_path, summary.dump(2) + "\n");
  if (progress) progress("writing experiments.h5 and the report");
  const std::string h5_path = a.out_dir + "/experiments.h5";
  writeExperimentsH5(results, summary, h5_path);
  const auto page = writeReport(results, summary, a.out_dir);
  clearProgress(progress);
  if (a.json) {
    std::printf("%s\n", summary.dump(2).c_str());
    return;
  }
  std::printf("%s%s", summaryTable(summary).c_str(), realisationTable(summary).c_str());
  std::printf("wrote %s, %s (%.1f s)\nreport: %s\n", summary_path.c_str(), h5_path.c_str(),
              total, page.string().c_str());
}

}  // namespace

void addExperimentRunCommand(CLI::App& experiment) {
  const auto [cmd, args] = addCommand<RunArgs>(
      experiment, "run",
      "Run the paper's smoothing Experiments I-III end to end: calibration scenario -> identified "
      "model per group -> raster path -> execution through the true robot (compensated or not) "
      "-> removal (engine B) -> metrology (piston/tilt removed, 1-10 mm FFT band-pass, "
      "aperture). Writes DIR/summary.json, DIR/experiments.h5 and DIR/report/index.html and prints "
      "our values beside the paper's.",
      runCommand);
  cmd->add_option("experiment", args->which, "I, II, III or all (default all)");
  cmd->add_option("--out", args->out_dir,
                  "Output directory (default out/experiments; must be new or empty, or --force)");
  addForceFlag(cmd, args->force);
  cmd->add_option("--configs", args->config_dir,
                  "Directory with exp1.toml, exp2.toml, exp3.toml (default experiments/configs)");
  cmd->add_option("--config", args->configs,
                  "Run these config files instead (repeatable; overrides the experiment name)");
  cmd->add_flag("--quick", args->quick,
                "Coarser grid and dwell step ([quick] of each config); the same passes and calibration poses");
  cmd->add_option("--seed", args->seed,
                  "Replace every seed (scenario; group g's surface gets seed+1+g), an integer "
                  ">= 0")
      ->check(nonNegativeInteger());
  addRealisationOptions(cmd, args->realisations, args->threads);
  addMaxGridPixelsOption(cmd, args->max_grid_pixels);
  cmd->add_option("--height-reference", args->height_reference,
                  "How the tool height is set (replaces [process] height_reference): nominal "
                  "(part placed by the nominal model, the paper), touch_off (the normal error at "
                  "[process] touch_off_x_mm, touch_off_y_mm is taken off every dwell point) or both (every "
                  "group under each; calibration and execution shared)")
      ->check(CLI::IsMember({"nominal", "touch_off", "both"}));
  cmd->add_flag("--budget", args->budget,
                "Error budget: rerun each group's removal without each component of its path "
                "error (ideal, no_normal_offset, no_normal_variation, no_lateral, no_tilt)");
  addQuietFlag(cmd, args->quiet);
  addJsonFlag(cmd, args->json);
}

}  // namespace smoothsim::cli

// `smoothsim experiment fit I|II|III|all`: the fit to the baseline (experiments/fit.hpp). Fits at
// most two process parameters per experiment so that its BC group matches the paper's
// after-smoothing PV and rms, and writes the fitted values, with the date, into the config.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/lib/fit.hpp"
#include "experiments/lib/utc_now.hpp"
#include "common/io/atomic_file.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

struct FitArgs {
  std::string which = "all";
  std::string config_dir = "experiments/configs";
  std::vector<std::string> configs;
  std::vector<std::string> parameters;
  int max_evaluations = FitOptions{}.max_evaluations;
  std::string height_reference = "both";  // nominal, touch_off or both
  bool quick = false;
  bool dry_run = false;
  bool quiet = false;
  bool json = false;
};

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json fitJson(const FitResult& f, const std::string& file, bool written) {
  nlohmann::json history = nlohmann::json::array();
  for (const FitEvaluation& e : f.history) {
    history.push_back({{"values", e.values}, {"final_pv_nm", e.final_pv_nm},
                       {"final_rms_nm", e.final_rms_nm}, {"objective", e.objective}});
  }
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  return {{"experiment", f.experiment_id},
          {"config", file},
          {"written", written},
          {"parameters", f.keys},
          {"start_values", f.start},
          {"fitted_values", f.values},
          {"target_final_pv_nm", opt(f.target_pv_nm)},
          {"target_final_rms_nm", opt(f.target_rms_nm)},
          {"achieved_final_pv_nm", f.best.final_pv_nm},
          {"achieved_final_rms_nm", f.best.final_rms_nm},
          {"objective", f.best.objective},
          {"evaluations", f.history.size()},
          {"fidelity", f.quick ? "quick" : "default"},
          {"height_reference", toolpath::heightReferenceName(f.height_reference)},
          {"time_s", f.time_s},
          {"history", history}};
}

void fitCommand(const FitArgs& a) {
  const std::vector<std::string> files =
      a.configs.empty() ? experimentConfigFiles(a.which, a.config_dir) : a.configs;
  FitOptions options;
  if (!a.parameters.empty()) options.parameters = a.parameters;
  options.max_evaluations = a.max_evaluations;
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("experiment fit: " + why);
  const bool write = !a.dry_run && !a.quick;
  std::vector<ExperimentConfig> configs;
  for (const std::string& f : files) configs.push_back(loadExperimentConfig(f));  // fail early
  const ProgressFn progress = stderrProgress(a.quiet);
  RunOptions run;
  run.quick = a.quick;
  std::vector<toolpath::HeightReference> references{toolpath::HeightReference::kNominal,
                                                    toolpath::HeightReference::kTouchOff};
  if (a.height_reference != "both") {
    references = {toolpath::parseHeightReference(a.height_reference, "--height-reference")};
  }
  nlohmann::json all = nlohmann::json::array();
  for (std::size_t n = 0; n < configs.size() * references.size(); ++n) {
    const std::size_t i = n / references.size();
    run.height_reference = references[n % references.size()];
    const FitResult fit = fitBaseline(configs[i], run, options, progress);
    clearProgress(progress);
    if (write) {
      smoothsim::io::writeTextAtomically(files[i], configTextWithFit(readFile(files[i]), fit,
                                                          utcNow("%Y-%m-%d"),
                                                          smoothsim::kGitRevision));
    }
    all.push_back(fitJson(fit, files[i], write));
    if (!a.json) {
      std::printf("%s\n%s\n", fit.BriefReport().c_str(),
                  write ? fmt::format("wrote the fit into {}", files[i]).c_str()
                        : "(not written: --dry-run or --quick)");
    }
  }
  if (a.json) printJson(all);
}

}  // namespace

void addExperimentFitCommand(CLI::App& experiment) {
  const auto [cmd, args] = addCommand<FitArgs>(
      experiment, "fit",
      "Fit at most two process parameters per experiment so that its BC group (before "
      "compensation) matches the paper's after-smoothing band-passed PV and rms (DESIGN.md 4.4). "
      "Objective: sum of ln^2(ours/paper); Nelder-Mead on the parameters' boxes; the calibration, "
      "path and execution are computed once, each evaluation is one removal + metrology. The "
      "fitted values are written into the config (key lines marked 'FIT <date>', plus a [fit] "
      "table); the other groups of `experiment run` are then predictions.",
      fitCommand);
  cmd->add_option("experiment", args->which, "I, II, III or all (default all)");
  cmd->add_option("--configs", args->config_dir,
                  "Directory with exp1.toml, exp2.toml, exp3.toml (default experiments/configs)");
  cmd->add_option("--config", args->configs,
                  "Fit these config files instead (repeatable; overrides the experiment name)");
  cmd->add_option("--parameter", args->parameters,
                  "Key to fit (repeatable, at most 2): process.preston_m2_per_N (box 1e-14..1e-11, "
                  "log), tool.nominal_compression_mm (box 0.2..20 mm). Default: both");
  cmd->add_option("--max-evaluations", args->max_evaluations,
                  "Removal runs per experiment at most, 3..1000 (default 40)");
  cmd->add_option("--height-reference", args->height_reference,
                  "Fit BC under this tool-height reference: nominal, touch_off or both (default; "
                  "each stored as [fit.<reference>], the config's own also in its key lines)")
      ->check(CLI::IsMember({"nominal", "touch_off", "both"}));
  cmd->add_flag("--quick", args->quick,
                "Fit at the --quick fidelity ([quick] of each config); never written");
  cmd->add_flag("--dry-run", args->dry_run, "Print the fit, do not write the config");
  addQuietFlag(cmd, args->quiet);
  addJsonFlag(cmd, args->json);
}

}  // namespace smoothsim::cli

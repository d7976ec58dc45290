// `smoothsim experiment calibration`: the paper's identification comparison (§3.2, Fig 4–6,
// Table 4) on the simulated TX200 (calibration/scenario.hpp). Thin: options → scenario → protocol
// → table on stdout (or --json), DIR/calibration.json, DIR/calibration.h5, DIR/*.png.

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibration/protocol.hpp"
#include "calibration/scenario.hpp"
#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/io/calibration_output.hpp"
#include "experiments/lib/paper.hpp"
#include "experiments/lib/parameter_table.hpp"
#include "common/io/atomic_file.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

namespace cal = smoothsim::calibration;
namespace km = smoothsim::kinematics;
namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kMmPerM = 1e3;

struct Settings {
  int cases = 10;
  int samples_per_case = 150;
  std::uint64_t seed = 1;
  std::uint64_t scenario_seed = cal::ScenarioOptions{}.seed;
  std::string scenario = "paper_tx200";
  std::string out;
  bool json = false;
  bool force = false;
  int threads = 0;  // --threads; 0: every core
};

json statsJson(const cal::MethodStats& s) {
  return {{"rmse_mm_mean", s.rmse_m.mean * kMmPerM}, {"rmse_mm_std", s.rmse_m.std * kMmPerM},
          {"mean_mm_mean", s.mean_m.mean * kMmPerM}, {"mean_mm_std", s.mean_m.std * kMmPerM},
          {"max_mm_mean", s.max_m.mean * kMmPerM},   {"max_mm_std", s.max_m.std * kMmPerM},
          {"iterations_mean", s.iterations_to_converge.mean},
          {"iterations_std", s.iterations_to_converge.std},
          {"iterations_run_mean", s.iterations.mean},
          {"time_s_mean", s.time_s.mean},            {"time_s_std", s.time_s.std}};
}

void run(const Settings& st) {
  std::optional<OutputDirectory> output;  // locked for the run
  if (!st.out.empty()) output.emplace(st.out, st.force);
  const auto t0 = std::chrono::steady_clock::now();
  cal::ScenarioOptions so;
  so.name = st.scenario;
  so.seed = st.scenario_seed;
  std::fprintf(stderr, "[calibration] simulating %d tracker measurements (%s, seed %llu)\n",
               so.num_poses, so.name.c_str(), static_cast<unsigned long long>(so.seed));
  const cal::PaperScenario scenario = cal::makeScenario(so);
  const km::RobotModel model = scenario.trackerNominal();

  cal::ProtocolOptions po;
  po.cases = st.cases;
  po.samples_per_case = st.samples_per_case;
  po.seed = st.seed;
  po.threads = threadCount(st.threads);
  po.progress = [&](int c, const std::string& method, const cal::Summary& s) {
    std::fprintf(stderr, "[calibration] case %d/%d %-9s test RMSE %.4f mm, %d it, %.3f s\n", c + 1,
                 st.cases, method.c_str(), s.final_test_rmse_m * kMmPerM, s.iterations, s.time_s);
  };
  const km::ParamVector x_true = scenario.paperTrueErrors();
  const cal::ComparisonResult r = cal::runComparison(model, scenario.measurements, po, &x_true);
  // The identifiability of the first case's training set stands for all (same mask, same box).
  const auto& first = r.cases.front();
  cal::MeasurementSet train;
  for (int i : first.train_indices) train.push_back(scenario.measurements[static_cast<std::size_t>(i)]);
  const cal::CalibrationProblem reference(model, train, {}, po.mask, po.problem);
  const auto& id = reference.identifiability();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // JSON document.
  json doc;
  doc["command"] = "experiment calibration";
  doc["git_revision"] = smoothsim::kGitRevision;
  doc["settings"] = {{"cases", st.cases}, {"samples_per_case", st.samples_per_case},
                     {"train_fraction", po.train_fraction}, {"seed", st.seed},
                     {"scenario", st.scenario}, {"scenario_seed", st.scenario_seed}};
  doc["scenario"] = {{"poses", scenario.measurements.size()},
                     {"tracker_noise_mm", scenario.tracker_noise_m * kMmPerM},
                     {"workspace_min_mm", {scenario.workspace.min_m.x() * kMmPerM,
                                           scenario.workspace.min_m.y() * kMmPerM,
                                           scenario.workspace.min_m.z() * kMmPerM}},
                     {"workspace_max_mm", {scenario.workspace.max_m.x() * kMmPerM,
                                           scenario.workspace.max_m.y() * kMmPerM,
                                           scenario.workspace.max_m.z() * kMmPerM}}};
  json params = json::array();
  for (const auto& e : id.parameters) {
    params.push_back({{"name", e.name}, {"status", cal::toString(e.status)}, {"reason", e.reason}});
  }
  doc["identifiability"] = {{"candidates", id.num_candidates},
                            {"rank", id.rank},
                            {"free", reference.numParameters()},
                            {"candidate_condition_number",
                             std::isfinite(id.candidate_condition_number)
                                 ? json(id.candidate_condition_number)
                                 : json("inf")},
                            {"free_condition_number", id.free_condition_number},
                            {"handling", "reduced parameter set (greedy rank-revealing selection)"},
                            {"parameters", params}};
  doc["bc"] = statsJson(r.before);
  const double paper_bc_rmse_mm = paperCalibration(kMethodNone)->test_rmse_mm;
  doc["bc"]["paper_rmse_mm"] = paper_bc_rmse_mm;
  json methods = json::object();
  for (const auto& m : r.methods) {
    methods[m.method] = statsJson(m);
    if (const auto paper = paperCalibration(m.method)) {
      methods[m.method]["paper_rmse_mm"] = paper->test_rmse_mm;
      if (paper->iterations) methods[m.method]["paper_iterations"] = *paper->iterations;
    }
  }
  doc["methods"] = methods;
  json paper_values = json::object();
  for (const PaperCalibrationResult& p : kPaperCalibration) {
    paper_values[p.method == kMethodNone ? "BC" : std::string(p.method)] = {{"rmse_mm", p.test_rmse_mm}};
  }
  doc["paper"] = paper_values;
  // Table 4: every method's identified parameters next to the true combination.
  json table4 = json::object();
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    json rows = json::array();
    for (const auto& row : parameterTable(r, m, reference)) {
      const char* unit = row.length ? "mm" : "deg";
      rows.push_back({{"name", row.name}, {"unit", unit}, {"true", displayValue(row.truth, row.length)},
                      {"identified_mean", displayValue(row.mean, row.length)},
                      {"identified_std", displayValue(row.std, row.length)},
                      {"recovery_error_rms", displayValue(row.error_rms, row.length)}});
    }
    table4[r.methods[m].method] = rows;
  }
  doc["parameters"] = table4;
  doc["wall_time_s"] = wall;

  if (!st.out.empty()) {
    const fs::path dir(st.out);
    smoothsim::io::writeTextAtomically(dir / "calibration.json", doc.dump(2) + "\n");
    writeCalibrationH5(dir / "calibration.h5",
                       {st.scenario, st.scenario_seed, st.seed, st.cases, st.samples_per_case},
                       scenario, r, reference);
    writeCalibrationFigures(dir, r);
    std::fprintf(stderr, "[calibration] wrote %s/{calibration.json, calibration.h5, *.png, *.svg, *.csv}\n",
                 st.out.c_str());
  }
  if (st.json) {
    printJson(doc);
    return;
  }

  // Human-readable report.
  std::printf("Calibration comparison (paper §3.2, Fig 4-6, Table 4): scenario %s, %d cases x %d "
              "samples (80/20), seed %llu\n\n",
              st.scenario.c_str(), st.cases, st.samples_per_case,
              static_cast<unsigned long long>(st.seed));
  std::printf("Identifiability (case 1 training set): %d candidates, rank %d, %d free; condition "
              "number %.3g (free set, column-scaled); handled by a reduced parameter set\n",
              id.num_candidates, id.rank, reference.numParameters(), id.free_condition_number);
  for (const auto& e : id.parameters) {
    if (e.status != cal::ParameterStatus::kFree) {
      std::printf("  %-14s %-9s %s\n", e.name.c_str(), cal::toString(e.status), e.reason.c_str());
    }
  }
  std::printf("\n%-10s %-18s %-18s %-18s %-14s %-10s %s\n", "method", "RMSE [mm]", "Mean [mm]",
              "Max [mm]", "iterations", "time [s]", "paper RMSE [mm]");
  auto line = [](const cal::MethodStats& s, const std::string& paper) {
    std::printf("%-10s %7.4f ± %-8.4f %7.4f ± %-8.4f %7.4f ± %-8.4f %5.1f ± %-6.1f %-10.4f %s\n",
                s.method.c_str(), s.rmse_m.mean * kMmPerM, s.rmse_m.std * kMmPerM,
                s.mean_m.mean * kMmPerM, s.mean_m.std * kMmPerM, s.max_m.mean * kMmPerM,
                s.max_m.std * kMmPerM, s.iterations_to_converge.mean, s.iterations_to_converge.std,
                s.time_s.mean, paper.c_str());
  };
  line(r.before, fmt::format("{:.4f}", paper_bc_rmse_mm));
  for (const auto& m : r.methods) {
    const auto paper = paperCalibration(m.method);
    line(m, paper ? fmt::format("{:.4f}", paper->test_rmse_mm) : "(reference, not in the paper)");
  }
  std::printf("(iterations: to converge, i.e. within 0.1 %% of the final train RMSE decrease)\n");

  const std::size_t cilm = r.methods.size() - 1;
  std::printf("\nTable 4 — %s identified parameters (mean ± std over cases) vs the true identifiable "
              "combination\n",
              r.methods[cilm].method.c_str());
  std::printf("%-14s %6s %12s %12s %10s %12s\n", "parameter", "unit", "true", "identified", "± std",
              "rms error");
  for (const auto& row : parameterTable(r, cilm, reference)) {
    std::printf("%-14s %6s %12.5f %12.5f %10.5f %12.5f\n", row.name.c_str(),
                row.length ? "mm" : "deg", displayValue(row.truth, row.length),
                displayValue(row.mean, row.length), displayValue(row.std, row.length),
                displayValue(row.error_rms, row.length));
  }
  std::printf("\nwall time %.1f s\n", wall);
}

}  // namespace

void addExperimentCalibrationCommand(CLI::App& experiment) {
  const auto [cmd, settings] = addCommand<Settings>(
      experiment, "calibration",
      "Paper §3.2 identification comparison on the simulated TX200: BC, LM, ILM (M1), IPSO (M2), "
      "GA-MSAA (M3), EKF-QIBAS (M4), CILM (M5) over the paper's protocol (cases of 150 random "
      "samples out of 1500, 80/20 train/test). Prints the table beside the paper's numbers; with "
      "--out writes calibration.json, calibration.h5 (curves, parameters, per-point errors) and "
      "PNG figures.",
      run);
  cmd->add_option("--cases", settings->cases, "Number of random cases (paper: 10)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--samples-per-case", settings->samples_per_case,
                  "Samples per case, split 80/20 (paper: 150)")
      ->check(CLI::Range(5, 1500));
  addSeedOption(cmd, settings->seed, "Seed of the case draws and the stochastic identifiers");
  cmd->add_option("--scenario-seed", settings->scenario_seed,
                  "Seed of the simulated robot errors, poses and tracker noise")
      ->check(nonNegativeInteger());
  addChoiceOption(cmd, "--scenario", settings->scenario,
                  "Simulated scenario: paper_tx200 or geometric_only",
                  {"paper_tx200", "geometric_only"});
  addOutOption(cmd, settings->out,
               "Output directory for calibration.json/.h5 and PNGs (new or empty, or --force)");
  addForceFlag(cmd, settings->force);
  addJsonFlag(cmd, settings->json);
  addThreadsOption(cmd, settings->threads, "Worker threads for the (case, method) solves");
}

}  // namespace smoothsim::cli

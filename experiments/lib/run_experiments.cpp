// The drivers of the pipeline (pipeline.hpp): runExperiment, runExperimentUnder and
// runExperiments, which run the steps of every group — execution, then smoothing and error
// budget under each height reference — as independent tasks on threads (common/parallel_for.hpp).
// Each task writes only its own slot and reads the shared setups, so a run on N threads gives
// the results of one thread bit for bit (the FFTW planner is serialised in metrology/fft.cpp; its
// plans, from the shipped wisdom or FFTW_ESTIMATE, do not depend on timing).

#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/parallel_for.hpp"
#include "common/stopwatch.hpp"
#include "experiments/lib/budget.hpp"
#include "experiments/lib/pipeline.hpp"
#include "toolpath/error_budget.hpp"

namespace smoothsim::experiments {
namespace {

/// `progress`, callable from several threads at once (one report at a time); none stays none.
ProgressFn serialised(const ProgressFn& progress) {
  if (!progress) return {};
  auto mutex = std::make_shared<std::mutex>();
  return [progress, mutex](const std::string& text) {
    std::lock_guard<std::mutex> lock(*mutex);
    progress(text);
  };
}

/// One task of the smoothing phase: group `group` of result `result`, its own smoothing
/// (variant < 0) or the budget variant `variant` (index into toolpath::budgetVariants()).
struct SmoothTask {
  std::size_t result = 0, setup = 0, group = 0;
  int variant = -1;
};

}  // namespace

ExperimentResult runExperiment(const ExperimentConfig& input, const RunOptions& run,
                               const ProgressFn& progress) {
  return runExperimentUnder(input, run, {effectiveConfig(input, run).height_reference}, progress)
      .front();
}

std::vector<ExperimentResult> runExperimentUnder(
    const ExperimentConfig& input, const RunOptions& run,
    const std::vector<toolpath::HeightReference>& references, const ProgressFn& progress) {
  return runExperiments({input}, run, references, 1, progress);
}

std::vector<ExperimentResult> runExperiments(
    const std::vector<ExperimentConfig>& configs, const RunOptions& run,
    const std::vector<toolpath::HeightReference>& references, int threads,
    const ProgressFn& progress) {
  const ProgressFn say = serialised(progress);
  RunOptions nominal_run = run;
  nominal_run.height_reference = toolpath::HeightReference::kNominal;  // executed once, below

  // 1. Every experiment's setup (calibration scenario, robots, path, start surface).
  std::vector<std::optional<ExperimentSetup>> setups(configs.size());
  std::vector<double> prepare_s(configs.size(), 0.0);
  parallelFor(configs.size(), threads, [&](std::size_t i) {
    const auto tp = Clock::now();
    setups[i] = prepareExperiment(configs[i], nominal_run, say);
    prepare_s[i] = secondsSince(tp);
  });

  // The results, config-major and reference-minor, each with its own fitted process.
  std::vector<ExperimentResult> out;
  std::vector<std::vector<std::size_t>> result_of(configs.size());  // [config][reference k]
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const ExperimentSetup& s = *setups[i];
    const std::vector<toolpath::HeightReference> under_each =
        references.empty() ? std::vector{effectiveConfig(configs[i], run).height_reference}
                           : references;
    for (const toolpath::HeightReference reference : under_each) {
      RunOptions under = run;
      under.height_reference = reference;
      ExperimentResult r;
      r.config = effectiveConfig(configs[i], under);
      r.scenario_seed = s.config.scenario_seed;
      r.calibration_bc_rmse_m = s.calibration_bc_rmse_m;
      r.start_surface = s.start_surface;
      r.placement = s.placement;
      r.groups.resize(s.config.groups.size());
      result_of[i].push_back(out.size());
      out.push_back(std::move(r));
    }
  }

  // 2. Every group's identification and execution (shared by its references), then the group
  //    under each reference (the touch-off is one point: part of this task).
  struct GroupJob {
    std::size_t setup, group;
  };
  std::vector<GroupJob> group_jobs;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    for (std::size_t g = 0; g < setups[i]->config.groups.size(); ++g) group_jobs.push_back({i, g});
  }
  std::vector<double> execute_s(group_jobs.size(), 0.0);
  parallelFor(group_jobs.size(), threads, [&](std::size_t j) {
    const auto [i, g] = group_jobs[j];
    const auto tg = Clock::now();
    const GroupResult executed = executeGroup(*setups[i], g, say);
    for (const std::size_t r : result_of[i]) {
      out[r].groups[g] = referencedGroup(*setups[i], executed, out[r].config.height_reference);
    }
    execute_s[j] = secondsSince(tg);
  });

  // 3. Every group's smoothing under each reference and, with the budget, each variant's
  //    removal (reads only the group's execution: independent of its smoothing).
  const std::vector<toolpath::BudgetVariant>& variants = toolpath::budgetVariants();
  std::vector<SmoothTask> tasks;
  for (std::size_t j = 0; j < group_jobs.size(); ++j) {
    const auto [i, g] = group_jobs[j];
    for (const std::size_t r : result_of[i]) {
      tasks.push_back({r, i, g, -1});
      if (!run.budget) continue;
      for (std::size_t v = 0; v < variants.size(); ++v) {
        tasks.push_back({r, i, g, static_cast<int>(v)});
      }
    }
  }
  std::vector<BudgetOutcome> budget(tasks.size());
  std::vector<double> task_s(tasks.size(), 0.0);
  parallelFor(tasks.size(), threads, [&](std::size_t t) {
    const SmoothTask& task = tasks[t];
    const auto ts = Clock::now();
    GroupResult& g = out[task.result].groups[task.group];
    const removal::SimulationOptions& options = out[task.result].config.removal.options;
    if (task.variant < 0) {
      smoothGroup(*setups[task.setup], options, &g, say);  // its surfaces, metrology, summary
    } else {
      budget[t] = budgetOutcome(*setups[task.setup], options, g,
                                variants[static_cast<std::size_t>(task.variant)], say);
    }
    task_s[t] = secondsSince(ts);
  });

  // Gather: a group's time is its execution plus its own tasks (the work, not the wall).
  for (std::size_t j = 0; j < group_jobs.size(); ++j) {
    const auto [i, g] = group_jobs[j];
    for (const std::size_t r : result_of[i]) out[r].groups[g].time_s = execute_s[j];
  }
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    GroupResult& g = out[tasks[t].result].groups[tasks[t].group];
    g.time_s += task_s[t];
    if (tasks[t].variant >= 0) g.budget.push_back(std::move(budget[t]));  // in variant order
  }
  for (std::size_t i = 0; i < configs.size(); ++i) {
    for (const std::size_t r : result_of[i]) {
      out[r].time_s = prepare_s[i];
      for (const GroupResult& g : out[r].groups) out[r].time_s += g.time_s;
    }
  }
  return out;
}

}  // namespace smoothsim::experiments

#include "experiments/lib/realisations.hpp"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "common/interval.hpp"
#include "experiments/lib/sweep.hpp"

namespace smoothsim::experiments {
namespace {

using nlohmann::json;

std::size_t experimentOf(const RealisationPlan& plan, std::size_t index) {
  return index / static_cast<std::size_t>(plan.realisations);
}
int realisationOf(const RealisationPlan& plan, std::size_t index) {
  return static_cast<int>(index % static_cast<std::size_t>(plan.realisations));
}

/// The statistics of `values` under `key` (key_values, key_mean, …) into `out`; with a paper
/// value, paper_key and whether the intervals hold it.
void addStatistics(const std::string& key, const std::vector<double>& values,
                   const std::optional<double>& paper, json* out) {
  const common::SampleSummary s = common::summarize(values);
  (*out)[key + "_values"] = values;
  (*out)[key + "_mean"] = s.mean;
  (*out)[key + "_std"] = s.std;
  (*out)[key + "_ci95_low"] = s.ci95.low;
  (*out)[key + "_ci95_high"] = s.ci95.high;
  (*out)[key + "_pi95_low"] = s.pi95.low;
  (*out)[key + "_pi95_high"] = s.pi95.high;
  if (!paper) return;
  (*out)["paper_" + key] = *paper;
  (*out)["paper_" + key + "_in_ci95"] = s.ci95.contains(*paper);
  (*out)["paper_" + key + "_in_pi95"] = s.pi95.contains(*paper);
}

std::optional<double> paperReduction(const std::optional<double>& bc,
                                     const std::optional<double>& group) {
  if (!bc || !group || *bc == 0.0) return std::nullopt;
  return (*bc - *group) / *bc;
}

}  // namespace

std::size_t realisationIndex(const RealisationPlan& plan, std::size_t experiment, int r) {
  return experiment * static_cast<std::size_t>(plan.realisations) + static_cast<std::size_t>(r);
}

RunOptions realisationRunOptions(const RealisationPlan& plan, std::size_t experiment, int r) {
  RunOptions run = plan.run;
  if (r == 0) return run;
  const ExperimentConfig& c = plan.configs.at(experiment);
  run.seed = derivedSeed(plan.run.seed.value_or(c.scenario_seed),
                         static_cast<std::uint64_t>(r) * kRealisationSeedStride,
                         fmt::format("scenario seed of realisation {} of Experiment {}", r, c.id));
  return run;
}

std::string realisationCaseId(const RealisationPlan& plan, std::size_t index) {
  return fmt::format("exp{}-r{:03d}", experimentLabel(plan.configs.at(experimentOf(plan, index))),
                     realisationOf(plan, index));
}

std::string realisationInputsHash(const RealisationPlan& plan, std::size_t index) {
  const std::size_t e = experimentOf(plan, index);
  const RunOptions run = realisationRunOptions(plan, e, realisationOf(plan, index));
  return fnv1a64Hex(fmt::format(
      "smoothsim realisation inputs 2\n{}\nquick={}\nseed={}\nheight_reference={}\n",
      plan.config_texts.at(e), run.quick, run.seed ? fmt::format("{}", *run.seed) : "config",
      toolpath::heightReferenceName(plan.configs.at(e).height_reference)));
}

json realisationRecord(const RealisationPlan& plan, std::size_t index,
                       const ExperimentResult& result) {
  json groups = json::array();
  for (const GroupResult& g : result.groups) {
    groups.push_back({{"name", g.config.name},
                      {"method", g.config.method},
                      {"surface_seed", g.config.surface_seed},
                      {"initial_pv_nm", g.initial_eval.statistics.pv_m * 1e9},
                      {"initial_rms_nm", g.initial_eval.statistics.rms_m * 1e9},
                      {"final_pv_nm", g.final_eval.statistics.pv_m * 1e9},
                      {"final_rms_nm", g.final_eval.statistics.rms_m * 1e9},
                      {"path_en_mean_mm", g.path_errors.en_mean_m * 1e3},
                      {"path_tilt_rms_urad", g.path_errors.tilt_rms_rad * 1e6}});
  }
  return json{{"format", "smoothsim realisation 1"},
              {"case_id", realisationCaseId(plan, index)},
              {"experiment", result.config.id},
              {"realisation", realisationOf(plan, index)},
              {"inputs_hash", realisationInputsHash(plan, index)},
              {"scenario_seed", result.scenario_seed},
              {"groups", groups},
              {"time_s", result.time_s}};
}

RealisationRun runRealisations(const RealisationPlan& plan, const RealisationStore& store,
                               const SweepRunOptions& options, const MpiSession& mpi) {
  const auto t0 = std::chrono::steady_clock::now();
  RealisationRun out;
  out.plain.resize(plan.configs.size());
  CaseList cases;
  cases.count = plan.configs.size() * static_cast<std::size_t>(plan.realisations);
  cases.id = [&plan](std::size_t i) { return realisationCaseId(plan, i); };
  cases.rank0_only = [&plan](std::size_t i) { return realisationOf(plan, i) == 0; };
  cases.run = [&plan, &out](std::size_t i) {
    const std::size_t e = experimentOf(plan, i);
    const int r = realisationOf(plan, i);
    ExperimentResult result = runExperiment(plan.configs[e], realisationRunOptions(plan, e, r));
    json record = realisationRecord(plan, i, result);
    if (r == 0) out.plain[e] = std::move(result);  // rank 0 only; one thread per slot
    return record;
  };
  if (mpi.rank() != 0) {
    runCases(cases, {}, {}, options, mpi);
    return {};
  }
  out.records.resize(cases.count);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < cases.count; ++i) {
    std::optional<json> stored;
    if (realisationOf(plan, i) != 0) stored = store.load(i, realisationInputsHash(plan, i));
    if (stored) {
      out.records[i] = std::move(*stored);
      ++out.reused;
    } else {
      todo.push_back(i);
    }
  }
  SweepRunOptions run_options = options;
  run_options.already_done = out.reused;
  const SweepRunSummary summary = runCases(
      cases, todo,
      [&](std::size_t i, const json& record) {
        store.write(i, record);
        out.records[i] = record;
      },
      run_options, mpi);
  if (!summary.failures.empty()) {
    throw std::runtime_error(fmt::format(
        "{} of {} realisations failed (first: {}); the others are stored, a rerun with --force "
        "into the same --out retries the failed ones",
        summary.failures.size(), todo.size(), summary.failures.front()));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<json> realisationStatistics(const RealisationPlan& plan,
                                        const std::vector<json>& records) {
  std::vector<json> blocks;
  for (std::size_t e = 0; e < plan.configs.size(); ++e) {
    const ExperimentConfig& c = plan.configs[e];
    json block;
    block["n"] = plan.realisations;
    block["base_seed"] = plan.run.seed.value_or(c.scenario_seed);
    block["seed_rule"] = fmt::format(
        "realisation 0 = the plain run; realisation r >= 1 = --seed base + {}·r (scenario seed; "
        "identifier seeds + group index, surface seeds + 1 + group index)",
        kRealisationSeedStride);
    block["interval"] =
        "std: sample standard deviation (N − 1). ci95: Student t-interval of the mean, mean ± "
        "t(0.975, N−1)·std/√N. pi95: prediction interval of one further realisation, mean ± "
        "t(0.975, N−1)·std·√(1 + 1/N) — the one to hold the paper's single robot and part "
        "against. Reductions (BC − group)/BC within each realisation. N = 1: zero width.";
    json seeds = json::array();
    for (int r = 0; r < plan.realisations; ++r) {
      seeds.push_back(records.at(realisationIndex(plan, e, r)).at("scenario_seed"));
    }
    block["scenario_seeds"] = seeds;
    json groups = json::array();
    const PaperValues& bc_paper = c.groups.front().paper;
    for (std::size_t g = 0; g < c.groups.size(); ++g) {
      const GroupConfig& gc = c.groups[g];
      std::vector<double> pv, rms, pv_reduction, rms_reduction;
      for (int r = 0; r < plan.realisations; ++r) {
        const json& groups_r = records.at(realisationIndex(plan, e, r)).at("groups");
        const json& row = groups_r.at(g);
        const json& bc = groups_r.at(0);
        pv.push_back(row.at("final_pv_nm").get<double>());
        rms.push_back(row.at("final_rms_nm").get<double>());
        const double bc_pv = bc.at("final_pv_nm").get<double>();
        const double bc_rms = bc.at("final_rms_nm").get<double>();
        pv_reduction.push_back((bc_pv - pv.back()) / bc_pv);
        rms_reduction.push_back((bc_rms - rms.back()) / bc_rms);
      }
      json j{{"name", gc.name}, {"method", gc.method}};
      addStatistics("final_pv_nm", pv, gc.paper.final_pv_nm, &j);
      addStatistics("final_rms_nm", rms, gc.paper.final_rms_nm, &j);
      if (g > 0) {
        addStatistics("final_pv_reduction_vs_bc", pv_reduction,
                      paperReduction(bc_paper.final_pv_nm, gc.paper.final_pv_nm), &j);
        addStatistics("final_rms_reduction_vs_bc", rms_reduction,
                      paperReduction(bc_paper.final_rms_nm, gc.paper.final_rms_nm), &j);
      }
      groups.push_back(std::move(j));
    }
    block["groups"] = groups;
    blocks.push_back(std::move(block));
  }
  return blocks;
}

}  // namespace smoothsim::experiments

#include "experiments/cli/realisations_run.hpp"

#include <charconv>
#include <cstdio>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "experiments/cli/options.hpp"
#include "experiments/io/realisation_store.hpp"
#include "experiments/io/summary.hpp"
#include "experiments/lib/realisations.hpp"
#include "experiments/lib/simulate_config.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives

void addRealisationOptions(CLI::App* cmd, int& realisations, int& threads) {
  cmd->add_option("--realisations", realisations,
                  "Run each experiment for N realisations (robot and parts; realisation 0 = the "
                  "plain run, r >= 1 with seed base + 1000 r) through the sweep runner (--threads, "
                  "mpirun, resume into the same --out with --force) and report mean, std and 95 % "
                  "intervals per group and reduction vs BC; 1.." + std::to_string(kMaxRealisations))
      ->check(CLI::Validator(
          [](const std::string& text) {
            int n = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
            if (text.empty() || ec != std::errc() || end != text.data() + text.size() || n < 1 ||
                n > kMaxRealisations) {
              return fmt::format("must be an integer 1..{}, got {}", kMaxRealisations, text);
            }
            return std::string();
          },
          "INT in 1.." + std::to_string(kMaxRealisations)));
  addThreadsOption(cmd, threads,
                   "Worker threads: a plain run runs its groups, height references and budget "
                   "variants on them, --realisations its realisations (per MPI rank; under "
                   "mpirun the default is 1 per rank)");
}

std::optional<std::vector<ExperimentResult>> runWithRealisations(
    const RealisationArgs& a, const std::vector<std::string>& files, const RunOptions& run,
    const std::vector<toolpath::HeightReference>& references,
    std::unique_ptr<OutputDirectory>* output, nlohmann::json* summary) {
  const MpiSession mpi;
  RealisationPlan plan;
  plan.run = run;
  plan.run.height_reference.reset();  // each plan entry carries its own
  plan.realisations = a.realisations;
  const auto load = [&] {
    for (const std::string& f : files) {
      const ExperimentConfig loaded = loadExperimentConfig(f, a.max_grid_pixels);
      const std::string text = readConfigText(f);
      for (const toolpath::HeightReference reference :
           references.empty() ? std::vector{loaded.height_reference} : references) {
        RunOptions under;
        under.height_reference = reference;
        plan.configs.push_back(effectiveConfig(loaded, under));  // its own fitted process
        plan.config_texts.push_back(text);
        for (int r = 0; r < plan.realisations; ++r) {  // every derived seed fits (fail early)
          realisationRunOptions(plan, plan.configs.size() - 1, r);
        }
      }
    }
  };
  SweepRunOptions options;
  options.threads = mpi.size() > 1 && a.threads == 0 ? 1 : threadCount(a.threads);
  if (mpi.rank() != 0) {
    if (!mpi.broadcast(false)) return std::nullopt;  // rank 0 stopped first (it says why)
    try {
      load();
      runRealisations(plan, {}, options, mpi);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "smoothsim: error: rank %d: %s\n", mpi.rank(), e.what());
      mpi.abort(1);
    }
    return std::nullopt;
  }
  try {
    load();
    *output = std::make_unique<OutputDirectory>(a.out_dir, a.force);  // locked for the run
  } catch (...) {
    mpi.broadcast(false);  // the other ranks stop too
    throw;
  }
  mpi.broadcast(true);
  if (!a.quiet) {
    options.log = [](const std::string& line) { std::fprintf(stderr, "realisations: %s\n", line.c_str()); };
  }
  RealisationRun done = runRealisations(plan, realisationStore(plan, a.out_dir), options, mpi);
  *summary = summaryJson(done.plain, run.quick);
  const std::vector<nlohmann::json> blocks = realisationStatistics(plan, done.records);
  for (std::size_t e = 0; e < blocks.size(); ++e) (*summary)["experiments"][e]["realisations"] = blocks[e];
  if (options.log) {
    options.log(fmt::format("{} realisations ({} stored ones reused) in {:.1f} s on {} rank(s) x {} thread(s)",
                            done.records.size(), done.reused, done.wall_s, mpi.size(), options.threads));
  }
  return std::move(done.plain);
}

}  // namespace smoothsim::cli

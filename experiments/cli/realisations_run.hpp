#pragma once
// `experiment run --realisations N [--threads T]` (experiments/lib/realisations.hpp): the options
// and the run on threads and MPI ranks, for command_experiment_run.cpp.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/cli/cli_util.hpp"
#include "experiments/lib/pipeline.hpp"

namespace smoothsim::cli {

/// Adds --realisations (an integer 1..kMaxRealisations) and --threads (>= 1; not given: 0).
void addRealisationOptions(CLI::App* cmd, int& realisations, int& threads);

/// What the realisations run takes from the command line.
struct RealisationArgs {
  int realisations = 1;  ///< N >= 1
  int threads = 0;       ///< worker threads per process (rank), >= 1; 0: every core (1 per rank
                         ///< under mpirun)
  bool quiet = false;    ///< no progress lines
  bool force = false;    ///< write into an existing --out (and reuse its stored realisations)
  std::string out_dir;
  std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels;  ///< --max-grid-pixels
};

/// Every rank loads the configs `files`; rank 0 takes the output directory (`*output`, locked
/// for the run), runs the plain runs and hands out the other realisations, the others serve it.
/// Each experiment runs under each of `references` (empty: its config's own), as its own set of
/// realisations (`--height-reference both`: nominal, then touch_off per experiment).
/// Rank 0 returns the plain results (realisation 0 of each experiment and reference) and sets
/// `*summary` to their summary.json with each one's realisations block; other ranks return
/// nullopt.
std::optional<std::vector<experiments::ExperimentResult>> runWithRealisations(
    const RealisationArgs& a, const std::vector<std::string>& files,
    const experiments::RunOptions& run,
    const std::vector<toolpath::HeightReference>& references,
    std::unique_ptr<OutputDirectory>* output, nlohmann::json* summary);

}  // namespace smoothsim::cli

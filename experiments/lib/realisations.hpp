#pragma once
// `experiment run --realisations N` (issue 15 item 3): how much of a reduction vs BC is the
// simulated robot and the part, and how much is compensation? Each experiment is run for N
// realisations, each a new simulated robot (scenario seed; the identifiers' seeds follow it) and
// new parts (the groups' surface seeds), all derived from one base seed; per group and per
// reduction vs BC the mean, the sample standard deviation and 95 % intervals
// (common/interval.hpp) are reported beside the paper's value.
//
// Seeds: realisation 0 is the plain run (the config's seeds, or --seed as given), so N = 1 is
// the plain run bit for bit. Realisation r ≥ 1 runs with --seed = base + r·kRealisationSeedStride
// (base = --seed, else the config's calibration.seed; pipeline.hpp's derivedSeed: an overflow is
// an error, never a wrap): scenario seed s, identifier seeds s + group, surface seeds s + 1 +
// group, so no two realisations share a seed.
//
// The realisations are cases of the sweep runner (sweep_runner.hpp: threads, MPI ranks); each
// case's record is stored (RealisationStore), so a rerun into the same folder skips the stored
// realisations of the same inputs (resume). The plain runs are always computed, on rank 0: their
// full results (surfaces, paths) feed experiments.h5 and the report.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/lib/pipeline.hpp"
#include "experiments/lib/sweep_runner.hpp"

namespace smoothsim::experiments {

/// Seed distance between realisations: more than the seeds one realisation uses (1 + groups).
constexpr std::uint64_t kRealisationSeedStride = 1000;
/// At most this many realisations (`--realisations`; a bigger N is surely a typo).
constexpr int kMaxRealisations = 10000;

struct RealisationPlan {
  /// As loaded (loadExperimentConfig), each under the height reference it runs with (one entry
  /// per config and reference: `--height-reference both` gives two, effectiveConfig's fitted
  /// process for each). plan.run.height_reference stays unset.
  std::vector<ExperimentConfig> configs;
  std::vector<std::string> config_texts;  ///< each config file's text (the inputs hash)
  RunOptions run;                         ///< of the plain run (--quick, --seed)
  int realisations = 1;                   ///< N per experiment, 1..kMaxRealisations
};

/// Case index of realisation r of experiment e: e·N + r (CaseList order).
std::size_t realisationIndex(const RealisationPlan& plan, std::size_t experiment, int r);

/// The run options of realisation r of experiment e (r = 0: plan.run). Throws
/// std::invalid_argument when a derived seed exceeds uint64.
RunOptions realisationRunOptions(const RealisationPlan& plan, std::size_t experiment, int r);

/// "expI-r003" (nominal), "expI_touch_off-r003" (experimentLabel).
std::string realisationCaseId(const RealisationPlan& plan, std::size_t index);

/// FNV-1a 64 (hex) of what a realisation depends on: the config text, --quick, its seed, the
/// height reference.
std::string realisationInputsHash(const RealisationPlan& plan, std::size_t index);

/// The record of one realisation (JSON, the case file's content and what MPI ranks send):
/// case_id, experiment, realisation, inputs_hash, scenario_seed, and per group name, method,
/// surface_seed, initial/final PV and rms [nm], path_en_mean_mm, path_tilt_rms_urad, with the
/// names of summary.json.
nlohmann::json realisationRecord(const RealisationPlan& plan, std::size_t index,
                                 const ExperimentResult& result);

/// Where the records are kept (experiments/io/realisation_store.hpp).
struct RealisationStore {
  /// The stored record of case `index` if there is one with `inputs_hash`, else nullopt.
  std::function<std::optional<nlohmann::json>(std::size_t index, const std::string& inputs_hash)>
      load;
  CaseWriter write;  ///< stores a finished record
};

struct RealisationRun {
  std::vector<ExperimentResult> plain;  ///< realisation 0 of each experiment, complete
  std::vector<nlohmann::json> records;  ///< every realisation's record, in case order
  std::size_t reused = 0;               ///< records taken from the store (not recomputed)
  double wall_s = 0.0;
};

/// Rank 0: runs every realisation not in the store (and every plain run) on this rank's threads
/// and the other ranks, storing each record as it arrives. Throws std::runtime_error when a
/// realisation fails (the finished ones stay stored). Other ranks serve rank 0 and return an
/// empty RealisationRun.
RealisationRun runRealisations(const RealisationPlan& plan, const RealisationStore& store,
                               const SweepRunOptions& options, const MpiSession& mpi);

/// Per experiment (plan order) the realisations block of summary.json: n, base seed, the
/// interval conventions, the scenario seeds, and per group for final_pv_nm, final_rms_nm,
/// final_pv_reduction_vs_bc and final_rms_reduction_vs_bc (each realisation's group vs its own
/// BC): <key>_values, _mean, _std, _ci95_low, _ci95_high, _pi95_low, _pi95_high, and where the
/// paper gives it paper_<key> with paper_<key>_in_ci95 / _in_pi95.
std::vector<nlohmann::json> realisationStatistics(const RealisationPlan& plan,
                                                  const std::vector<nlohmann::json>& records);

}  // namespace smoothsim::experiments

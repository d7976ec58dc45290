// `smoothsim sweep --config sweep.toml --out DIR`: a parameter sweep over any keys of an
// experiment config (experiments/lib/sweep.hpp), run on threads and MPI ranks
// (experiments/sweep_runner.hpp), one result file per case, resumable, the table assembled at
// the end (experiments/sweep_store.hpp).

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/io/output_dir.hpp"
#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/io/sweep_report.hpp"
#include "experiments/io/sweep_store.hpp"
#include "experiments/lib/sweep.hpp"
#include "experiments/lib/sweep_runner.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string config;
  std::string out_dir;
  int threads = 1;
  bool force = false;
  bool quick = false;
  bool json = false;
  bool quiet = false;
  bool assemble = false;
  std::string shard;  ///< "i/n"
};

/// "i/n" → (i, n) with 0 ≤ i < n.
std::pair<std::size_t, std::size_t> parseShard(const std::string& text) {
  std::size_t i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%zu%c%zu%c", &i, &slash, &n, &extra) != 3 || slash != '/' ||
      n == 0 || i >= n || text.find('-') != std::string::npos) {
    throw UsageError("--shard '" + text + "': expected i/n with 0 <= i < n (e.g. 0/4)");
  }
  return {i, n};
}

/// The cases this run computes: missing ones, and stale ones with --force (else an error).
std::vector<std::size_t> casesToRun(const SweepSpec& spec, const fs::path& dir,
                                    const std::optional<std::pair<std::size_t, std::size_t>>& shard,
                                    bool force, std::size_t* done) {
  std::vector<std::size_t> todo;
  std::vector<std::string> stale;
  for (const SweepCase& c : spec.cases) {
    if (shard && c.index % shard->second != shard->first) continue;
    switch (sweepCaseState(dir, c)) {
      case SweepCaseState::kDone: ++*done; break;
      case SweepCaseState::kMissing: todo.push_back(c.index); break;
      case SweepCaseState::kStale:
        stale.push_back(c.id);
        todo.push_back(c.index);
        break;
    }
  }
  if (!stale.empty() && !force) {
    throw UsageError(fmt::format(
        "{}: the result of case {}{} was computed from other inputs ({} or {} changed since); "
        "rerun with --force to recompute, or use another --out",
        sweepCasePath(dir, spec.cases.front()).parent_path().string(), stale.front(),
        stale.size() > 1 ? fmt::format(" (and {} more)", stale.size() - 1) : std::string(),
        spec.path, spec.base_path));
  }
  return todo;
}

/// Writes results.csv / results.h5 and report/index.html from the case files (rank 0, from the
/// stored records only: a resumed or MPI sweep writes the same) and prints where (or the JSON
/// rows).
void assembleAndReport(const SweepSpec& spec, const fs::path& dir, const SweepArgs& a,
                       const std::string& what) {
  const SweepTable table = assembleSweepTable(spec, dir);
  const std::vector<fs::path> files = writeSweepTable(spec, table, dir);
  const fs::path page = writeSweepReport(spec, table, dir);
  if (a.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& row : table.rows) {
      nlohmann::json r;
      for (std::size_t c = 0; c < table.columns.size(); ++c) r[table.columns[c]] = row[c];
      rows.push_back(std::move(r));
    }
    printJson(rows);
    return;
  }
  std::printf("%s: %zu cases x %zu groups -> %s, %s, %s\n", what.c_str(), spec.cases.size(),
              spec.groups.size(), files[0].string().c_str(), files[1].string().c_str(),
              page.string().c_str());
}

void sweepCommand(const SweepArgs& a) {
  const MpiSession mpi;
  SweepRunOptions options;
  options.threads = a.threads;
  if (mpi.rank() != 0) {
    if (!mpi.broadcast(false)) return;  // rank 0 stopped before running (it says why)
    try {
      const SweepSpec spec = loadSweep(a.config, a.quick);
      runCases(sweepCaseList(spec), {}, {}, options, mpi);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "smoothsim: error: rank %d: %s\n", mpi.rank(), e.what());
      mpi.abort(1);
    }
    return;
  }
  const fs::path dir(a.out_dir);
  SweepSpec spec;
  std::vector<std::size_t> todo;
  std::size_t done = 0;
  std::optional<std::pair<std::size_t, std::size_t>> shard;
  std::optional<smoothsim::io::OutputDirLock> lock;  // a whole sweep owns DIR; a job array's shards share it
  try {
    if (a.threads < 1) throw UsageError(fmt::format("--threads {}: expected >= 1", a.threads));
    if (!a.shard.empty()) shard = parseShard(a.shard);
    if (a.assemble && shard) throw UsageError("--assemble and --shard exclude each other");
    spec = loadSweep(a.config, a.quick);
    if (!a.assemble) {
      if (fs::exists(dir) && !fs::is_empty(dir) && !fs::exists(dir / "cases") && !a.force) {
        throw UsageError(dir.string() + ": exists and is not a sweep's output folder "
                         "(no cases/); use --force to write into it, or another --out");
      }
      fs::create_directories(dir / "cases");
      if (!shard) {
        lock.emplace(dir);  // io::OutputDirBusy (exit 2) while another sweep runs into DIR
        if (a.force) smoothsim::io::removeStaleTemporaries(dir);
      }
      todo = casesToRun(spec, dir, shard, a.force, &done);
    }
  } catch (...) {
    mpi.broadcast(false);  // the other ranks stop too
    throw;
  }
  mpi.broadcast(!a.assemble);
  if (a.assemble) {
    assembleAndReport(spec, dir, a, "sweep assembled");
    return;
  }

  options.already_done = done;
  if (!a.quiet) {
    options.log = [](const std::string& line) {
      std::fprintf(stderr, "sweep: %s\n", line.c_str());
      std::fflush(stderr);
    };
    options.log(fmt::format(
        "{} cases of {}{}; {} already done (skipped), {} to run on {} rank(s) x {} thread(s)",
        spec.cases.size(), spec.base_path,
        shard ? fmt::format(", shard {}", a.shard) : std::string(), done, todo.size(),
        mpi.size(), a.threads));
  }
  const SweepRunSummary summary = runCases(
      sweepCaseList(spec), todo,
      [&](std::size_t i, const nlohmann::json& record) { writeSweepCase(dir, spec.cases.at(i), record); },
      options, mpi);
  if (!summary.failures.empty()) {
    throw std::runtime_error(fmt::format(
        "{} of {} cases failed (first: {}); the others are saved, a rerun retries the failed ones",
        summary.failures.size(), todo.size(), summary.failures.front()));
  }
  if (options.log) options.log(fmt::format("{} cases run in {:.1f} s", summary.finished, summary.wall_s));
  if (shard) {
    std::printf("sweep shard %s: %zu cases run, %zu already done; when every shard is done: "
                "smoothsim sweep --config %s --out %s --assemble\n",
                a.shard.c_str(), summary.finished, done, a.config.c_str(), a.out_dir.c_str());
    return;
  }
  assembleAndReport(spec, dir, a, fmt::format("sweep done ({} run, {} skipped, {:.1f} s)",
                                              summary.finished, done, summary.wall_s));
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  const auto [cmd, args] = addCommand<SweepArgs>(
      app, "sweep",
      "Parameter sweep over any keys of an experiment config (grid or list of cases) on threads "
      "and MPI ranks; one result file per case, resumable; table DIR/results.csv + .h5, "
      "report DIR/report/index.html",
      sweepCommand);
  cmd->footer(
      "Runs on --threads N in one process, or under mpirun -np N (rank 0 hands out the cases\n"
      "dynamically and works too; MPI is initialized only under an MPI launcher). Each case is\n"
      "written to DIR/cases/<case-id>.json as it finishes (temporary name, fsync, rename); a\n"
      "rerun skips finished cases (resume after a crash or a cancelled job). At the end the table\n"
      "DIR/results.csv and DIR/results.h5 (one row per case and group: PV/rms initial and final\n"
      "[nm], reduction vs BC, e_n rms [mm], time_s) is assembled from the case files, and\n"
      "DIR/report/index.html from it: final PV/rms per group against each swept key, a heat\n"
      "map of each group's final rms for two keys, the best case of each group (lowest final\n"
      "rms) marked, the table of all cases, the inputs.\n\n"
      "Sweep file (TOML; example experiments/configs/sweep_example.toml):\n"
      "  [sweep]\n"
      "  base = \"exp3.toml\"          # experiment config, relative to the sweep file\n"
      "  groups = [\"BC\", \"CILM\"]     # optional: run only these [[group]]s (default all)\n"
      "  [grid]                      # cartesian product (the first key varies slowest)\n"
      "  \"tool.pad_diameter_mm\" = [20, 30]\n"
      "  \"process.pitch_mm\" = [4, 6]\n"
      "or, instead of [grid], a list of cases:\n"
      "  [[case]]\n"
      "  \"tool.pad_diameter_mm\" = 20\n"
      "  \"group.CILM.method\" = \"ILM\"\n"
      "Keys: any 'section.key' of the experiment config format (experiments/README.md), e.g.\n"
      "tool.pad_diameter_mm, tool.nominal_compression_mm, process.pitch_mm, process.passes,\n"
      "calibration.seed; 'group.<name>.<key>' for one [[group]] (group.CILM.method = \"ILM\"),\n"
      "'group.<key>' for every group (group.surface_seed). Unknown keys, wrong types and\n"
      "out-of-range values are errors naming the sweep file, the key and its line. With --quick,\n"
      "keys that [quick] replaces (process.step_mm, surface.spacing_mm) are errors: sweep\n"
      "quick.step_mm, quick.spacing_mm instead.\n"
      "Case ids: c<index>-<hash of the case's values>. A stored case whose inputs (the effective\n"
      "config, --quick, the groups) differ from the current ones is an error unless --force.\n"
      "Job arrays: each task runs --shard i/n (cases with index % n == i); then --assemble.\n"
      "A sweep without --shard locks DIR (DIR/.smoothsim.lock): a second one into DIR exits 2\n"
      "naming the first's process; shards share DIR (each writes only its own case files).\n"
      "With --force, temporaries a killed sweep left in DIR are removed.");
  cmd->add_option("--config", args->config, "Sweep file (TOML)")->required();
  cmd->add_option("--out", args->out_dir,
                  "Output directory (cases/, results.csv, results.h5, report/)")
      ->required();
  cmd->add_option("--threads", args->threads,
                  "Worker threads per process (per MPI rank), >= 1 (default 1)");
  cmd->add_flag("--force", args->force,
                "Recompute cases whose stored result came from other inputs; write into an "
                "existing folder that is not a sweep's");
  cmd->add_flag("--quick", args->quick, "Run every case with its config's [quick] settings");
  cmd->add_option("--shard", args->shard,
                  "Run only cases with index % n == i (i/n, e.g. a Slurm array task: "
                  "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT); no table at the end");
  cmd->add_flag("--assemble", args->assemble,
                "Only assemble results.csv / results.h5 and report/ from the case files (after the "
                "shards)");
  addJsonFlag(cmd, args->json);
  addQuietFlag(cmd, args->quiet);
}

}  // namespace smoothsim::cli

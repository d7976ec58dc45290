#pragma once
// Running independent cases — the cases of a sweep (experiments/lib/sweep.hpp), the realisations
// of `experiment run --realisations` (realisations.hpp) — in one process with worker threads, and
// across processes and machines with MPI (OpenMPI; `mpirun -np N smoothsim sweep ...`).
//
// Threads: the cases are independent and the core is re-entrant (no globals; the only shared
// state is FFTW's planner, which metrology/fft.cpp serializes with a mutex: plans are created
// and destroyed under it, only fftw_execute runs concurrently, FFTW manual §5.4). With the
// default plans (the shipped wisdom's, else FFTW_ESTIMATE's; metrology/fft.hpp) the results are
// bit-identical to a one-thread run.
//
// MPI: master/worker. Rank 0 hands out the cases dynamically: a rank asks for the next case
// whenever one of its threads is free and sends the result back; rank 0 writes every case file
// (so only rank 0 needs the output folder; every rank reads the sweep and base config). Rank 0
// works too: its worker threads take cases from the same queue while its main thread serves the
// other ranks. Only the main thread of a rank calls MPI (MPI_THREAD_FUNNELED).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/lib/sweep.hpp"

namespace smoothsim::experiments {

/// MPI for the lifetime of the object, initialized only when the process was started by an MPI
/// launcher (mpirun/mpiexec/srun set OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE); a plain run is
/// one process of rank 0 and touches no MPI. MPI_Finalize in the destructor.
class MpiSession {
 public:
  /// True when an MPI launcher started this process.
  static bool launchedByMpi();
  MpiSession();  ///< MPI_Init_thread (FUNNELED) if launchedByMpi()
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool active() const { return active_; }
  /// Rank 0 sends `ok` to every rank; the others return what rank 0 sent. Without MPI: `ok`.
  bool broadcast(bool ok) const;
  /// Ends every rank (MPI_Abort) after a fatal error on one; without MPI it returns.
  void abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

/// Runs one case: its config (sweepCaseConfig), prepareExperiment once, then executeGroup and
/// smoothGroup for each group of the sweep. Returns the case record (the case file's content):
/// case_id, case_index, inputs_hash, values, and per group the columns of sweepGroupColumns().
nlohmann::json runSweepCase(const SweepSpec& spec, const SweepCase& c);

/// What the runner works through: `count` independent cases; case i is computed by run(i) into
/// a JSON record. Every rank builds the same list (from the same inputs), so an index names the
/// same case everywhere. A sweep is one (sweepCaseList); the realisations of `experiment run
/// --realisations` are another (experiments/lib/realisations.hpp).
struct CaseList {
  std::size_t count = 0;
  std::function<std::string(std::size_t)> id;      ///< names case i in progress lines and failures
  std::function<nlohmann::json(std::size_t)> run;  ///< computes case i; a throw = the case failed
  /// Cases that only rank 0's own threads take (a result that must stay in rank 0's process);
  /// empty: every case may go to any rank.
  std::function<bool(std::size_t)> rank0_only;
};

/// The cases of a sweep: id = SweepCase::id, run = runSweepCase.
CaseList sweepCaseList(const SweepSpec& spec);

struct SweepRunOptions {
  int threads = 1;  ///< worker threads per process (rank), >= 1
  /// Progress lines (case done, n/total, ETA; failures), called on rank 0 only, serialized.
  std::function<void(const std::string&)> log;
  std::size_t already_done = 0;  ///< cases finished before this run (for the n/total count)
};

struct SweepRunSummary {
  std::size_t finished = 0;           ///< cases run and written in this run
  std::vector<std::string> failures;  ///< "case id: message", one per failed case
  double wall_s = 0.0;
};

/// Stores one finished case (index into the CaseList, its record); called on rank 0,
/// serialized. The sweep passes experiments/io/sweep_store.hpp's writeSweepCase. A throw counts
/// as a failed case.
using CaseWriter = std::function<void(std::size_t index, const nlohmann::json& record)>;

/// Rank 0: runs the cases `todo` (indices into `cases`) on this rank's threads and on the
/// other ranks, and stores each result with `write` as it arrives. A failing case is
/// reported and not written (a rerun retries it). Other ranks: serve rank 0 until it has no
/// case left (`todo` and `write` unused). Every rank returns when all cases are done.
SweepRunSummary runCases(const CaseList& cases, const std::vector<std::size_t>& todo,
                         const CaseWriter& write, const SweepRunOptions& options,
                         const MpiSession& mpi);

}  // namespace smoothsim::experiments

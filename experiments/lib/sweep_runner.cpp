#include "experiments/lib/sweep_runner.hpp"

#include <cassert>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <mpi.h>
#include <fmt/format.h>

#include "common/stopwatch.hpp"
#include "experiments/lib/utc_now.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

using nlohmann::json;
// Message tags of the master/worker protocol. Every message is text (JSON) or one int64.
constexpr int kTagRequest = 1;   // worker -> 0: a thread is free, send a case (empty)
constexpr int kTagCase = 2;      // 0 -> worker: int64 case index, -1 = none left
constexpr int kTagDone = 3;      // worker -> 0: JSON {index, ok, record | error}
constexpr int kTagFinished = 4;  // worker -> 0: this rank ran its last case (empty)

/// A finished case, as its thread reports it.
struct Outcome {
  std::size_t index = 0;
  bool ok = false;
  json record;        ///< when ok
  std::string error;  ///< when not
};

Outcome runSafely(const CaseList& cases, std::size_t index) {
  Outcome o;
  o.index = index;
  try {
    o.record = cases.run(index);
    o.ok = true;
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

json outcomeJson(const Outcome& o) {
  json j{{"index", o.index}, {"ok", o.ok}};
  if (o.ok) j["record"] = o.record;
  else j["error"] = o.error;
  return j;
}

Outcome outcomeFromJson(const json& j) {
  Outcome o;
  o.index = j.at("index").get<std::size_t>();
  o.ok = j.at("ok").get<bool>();
  if (o.ok) o.record = j.at("record");
  else o.error = j.at("error").get<std::string>();
  return o;
}

void sendText(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string receiveText(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

/// Rank 0's side: the queues of cases (rank 0's own, and any rank's), and what happens when one
/// is finished (write, report).
class Master {
 public:
  Master(const CaseList& cases, const std::vector<std::size_t>& todo, const CaseWriter& write,
         const SweepRunOptions& options)
      : cases_(cases), total_(todo.size()), write_(write), options_(options), t0_(Clock::now()) {
    for (const std::size_t i : todo) {
      (cases.rank0_only && cases.rank0_only(i) ? own_ : shared_).push_back(i);
    }
  }

  /// The next case for a thread of rank 0 (`rank0`: its own cases first) or of another rank.
  std::optional<std::size_t> next(bool rank0) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::deque<std::size_t>& queue = rank0 && !own_.empty() ? own_ : shared_;
    if (queue.empty()) return std::nullopt;
    const std::size_t i = queue.front();
    queue.pop_front();
    return i;
  }

  void finished(const Outcome& o, int rank) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::string id = cases_.id(o.index);
    std::string problem = o.error;
    if (o.ok) {
      try {
        write_(o.index, o.record);
      } catch (const std::exception& e) {
        problem = e.what();
      }
    }
    ++seen_;
    if (!problem.empty()) {
      summary_.failures.push_back(id + ": " + problem);
      say(fmt::format("case {} FAILED (rank {}): {}", id, rank, problem));
      return;
    }
    ++summary_.finished;
    const double elapsed = secondsSince(t0_);
    const std::size_t left = total_ - seen_;
    say(fmt::format("[{}/{}] case {} done in {:.1f} s (rank {}); {} left, ETA {:.0f} s",
                    options_.already_done + summary_.finished, cases_.count, id,
                    o.record.value("time_s", 0.0), rank, left,
                    elapsed / static_cast<double>(seen_) * static_cast<double>(left)));
  }

  SweepRunSummary summary() {
    summary_.wall_s = secondsSince(t0_);
    return summary_;
  }

 private:
  void say(const std::string& line) const {
    if (options_.log) options_.log(line);
  }
  const CaseList& cases_;
  std::size_t total_;
  const CaseWriter& write_;
  const SweepRunOptions& options_;
  Clock::time_point t0_;
  std::mutex mutex_;
  std::deque<std::size_t> own_, shared_;
  std::size_t seen_ = 0;
  SweepRunSummary summary_;
};

/// A rank > 0: its main thread fetches a case from rank 0 whenever a thread is free, hands it
/// over, and sends each outcome back.
void serveAsWorker(const CaseList& cases, int threads) {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<long long> inbox;  // case indices for the threads, -1 = stop
  std::deque<Outcome> outbox;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      while (true) {
        long long index = -1;
        {
          std::unique_lock<std::mutex> lock(mutex);
          cv.wait(lock, [&] { return !inbox.empty(); });
          index = inbox.front();
          inbox.pop_front();
        }
        if (index < 0) return;
        Outcome o = runSafely(cases, static_cast<std::size_t>(index));
        {
          const std::lock_guard<std::mutex> lock(mutex);
          outbox.push_back(std::move(o));
        }
        cv.notify_all();
      }
    });
  }
  int in_flight = 0;
  bool exhausted = false;
  while (true) {
    while (!exhausted && in_flight < threads) {
      MPI_Send(nullptr, 0, MPI_CHAR, 0, kTagRequest, MPI_COMM_WORLD);
      long long index = -1;
      MPI_Recv(&index, 1, MPI_LONG_LONG, 0, kTagCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (index < 0) {
        exhausted = true;
        break;
      }
      {
        const std::lock_guard<std::mutex> lock(mutex);
        inbox.push_back(index);
      }
      cv.notify_all();
      ++in_flight;
    }
    if (in_flight == 0) break;
    Outcome o;
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return !outbox.empty(); });
      o = std::move(outbox.front());
      outbox.pop_front();
    }
    --in_flight;
    sendText(outcomeJson(o).dump(), 0, kTagDone);
  }
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kTagFinished, MPI_COMM_WORLD);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (int t = 0; t < threads; ++t) inbox.push_back(-1);
  }
  cv.notify_all();
  for (std::thread& t : pool) t.join();
}

/// Rank 0's main thread: answers the other ranks until each has finished. Polls (MPI_Iprobe
/// and a short sleep) instead of a blocking receive, which would spin a core that rank 0's
/// own worker threads need.
void serveWorkers(Master& master, int size) {
  int finished_ranks = 0;
  while (finished_ranks < size - 1) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    const std::string text = receiveText(status);
    if (status.MPI_TAG == kTagRequest) {
      const std::optional<std::size_t> index = master.next(false);
      long long reply = index ? static_cast<long long>(*index) : -1;
      MPI_Send(&reply, 1, MPI_LONG_LONG, status.MPI_SOURCE, kTagCase, MPI_COMM_WORLD);
    } else if (status.MPI_TAG == kTagDone) {
      master.finished(outcomeFromJson(json::parse(text)), status.MPI_SOURCE);
    } else if (status.MPI_TAG == kTagFinished) {
      ++finished_ranks;
    }
  }
}

}  // namespace

bool MpiSession::launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

MpiSession::MpiSession() {
  if (!launchedByMpi()) return;
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    throw std::runtime_error("MPI_Init_thread failed");
  }
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_FUNNELED) {
    abort(1);  // no MPI library of Debian's does this; say so rather than misbehave
  }
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

bool MpiSession::broadcast(bool ok) const {
  if (!active_) return ok;
  int flag = ok ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag != 0;
}

void MpiSession::abort(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
}

json runSweepCase(const SweepSpec& spec, const SweepCase& c) {
  const auto t0 = Clock::now();
  const ExperimentConfig config = sweepCaseConfig(spec, c);
  RunOptions run;
  run.quick = spec.quick;
  const ExperimentSetup setup = prepareExperiment(config, run);
  const double prepare_s = secondsSince(t0);
  json groups = json::array();
  std::optional<json> bc;
  for (const std::size_t gi : spec.groups) {
    const auto tg = Clock::now();
    GroupResult g = executeGroup(setup, gi);
    smoothGroup(setup, setup.config.removal.options, &g);
    json row{{"group", g.config.name},
             {"method", g.config.method},
             {"surface_seed", g.config.surface_seed},
             {"calibration_test_rmse_mm", g.calibration_test_rmse_m
                                              ? json(*g.calibration_test_rmse_m * 1e3)
                                              : json(nullptr)},
             {"path_en_rms_mm", g.path_errors.en_rms_m * 1e3},
             {"initial_pv_nm", g.initial_eval.statistics.pv_m * 1e9},
             {"initial_rms_nm", g.initial_eval.statistics.rms_m * 1e9},
             {"final_pv_nm", g.final_eval.statistics.pv_m * 1e9},
             {"final_rms_nm", g.final_eval.statistics.rms_m * 1e9},
             {"time_s", secondsSince(tg)}};
    if (!bc && g.config.baseline()) bc = row;
    groups.push_back(std::move(row));
  }
  // (BC − group)/BC of the same case, as summary.json's reduction_vs_bc; null without BC.
  for (json& row : groups) {
    for (const char* stat : {"pv", "rms"}) {
      const std::string key = fmt::format("final_{}_nm", stat);
      const double b = bc ? (*bc)[key].get<double>() : 0.0;
      row[fmt::format("final_{}_reduction_vs_bc", stat)] =
          b != 0.0 ? json((b - row[key].get<double>()) / b) : json(nullptr);
    }
  }
  json values = json::object();
  for (std::size_t k = 0; k < spec.keys.size(); ++k) values[spec.keys[k]] = c.values[k];
  return json{{"format", "smoothsim sweep case 1"},
              {"case_id", c.id},
              {"case_index", c.index},
              {"inputs_hash", c.inputs_hash},
              {"sweep_file", spec.path},
              {"base_config", spec.base_path},
              {"fidelity", spec.quick ? "quick" : "default"},
              {"values", values},
              {"groups", groups},
              {"prepare_time_s", prepare_s},
              {"time_s", secondsSince(t0)},
              {"git_revision", kGitRevision},
              {"finished_utc", utcNow()}};
}

CaseList sweepCaseList(const SweepSpec& spec) {
  CaseList cases;
  cases.count = spec.cases.size();
  cases.id = [&spec](std::size_t i) { return spec.cases.at(i).id; };
  cases.run = [&spec](std::size_t i) { return runSweepCase(spec, spec.cases.at(i)); };
  return cases;
}

SweepRunSummary runCases(const CaseList& cases, const std::vector<std::size_t>& todo,
                         const CaseWriter& write, const SweepRunOptions& options,
                         const MpiSession& mpi) {
  assert(options.threads >= 1);  // the command checks it before the ranks start
  if (mpi.rank() != 0) {
    serveAsWorker(cases, options.threads);
    return {};
  }
  Master master(cases, todo, write, options);
  std::vector<std::thread> pool;
  for (int t = 0; t < options.threads; ++t) {
    pool.emplace_back([&] {
      while (const std::optional<std::size_t> index = master.next(true)) {
        master.finished(runSafely(cases, *index), 0);
      }
    });
  }
  if (mpi.size() > 1) serveWorkers(master, mpi.size());
  for (std::thread& t : pool) t.join();
  return master.summary();
}

}  // namespace smoothsim::experiments

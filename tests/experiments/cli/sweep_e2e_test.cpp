// End-to-end tests of `smoothsim sweep` through the real binary (experiments/lib/sweep.hpp):
//   sweep_e2e_test mpi_equals_one_process SMOOTHSIM CONFIG_DIR MPIRUN
//     a 4-case --quick sweep under `mpirun --allow-run-as-root --oversubscribe -np 2` and on 2
//     threads gives the one-process table (every column but the timing one, byte for byte) and
//     the same report/ (page and figures, byte for byte);
//     exit 77 (ctest SKIP) when MPIRUN is empty.
//   sweep_e2e_test kill_and_resume SMOOTHSIM CONFIG_DIR MPIRUN
//     a run SIGKILLed once its first case file appears leaves only complete case files; the
//     rerun skips them (their files are not rewritten, the log counts them) and its table equals
//     the uninterrupted one, and so does its report/ (byte for byte).

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

int g_failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++g_failures;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Starts `args` with stdout+stderr into `log`; returns the pid.
pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::_Exit(127);
  }
  return pid;
}

int wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& log) {
  const int rc = wait(start(args, log));
  if (rc != 0) std::printf("command failed (%d), log %s:\n%s\n", rc, log.c_str(), readText(log).c_str());
  return rc;
}

/// results.csv without the timing column (time_s).
std::string tableWithoutTiming(const fs::path& dir) {
  std::istringstream in(readText(dir / "results.csv"));
  std::string line, out;
  long timing = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (timing < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "time_s") timing = static_cast<long>(i);
      }
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (static_cast<long>(i) != timing) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

/// Every file of DIR/report/ (the sweep report: page and figures), name → content.
std::map<std::string, std::string> reportFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir / "report")) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir / "report")) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir / "report").string()] = readText(e.path());
  }
  return files;
}

/// The case files (not the temporaries, which start with '.') and their modification times.
std::map<std::string, long long> caseFiles(const fs::path& dir) {
  std::map<std::string, long long> files;
  if (!fs::exists(dir / "cases")) return files;
  for (const auto& e : fs::directory_iterator(dir / "cases")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.' || e.path().extension() != ".json") continue;
    struct stat st {};
    ::stat(e.path().c_str(), &st);
    files[name] = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  }
  return files;
}

struct Setup {
  std::string smoothsim, configs, mpirun;
  fs::path work;
  std::string sweep;  ///< the sweep file

  std::vector<std::string> sweepArgs(const fs::path& out) const {
    return {smoothsim, "sweep", "--config", sweep, "--out", out.string(), "--quick"};
  }
  /// The uninterrupted one-process run.
  std::string reference() const {
    if (run(sweepArgs(work / "one"), work / "one.log") != 0) return "";
    return tableWithoutTiming(work / "one");
  }
};

int mpiEqualsOneProcess(const Setup& s) {
  if (s.mpirun.empty()) {
    std::printf("SKIP: no mpirun on this machine (run.sh installs openmpi-bin)\n");
    return 77;
  }
  const std::string one = s.reference();
  check(!one.empty() && std::count(one.begin(), one.end(), '\n') == 1 + 4 * 2,
        "one-process table: header + 4 cases x 2 groups");
  // Under ./run.sh sanitize: OpenMPI's MCA components (dlopen'ed, unloaded at MPI_Finalize)
  // leave allocations LeakSanitizer cannot even attribute (frames in unloaded modules), so leak
  // checking is off for the MPI ranks only; every other ASan/UBSan check stays fatal, and the
  // one-process runs keep leak checking. No effect in a normal build.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const bool had_asan = asan != nullptr;
  const std::string asan_before = asan ? asan : "";
  ::setenv("ASAN_OPTIONS", (had_asan ? asan_before + ":" : std::string()).append("detect_leaks=0").c_str(), 1);
  std::vector<std::string> mpi{s.mpirun, "--allow-run-as-root", "--oversubscribe", "-np", "2"};
  for (const std::string& a : s.sweepArgs(s.work / "mpi")) mpi.push_back(a);
  check(run(mpi, s.work / "mpi.log") == 0, "mpirun -np 2 smoothsim sweep exits 0");
  if (had_asan) ::setenv("ASAN_OPTIONS", asan_before.c_str(), 1);
  else ::unsetenv("ASAN_OPTIONS");
  const std::string log = readText(s.work / "mpi.log");
  check(log.find("on 2 rank(s)") != std::string::npos, "the sweep ran on 2 ranks");
  check(tableWithoutTiming(s.work / "mpi") == one, "MPI table == one-process table");
  const std::map<std::string, std::string> report = reportFiles(s.work / "one");
  check(report.count("index.html") && report.size() > 10, "the one-process run wrote report/");
  check(reportFiles(s.work / "mpi") == report, "MPI report/ == one-process report/, byte for byte");
  std::vector<std::string> threads = s.sweepArgs(s.work / "threads");
  threads.insert(threads.end(), {"--threads", "2"});
  check(run(threads, s.work / "threads.log") == 0, "--threads 2 exits 0");
  check(tableWithoutTiming(s.work / "threads") == one, "2-thread table == one-process table");
  check(reportFiles(s.work / "threads") == report, "2-thread report/ == one-process report/");
  // A plain run never initializes MPI: help is clean.
  check(run({s.smoothsim, "sweep", "--help"}, s.work / "help.log") == 0 &&
            readText(s.work / "help.log").find("[grid]") != std::string::npos,
        "smoothsim sweep --help without mpirun");
  return g_failures == 0 ? 0 : 1;
}

int killAndResume(const Setup& s) {
  const std::string one = s.reference();
  check(!one.empty(), "uninterrupted run");
  const fs::path out = s.work / "killed";
  const pid_t pid = start(s.sweepArgs(out), s.work / "killed.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (caseFiles(out).empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  const int rc = wait(pid);
  const std::map<std::string, long long> before = caseFiles(out);
  std::printf("killed (status %d) with %zu of 4 case files\n", rc, before.size());
  check(rc == 128 + SIGKILL, "the run was killed (not finished)");
  check(!before.empty() && before.size() < 4, "some but not all cases finished before the kill");
  check(!fs::exists(out / "results.csv"), "no table from the killed run");
  check(!fs::exists(out / "report"), "no report from the killed run");
  for (const auto& [name, mtime] : before) {
    const std::string text = readText(out / "cases" / name);
    check(text.size() > 2 && text.find("\"inputs_hash\"") != std::string::npos &&
              text[text.size() - 2] == '}',
          "complete case file " + name);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a rewrite would change mtime
  check(run(s.sweepArgs(out), s.work / "resumed.log") == 0, "the rerun exits 0");
  const std::string log = readText(s.work / "resumed.log");
  check(log.find(std::to_string(before.size()) + " already done (skipped), " +
                 std::to_string(4 - before.size()) + " to run") != std::string::npos,
        "the rerun skips the finished cases and runs the rest");
  const std::map<std::string, long long> after = caseFiles(out);
  check(after.size() == 4, "4 case files after the rerun");
  for (const auto& [name, mtime] : before) {
    check(after.count(name) && after.at(name) == mtime, name + " was not recomputed");
  }
  check(tableWithoutTiming(out) == one, "resumed table == uninterrupted table");
  check(!reportFiles(s.work / "one").empty() && reportFiles(out) == reportFiles(s.work / "one"),
        "resumed report/ == uninterrupted report/, byte for byte");
  // A third run has nothing to do.
  check(run(s.sweepArgs(out), s.work / "again.log") == 0 &&
            readText(s.work / "again.log").find("4 already done (skipped), 0 to run") !=
                std::string::npos,
        "a rerun of a finished sweep runs nothing");
  return g_failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s mpi_equals_one_process|kill_and_resume SMOOTHSIM CONFIG_DIR MPIRUN\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  Setup s{argv[2], argv[3], argv[4], {}, {}};
  s.work = fs::temp_directory_path() / ("smoothsim_sweep_" + mode + "_" + std::to_string(::getpid()));
  fs::remove_all(s.work);
  fs::create_directories(s.work);
  // 4 small cases: a group key and a tool key, both groups (BC, CILM), --quick, 40 poses.
  s.sweep = (s.work / "sweep.toml").string();
  std::ofstream(s.sweep) << "[sweep]\nbase = \"" << s.configs << "/exp3.toml\"\n"
                         << "[grid]\n\"tool.pad_diameter_mm\" = [24, 30]\n"
                         << "\"group.CILM.method\" = [\"CILM\", \"LM\"]\n"
                         << "\"calibration.poses\" = [40]\n";
  int rc = 2;
  if (mode == "mpi_equals_one_process") rc = mpiEqualsOneProcess(s);
  else if (mode == "kill_and_resume") rc = killAndResume(s);
  else std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
  if (rc == 0) fs::remove_all(s.work);
  return rc;
}

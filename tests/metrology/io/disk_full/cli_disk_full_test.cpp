// Disk full, end to end: every command that writes --out (measure, experiment run, experiment
// calibration, toolpath, simulate, sweep) run under the ENOSPC shim (enospc_shim.cpp) with the
// "disk" filling up at several points of its output, at fsync and at close. Each must exit 1
// (not 139: no crash in HDF5's exit handlers) with one stderr line naming a file under --out and
// "No space left on device", leave every file under its final name complete (summary.json,
// experiments.h5, the report's HTML and PNGs, ...) and no temporary.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "tests/metrology/io/disk_full/shim_run.hpp"
#include "tests/metrology/io/test_util.hpp"

namespace fs = std::filesystem;
using namespace smoothsim::metrology::io::test;
using namespace smoothsim::metrology::io::test::disk_full;

namespace {

const fs::path kRepo = fs::path(SMOOTHSIM_DATA_DIR).parent_path();

/// The shim settings a run is tried with: the disk full after each of `fractions` of the
/// reference run's bytes (and one byte short of all of them where the output's size does not
/// vary with timings), then, with `at_fsync_and_close`, fsync and close failing.
struct FullDisk {
  std::vector<double> fractions;
  bool one_byte_short = false;
  bool at_fsync_and_close = true;
};

std::vector<std::string> fullDiskCases(long long total, const FullDisk& full) {
  std::vector<std::string> cases;
  for (const double f : full.fractions) {
    cases.push_back(fmt::format("SMOOTHSIM_ENOSPC_AFTER={}",
                                static_cast<long long>(f * static_cast<double>(total))));
  }
  if (full.one_byte_short) cases.push_back(fmt::format("SMOOTHSIM_ENOSPC_AFTER={}", total - 1));
  if (full.at_fsync_and_close) {
    cases.push_back("SMOOTHSIM_ENOSPC_AT=fsync");
    cases.push_back("SMOOTHSIM_ENOSPC_AT=close");
  }
  return cases;
}

/// `err` without the lines that start with `log_prefix` (a command's progress log; "" keeps all).
std::string withoutLog(const std::string& err, const std::string& log_prefix) {
  if (log_prefix.empty()) return err;
  std::string kept;
  std::size_t begin = 0;
  while (begin < err.size()) {
    const std::size_t end = std::min(err.find('\n', begin), err.size() - 1) + 1;
    if (err.compare(begin, log_prefix.size(), log_prefix) != 0) kept += err.substr(begin, end - begin);
    begin = end;
  }
  return kept;
}

/// Checks one run that met a full disk: exit 1, one line about a file under `out`, and every
/// file left under `out` complete (against `ref`) and not a temporary.
void checkFailedRun(const Run& run, const fs::path& out, const fs::path& ref,
                    const std::string& log_prefix = "") {
  const std::string err = withoutLog(run.err, log_prefix);
  CHECK(run.exit_code == 1);
  CHECK(err.rfind("smoothsim: error: ", 0) == 0);
  CHECK(err.find(out.string() + "/") != std::string::npos);  // names the file (sweep: the case's)
  CHECK(err.find(": No space left on device") != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  for (const fs::path& f : filesUnder(out)) {
    CHECK(f.filename().string().front() != '.');  // no temporary, no lock file left
    checkComplete(out / f, ref / f);
  }
}

/// Runs `args` (smoothsim's arguments, "{out}" for the output directory; in the source tree, as
/// the configs name their files relative to it) once to get the reference output, then under
/// each full-disk case. Lines starting with `log_prefix` are the command's progress log.
void checkCommand(const std::string& name, const std::string& args, const FullDisk& full,
                  const std::string& log_prefix = "") {
  const fs::path dir = scratchDir("disk_full_cli_" + name);
  const auto command = [&](const fs::path& out) {
    return fmt::format("'{}' {}", SMOOTHSIM_BINARY, fmt::format(fmt::runtime(args),
                                                                 fmt::arg("out", out.string())));
  };
  const Run ok = runShimmed("", command(dir / "ref"), dir / "err.txt", kRepo);
  INFO(name << ": " << ok.err);
  REQUIRE(ok.exit_code == 0);
  const long long total = totalBytes(dir / "ref");
  REQUIRE(total > 0);
  for (const std::string& env : fullDiskCases(total, full)) {
    const fs::path out = dir / "out";
    fs::remove_all(out);
    const Run run = runShimmed(env, command(out), dir / "err.txt", kRepo);
    INFO(name << " with " << env << " (output " << total << " bytes): " << run.err);
    checkFailedRun(run, out, dir / "ref", log_prefix);
  }
}

}  // namespace

TEST_CASE("Disk full: measure --out exits 1 with one line, every file left complete") {
  checkCommand("measure", fmt::format("measure '{}/sample_metropro.dat' --out '{{out}}'",
                                      SMOOTHSIM_DATA_DIR),
               {{0.0, 0.2, 0.5, 0.8}, true});
}

TEST_CASE("Disk full: experiment run --out (summary.json, experiments.h5, report HTML + PNGs)") {
  checkCommand("experiment_run", "experiment run III --quick --out '{out}'",
               {{0.0, 0.2, 0.5, 0.8, 0.98}});
}

TEST_CASE("Disk full: toolpath, simulate and sweep --out") {
  checkCommand("toolpath", "toolpath --experiment III --out '{out}'", {{0.3, 0.98}});
  checkCommand("simulate", "simulate --config experiments/configs/simulate_example.toml --out '{out}'",
               {{0.0, 0.3, 0.7, 0.98}});
  checkCommand("sweep",
               "sweep --config experiments/configs/sweep_example.toml --quick --quiet --out '{out}'",
               {{0.5}, false, false});
}

TEST_CASE("Disk full: experiment calibration --out (calibration.json, .h5, PNGs)") {
  // 9 s a run (idle): one full-disk point only. Its progress log goes to stderr ("[calibration] ...").
  checkCommand("experiment_calibration", "experiment calibration --out '{out}'",
               {{0.5}, false, false}, "[calibration] ");
}

TEST_CASE("Disk full: measure --out on a real full file system (a 1 MiB tmpfs, where permitted)") {
  // Where this sandbox lets root mount a 1 MiB tmpfs (the outputs take about 2 MB); elsewhere
  // the shim runs above cover it.
  const fs::path dir = scratchDir("disk_full_tmpfs");
  const std::string measure =
      fmt::format("'{}' measure '{}/sample_metropro.dat' --out", SMOOTHSIM_BINARY, SMOOTHSIM_DATA_DIR);
  const Run ok = runShimmed("", fmt::format("{} '{}'", measure, (dir / "ref").string()),
                            dir / "err.txt");
  REQUIRE(ok.exit_code == 0);
  const fs::path mount_point = dir / "tmpfs";
  fs::create_directories(mount_point);
  if (std::system(fmt::format("mount -t tmpfs -o size=1m tmpfs '{}' 2>/dev/null",
                              mount_point.string()).c_str()) != 0) {
    WARN("tmpfs mount not permitted here: the real-file-system case is skipped");
    return;
  }
  const fs::path out = mount_point / "m";
  const Run run = runShimmed("", fmt::format("{} '{}'", measure, out.string()), dir / "err.txt");
  INFO("tmpfs: " << run.err);
  checkFailedRun(run, out, dir / "ref");
  CHECK(run.err.find(": write failed: No space left on device\n") != std::string::npos);
  CHECK(std::system(fmt::format("umount '{}'", mount_point.string()).c_str()) == 0);
}

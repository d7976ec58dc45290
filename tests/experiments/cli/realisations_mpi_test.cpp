// `experiment run --realisations N` under `mpirun --allow-run-as-root --oversubscribe -np 2`
// gives the realisations of a 2-thread run in one process: every record (DIR/realisations/*.json
// but its timing) and summary.json's realisations blocks are equal, and rank 1 ran some. Exit 77
// (ctest SKIP) when MPIRUN is empty.
//   realisations_mpi_test SMOOTHSIM CONFIG_DIR MPIRUN

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int g_failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++g_failures;
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Every record of DIR/realisations without its timing, by file name.
json records(const fs::path& dir) {
  json out = json::object();
  for (const auto& e : fs::directory_iterator(dir / "realisations")) {
    json r = readJson(e.path());
    r.erase("time_s");
    out[e.path().filename().string()] = r;
  }
  return out;
}

json blocks(const fs::path& dir) {
  json out = json::array();
  const json summary = readJson(dir / "summary.json");  // outlives the loop (range-for on a
                                                         // temporary's member dangles)
  for (const json& e : summary["experiments"]) out.push_back(e["realisations"]);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s SMOOTHSIM CONFIG_DIR MPIRUN\n", argv[0]);
    return 2;
  }
  const std::string mpirun = argv[3];
  if (mpirun.empty()) {
    std::printf("SKIP: no mpirun on this machine (run.sh installs openmpi-bin)\n");
    return 77;
  }
  const fs::path work = fs::temp_directory_path() / ("smoothsim_realisations_mpi_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const std::string run = std::string(argv[1]) + " experiment run III --quick --realisations 3 --configs " +
                          argv[2] + " --out ";
  const std::string threads = run + (work / "threads").string() + " --threads 2 > " +
                              (work / "threads.log").string() + " 2>&1";
  // Leak checking off for the MPI ranks only (OpenMPI's unloaded MCA modules, see
  // sweep_e2e_test.cpp); no effect in a normal build.
  const std::string mpi = "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" " + mpirun +
                          " --allow-run-as-root --oversubscribe -np 2 " + run +
                          (work / "mpi").string() + " > " + (work / "mpi.log").string() + " 2>&1";
  check(std::system(threads.c_str()) == 0, "--realisations 3 --threads 2 exits 0");
  check(std::system(mpi.c_str()) == 0, "mpirun -np 2 ... --realisations 3 exits 0");
  const std::string log = readText(work / "mpi.log");
  check(log.find("on 2 rank(s)") != std::string::npos && log.find("(rank 1)") != std::string::npos,
        "the realisations ran on 2 ranks, rank 1 took some");
  if (g_failures == 0) {
    check(records(work / "mpi") == records(work / "threads"), "MPI records == 2-thread records");
    check(blocks(work / "mpi") == blocks(work / "threads"), "MPI realisations block == 2-thread block");
  }
  if (g_failures == 0) fs::remove_all(work);
  return g_failures == 0 ? 0 : 1;
}

// Disk full: every writer, run under the ENOSPC shim (enospc_shim.cpp, LD_PRELOAD) with the
// "disk" filling up at several points, at fsync and at close (the commands that use them:
// cli_disk_full_test.cpp). Each must exit 1 with one stderr line naming the output file and "No space left on
// device", leave no file under a final name that is not complete, and no temporary.
#include <catch2/catch.hpp>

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

TEST_CASE("Disk full: every writer fails with one line, no partial final file, no temporary") {
  const std::vector<std::pair<std::string, std::string>> writers = {
      {"surface_h5", "s.h5"},  {"gsf", "s.gsf"},        {"map_png", "m.png"},
      {"line_plot", "l.png"},  {"bar_chart", "b.png"},  {"psd_csv", "p.csv"},
      {"text", "t.txt"},      {"model_json", "model.json"}};
  for (const auto& [writer, name] : writers) {
    const fs::path dir = scratchDir("disk_full_" + writer);
    fs::create_directories(dir / "ref");
    const std::string writer_cmd = fmt::format("'{}' {}", DISK_FULL_WRITER, writer);
    const Run ok = runShimmed("", fmt::format("{} '{}'", writer_cmd, (dir / "ref" / name).string()),
                              dir / "err.txt");
    INFO(writer << ": " << ok.err);
    REQUIRE(ok.exit_code == 0);
    const auto size = static_cast<long long>(fs::file_size(dir / "ref" / name));
    REQUIRE(size > 0);

    struct Case {
      std::string env;
      std::string cause;
    };
    std::vector<Case> cases;
    for (const long long budget : {0LL, 1LL, size / 2, size - 1}) {
      cases.push_back({fmt::format("SMOOTHSIM_ENOSPC_AFTER={}", budget), "write failed"});
    }
    cases.push_back({"SMOOTHSIM_ENOSPC_AT=fsync", "fsync failed"});
    cases.push_back({"SMOOTHSIM_ENOSPC_AT=close", "close failed"});
    for (const Case& c : cases) {
      const fs::path out_dir = dir / "out";
      fs::remove_all(out_dir);
      fs::create_directories(out_dir);
      const fs::path out = out_dir / name;
      const Run run = runShimmed(c.env, fmt::format("{} '{}'", writer_cmd, out.string()),
                                 dir / "err.txt");
      INFO(writer << " with " << c.env);
      CHECK(run.exit_code == 1);
      CHECK(run.err == fmt::format("{}: {}: No space left on device\n", out.string(), c.cause));
      CHECK(filesUnder(out_dir).empty());  // no final file, no temporary
    }
    // With exactly enough room the file is written, complete.
    const fs::path out_dir = dir / "out";
    fs::remove_all(out_dir);
    fs::create_directories(out_dir);
    const Run fits = runShimmed(fmt::format("SMOOTHSIM_ENOSPC_AFTER={}", size),
                                fmt::format("{} '{}'", writer_cmd, (out_dir / name).string()),
                                dir / "err.txt");
    CHECK(fits.exit_code == 0);
    checkComplete(out_dir / name, dir / "ref" / name);
  }
}

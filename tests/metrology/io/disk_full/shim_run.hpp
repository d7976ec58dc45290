#pragma once
// Helpers of the disk-full tests (disk_full_test.cpp, cli_disk_full_test.cpp): run a command
// under the ENOSPC shim (enospc_shim.cpp, LD_PRELOAD), list the files a run left, and check that
// a file left under its final name is complete.

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/io/h5.hpp"
#include "tests/metrology/io/test_util.hpp"

namespace smoothsim::metrology::io::test::disk_full {

struct Run {
  int exit_code = -1;  ///< -1: killed by a signal (a crash)
  std::string err;
};

/// Runs `command` (shell syntax) in `cwd` with the shim preloaded and `env` (VAR=value ...) set;
/// stdout is dropped, stderr kept in `err_path` and returned.
inline Run runShimmed(const std::string& env, const std::string& command,
                      const std::filesystem::path& err_path,
                      const std::filesystem::path& cwd = ".") {
  const std::string line = fmt::format(
      "cd '{}' && LD_PRELOAD='{}' ASAN_OPTIONS=verify_asan_link_order=0 {} {} >/dev/null 2>'{}'",
      cwd.string(), ENOSPC_SHIM, env, command, err_path.string());
  const int status = std::system(line.c_str());
  Run run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = readText(err_path);
  return run;
}

/// Every regular file under `dir` (recursively), relative to it; none if `dir` is missing.
inline std::vector<std::filesystem::path> filesUnder(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::exists(dir)) return files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(std::filesystem::relative(e.path(), dir));
  }
  return files;
}

/// The bytes of every file under `dir`.
inline long long totalBytes(const std::filesystem::path& dir) {
  long long total = 0;
  for (const auto& f : filesUnder(dir)) {
    total += static_cast<long long>(std::filesystem::file_size(dir / f));
  }
  return total;
}

/// A complete file, against the reference run's `reference`: HDF5 (object timestamps and the
/// embedded summary's timings differ) the same size within 4 KiB and readable; JSON (times differ) parses; HTML (times differ) the same size and
/// closed by </html>; PNG (a timing chart differs) closed by its IEND chunk; CSV (a time column)
/// as many lines, the last one ended; anything else (GSF) byte-identical.
inline void checkComplete(const std::filesystem::path& file,
                          const std::filesystem::path& reference) {
  INFO(file.string());
  REQUIRE(std::filesystem::exists(reference));
  const std::string ext = file.extension().string();
  if (ext == ".h5") {
    // The same size up to the embedded summary text (experiments.h5's summary_json attribute
    // holds timings whose shortest round-trip digits vary run to run: ~1 kB seen).
    const auto size = static_cast<long long>(std::filesystem::file_size(file));
    const auto want = static_cast<long long>(std::filesystem::file_size(reference));
    CHECK(std::abs(size - want) <= 4096);
    CHECK_NOTHROW(smoothsim::io::h5::File::openReadOnly(file));
  } else if (ext == ".json") {
    CHECK(nlohmann::json::accept(readText(file)));
  } else if (ext == ".html") {
    const std::string text = readText(file);
    CHECK(text.size() == std::filesystem::file_size(reference));
    CHECK(text.ends_with("</html>\n"));
  } else if (ext == ".png") {
    static constexpr std::string_view kIend("\0\0\0\0IEND\xAE\x42\x60\x82", 12);
    CHECK(readText(file).ends_with(kIend));
  } else if (ext == ".csv") {
    const std::string text = readText(file);
    const std::string ref_text = readText(reference);
    CHECK(std::count(text.begin(), text.end(), '\n') == std::count(ref_text.begin(), ref_text.end(), '\n'));
    CHECK(text.ends_with('\n'));
  } else {
    CHECK(readBytes(file) == readBytes(reference));
  }
}

}  // namespace smoothsim::metrology::io::test::disk_full

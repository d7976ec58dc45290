#pragma once
// Shared pieces of the libFuzzer targets in tests/fuzz (one target per file reader).
//
// The contract every reader is fuzzed against (surface_io.hpp, DESIGN.md §3): for any bytes it
// either returns a valid value or throws std::invalid_argument / std::runtime_error with a
// non-empty one-line message. Anything else — another exception type (std::length_error,
// std::bad_alloc, a library's own exception), an empty or multi-line message, a broken invariant
// of the returned value — aborts, so libFuzzer (or the regression runner) reports the input.
// Crashes, overflows, leaks and undefined behaviour are the sanitizers' to report.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>

#include <unistd.h>

namespace smoothsim::fuzz {

/// Prints `what` and aborts: the fuzzer's signal that the input broke the contract.
[[noreturn]] inline void contractViolation(std::string_view what) {
  std::fprintf(stderr, "fuzz contract violated: %.*s\n", static_cast<int>(what.size()),
               what.data());
  std::abort();
}

/// Runs `read()`; returns true if it returned, false if it threw an accepted error.
template <typename Read>
bool readsOrFailsCleanly(Read&& read) {
  const auto check_message = [](const std::exception& e) {
    const std::string_view message = e.what();
    if (message.empty()) contractViolation("an error without a message");
    if (message.find('\n') != std::string_view::npos) {
      contractViolation(std::string("a multi-line error message: ") + e.what());
    }
  };
  try {
    read();
    return true;
  } catch (const std::invalid_argument& e) {
    check_message(e);
  } catch (const std::runtime_error& e) {
    check_message(e);
  } catch (const std::exception& e) {
    contractViolation(std::string("unexpected exception ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    contractViolation("an exception not derived from std::exception");
  }
  return false;
}

/// The input as a file, for readers that take a path: one file per process and target name
/// (overwritten by every input, removed at exit), in $TMPDIR or /tmp.
inline std::filesystem::path writeInputFile(const std::uint8_t* data, std::size_t size,
                                            const std::string& file_name) {
  struct Scratch {
    std::filesystem::path path;
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  };
  static Scratch scratch{std::filesystem::temp_directory_path() /
                         ("smoothsim_fuzz_" + std::to_string(::getpid()) + "_" + file_name)};
  std::ofstream out(scratch.path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) contractViolation("cannot write the scratch file " + scratch.path.string());
  return scratch.path;
}

}  // namespace smoothsim::fuzz

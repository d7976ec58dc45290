#pragma once
// Helpers shared by the metrology/io tests: a scratch directory and byte-level file writers.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace smoothsim::metrology::io::test {

/// A fresh per-test-case scratch directory under the system temp dir (removed and recreated).
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("smoothsim_metrology_io_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::vector<std::uint8_t> readBytes(const std::filesystem::path& path) {
  std::vector<std::uint8_t> bytes(std::filesystem::file_size(path));
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

inline std::string readText(const std::filesystem::path& path) {
  const auto bytes = readBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

inline void writeBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes,
                       std::size_t count = SIZE_MAX) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(std::min(count, bytes.size())));
}

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

/// The message of the std::runtime_error thrown by f (fails the test if none is thrown).
template <typename F>
std::string runtimeErrorOf(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no std::runtime_error thrown>";
}

}  // namespace smoothsim::metrology::io::test

#include "experiments/lib/simulate_config.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "experiments/lib/config_keys.hpp"
#include "experiments/lib/path_file.hpp"
#include "toolpath/smoothing_path.hpp"

namespace smoothsim::experiments {

toml::table readTomlFile(const std::string& path) { return parseTomlText(readConfigText(path), path); }

std::string readConfigText(const std::string& path) {
  // Read with stdio and parse from memory: toml::parse_file's stream code trips GCC 12's
  // -Wnull-dereference inside libstdc++.
  std::string document;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error(path + ": cannot open the config file");
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) document.append(buffer, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) throw std::runtime_error(path + ": read error");
  }
  return document;
}

toml::table parseTomlText(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    // toml++ quotes the offending character, which may be a line break: escape it (one line).
    std::string what;
    for (const char c : e.description()) {
      what += c == '\n' ? "\\n" : c == '\r' ? "\\r" : std::string(1, c);
    }
    throw std::runtime_error(fmt::format("{}: line {}: {}", source, e.source().begin.line, what));
  }
}

SimulateConfig parseSimulateConfig(const std::string& path, std::uint64_t max_grid_pixels) {
  return parseSimulateConfig(readTomlFile(path), path, max_grid_pixels);
}

SimulateConfig parseSimulateConfig(const toml::table& root, const std::string& path,
                                   std::uint64_t max_grid_pixels) {
  SimulateConfig config;
  parseConfigKeys(root, path, config);
  config.surface.max_grid_pixels = max_grid_pixels;  // after the preset, which replaces surface
  applyPathFilePasses(config, path);
  checkSimulateConfig(config, path);
  if (!config.path_file.empty()) {  // every row checked now, not after the set-up
    (void)runPath(config.path_file, config.path, nullptr, config.surface.part_diameter_m);
  }
  return config;
}

void applyPathFilePasses(SimulateConfig& c, const std::string& source) {
  if (c.path_file.empty()) return;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(c.path_file, ec)) {
    const auto line = c.key_lines.find("path.file");
    throw std::invalid_argument(fmt::format(
        "{}: key 'path.file'{}: '{}' is not a readable file", source,
        line == c.key_lines.end() ? "" : fmt::format(" (line {})", line->second), c.path_file));
  }
  const PathFile file = readPathFile(c.path_file);
  if (!file.has_pass) return;
  if (const auto line = c.key_lines.find("path.passes"); line != c.key_lines.end()) {
    throw std::invalid_argument(fmt::format(
        "{}: key 'path.passes' (line {}): the path file {} numbers its own passes (column "
        "'pass'): give one of them",
        source, line->second, c.path_file));
  }
  c.path.passes = file.passes;
}

void checkSimulateConfig(const SimulateConfig& c, const std::string& path) {
  // Each key's own range was checked by the registry: what the core's IsValid still finds is a
  // constraint between fields, reported with the keys of the struct's sections.
  std::string error;
  if (!c.surface.IsValid(&error)) throwCrossKeyError(path, {"surface"}, c.key_lines, error);
  if (!c.options.tool.IsValid(&error)) throwCrossKeyError(path, {"tool"}, c.key_lines, error);
  if (!c.options.process.IsValid(&error)) throwCrossKeyError(path, {"process"}, c.key_lines, error);
  if (!c.options.engine.IsValid(&error)) throwCrossKeyError(path, {"engine"}, c.key_lines, error);
  if (!c.path.IsValidFor(c.options.tool.pad_diameter_m, &error)) {
    throwCrossKeyError(path, {"path", "tool"}, c.key_lines, error);
  }
  // What only the pattern over the part can tell (a pseudo-random node grid too coarse for it):
  // build the planar path once (milliseconds).
  if (c.path_file.empty()) {
    try {
      (void)toolpath::planarPath(c.surface.part_diameter_m, c.path);
    } catch (const std::invalid_argument& e) {
      throwCrossKeyError(path, {"path", "surface"}, c.key_lines, e.what());
    }
  }
  if (const auto problem = checkSurfaceFileSpec(c.surface_file)) {
    const auto line = c.key_lines.find(problem->key);
    throw std::invalid_argument(fmt::format(
        "{}: key '{}'{}: {}", path, problem->key,
        line == c.key_lines.end() ? "" : fmt::format(" (line {})", line->second), problem->why));
  }

}

}  // namespace smoothsim::experiments

#pragma once
// The TOML configuration of `smoothsim simulate` (example: experiments/configs/
// simulate_example.toml). Sections [surface], [tool], [process], [path], [errors], [engine];
// every key carries its unit in the name and is an entry of the key registry (config_keys.hpp),
// which parses it. Unknown keys, wrong types and out-of-range values throw std::invalid_argument
// naming the file, the key and its line.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "experiments/lib/start_surface.hpp"
#include "removal/initial_surface.hpp"
#include "removal/simulate.hpp"
#include "toolpath/path.hpp"
#include "toolpath/path_options.hpp"

namespace smoothsim::experiments {

struct SimulateConfig {
  std::string preset = "I";               ///< [surface] preset the surface keys start from
  removal::InitialSurfaceSpec surface = removal::InitialSurfaceSpec::ExperimentI();
  /// [surface] file and its file_ keys: a measured start surface on the grid of `surface`
  /// (its part diameter and spacing; ripple and background unused). Empty file: synthetic.
  SurfaceFileSpec surface_file;
  removal::SimulationOptions options;
  toolpath::PathOptions path;             ///< [path] pattern, pitch, feed, passes (planar or over
                                          ///< the asphere); old spellings in [process] accepted
  /// [path] file: dwell points from a CSV file (experiments/lib/path_file.hpp) instead of the
  /// pattern; "" = the pattern. A file that numbers its passes sets path.passes.
  std::string path_file;
  toolpath::PathError errors;             ///< [errors] applied at every dwell point
  double normal_error_gradient = 0.0;     ///< [errors] de_n/dx [m/m]
  /// Every key read: "section.key" (the registry's spelling; "group[i].key") → line in the file.
  std::map<std::string, int> key_lines;
};

/// Reads and parses a TOML file. Throws std::runtime_error if it cannot be read or is not TOML
/// (with the path and the line).
toml::table readTomlFile(const std::string& path);
/// The two steps of readTomlFile: the file's text (std::runtime_error naming the path), and the
/// parse of a text that `source` names (std::runtime_error with the line).
std::string readConfigText(const std::string& path);
toml::table parseTomlText(const std::string& text, const std::string& source);

/// With [path] file: reads the file's pass count into config.path.passes if the file numbers its
/// passes (then [path] passes must not be given: std::invalid_argument naming both). Called by
/// the parsers before checkSimulateConfig.
void applyPathFilePasses(SimulateConfig& config, const std::string& source);

/// Parses and validates the file. Throws std::runtime_error if it cannot be read or is not TOML
/// (with the line), std::invalid_argument for unknown keys / bad values (with key and line).
/// `max_grid_pixels` replaces the surface's InitialSurfaceSpec::max_grid_pixels (checked here).
SimulateConfig parseSimulateConfig(const std::string& path,
                                   std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels);

/// The same from an already parsed table; `source` names it in the messages (the lines are those
/// of the nodes' own source).
SimulateConfig parseSimulateConfig(const toml::table& root, const std::string& source,
                                   std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels);

/// The constraints between keys (the core's IsValid of the surface, tool, process, engine and
/// path, each key's own range being the registry's): std::invalid_argument naming `source`, the
/// constraint (SI units) and the keys of the sections involved with their lines.
void checkSimulateConfig(const SimulateConfig& config, const std::string& source);

}  // namespace smoothsim::experiments

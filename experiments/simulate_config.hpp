#pragma once
// The TOML configuration of `smoothsim simulate` (example: experiments/configs/
// simulate_example.toml). Sections [surface], [tool], [process], [errors], [engine]; every key
// carries its unit in the name. Unknown keys, wrong types and out-of-range values throw
// std::invalid_argument naming the file, the key and its line.

#include <map>
#include <string>

#include "removal/initial_surface.hpp"
#include "removal/planar_raster.hpp"
#include "removal/simulate.hpp"
#include "toolpath/path.hpp"

namespace smoothsim::cli {

struct SimulateConfig {
  std::string preset = "I";               ///< [surface] preset the surface keys start from
  removal::InitialSurfaceSpec surface = removal::InitialSurfaceSpec::ExperimentI();
  removal::SimulationOptions options;
  bool rotate_passes = false;             ///< [process] odd passes along y
  double pass_shift_fraction = 0.0;       ///< [process] line shift per pass / pitch
  toolpath::PathError errors;             ///< [errors] applied at every dwell point
  double normal_error_gradient = 0.0;     ///< [errors] de_n/dx [m/m]
  /// Every key read: "section.key" → line in the file.
  std::map<std::string, int> key_lines;

  /// The planar raster over the part plus the overrun (removal::planarRaster).
  [[nodiscard]] removal::PlanarRasterSpec raster() const;
};

/// Parses and validates the file. Throws std::runtime_error if it cannot be read or is not TOML
/// (with the line), std::invalid_argument for unknown keys / bad values (with key and line).
SimulateConfig parseSimulateConfig(const std::string& path);

}  // namespace smoothsim::cli

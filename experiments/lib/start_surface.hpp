#pragma once
// The start surface of a run (issue 17 item 1): the synthetic one of [surface] (ripple plus
// background, removal::makeInitialSurface) or, with [surface] file, a measured map read by the
// same readers as `smoothsim measure` (MetroPro .dat, Zygo .datx, .gsf, CSV/xyz, our HDF5),
// with the terms of file_remove taken off by the code of `measure --remove`, placed on the part
// (file_offset_*_mm, file_rotation_deg) and resampled onto the simulation grid
// (removal/measured_surface.hpp: bicubic, or the area average when a simulation pixel spans more
// than 2 map pixels; dropouts and the rim filled by harmonic interpolation and counted).
// Every group of an experiment then starts from the same measured part.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "removal/initial_surface.hpp"
#include "removal/measured_surface.hpp"

namespace smoothsim::experiments {

/// [surface] file and its file_ keys.
struct SurfaceFileSpec {
  std::string file;                 ///< the map ("" = the synthetic surface)
  std::string remove = "piston,tilt";  ///< Fringe terms by name, as `measure --remove`
  std::string unit_xy;              ///< CSV/xyz lateral unit (m, mm, um, nm); "" = the file's
  std::string unit_z;               ///< CSV/xyz height unit; "" = the file's
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  ///< map origin on the part [m]
  double rotation_rad = 0.0;        ///< map rotation about its origin [rad]
  double max_fill_percent = 5.0;    ///< largest share of the clear aperture filled [%]

  [[nodiscard]] bool measured() const { return !file.empty(); }
};

/// The placement and fill options of `spec` for a clear aperture of that diameter [m].
/// Throws std::invalid_argument naming the key (file_remove) for an unknown term.
removal::MeasuredSurfaceOptions measuredSurfaceOptions(const SurfaceFileSpec& spec,
                                                       double clear_aperture_diameter_m);

/// What is wrong with one key.
struct KeyProblem {
  std::string key;  ///< "surface.file_remove"
  std::string why;
};

/// Checks the file_ keys that the registry cannot (the terms, the units, the file exists and is a
/// surface format by its extension): nullopt if fine.
std::optional<KeyProblem> checkSurfaceFileSpec(const SurfaceFileSpec& spec);

/// A read and placed map with where it came from.
struct StartSurface {
  std::string file;
  std::string format;  ///< metrology::io::formatName
  removal::MeasuredSurface measured;
};

/// Reads `spec.file` and places it on the grid of `grid` (part diameter, spacing). Throws
/// std::runtime_error (the file) or std::invalid_argument (a map that does not cover the clear
/// aperture, one line naming the file).
StartSurface readStartSurface(const SurfaceFileSpec& spec, const removal::InitialSurfaceSpec& grid,
                              double clear_aperture_diameter_m);

/// The start surface of one group: the measured map if there is one, else the synthetic surface
/// of `grid` with background seed `seed`.
metrology::Surface startSurface(const removal::InitialSurfaceSpec& grid, std::uint64_t seed,
                                const StartSurface* measured);

}  // namespace smoothsim::experiments

#pragma once
// False-colour PNG maps of a Surface (OpenCV): viridis colour map, invalid pixels in a distinct
// grey, a colour bar with tick labels in nm, a scale bar in mm and a PV/rms annotation.
// Image row 0 is surface row 0 (the same orientation as the input file, see surface_io.hpp).

#include <filesystem>
#include <optional>
#include <string>

#include "metrology/surface.hpp"

namespace smoothsim::metrology::io {

struct MapPngOptions {
  std::string title;        ///< drawn at the top ("" = none)
  /// The map is magnified by the smallest integer factor that makes its longer side at least this
  /// many pixels (nearest neighbour, so pixels stay visible) [px], 1..4096.
  int min_map_px = 512;
  /// Colour range [m]; nullopt = min..max of the valid pixels.
  std::optional<double> range_lo_m;
  std::optional<double> range_hi_m;
  /// Annotated statistics [m]; nullopt = PV = max − min and rms = std about the mean of the valid
  /// pixels of the map (say which in `annotation_note`).
  std::optional<double> pv_m;
  std::optional<double> rms_m;
  std::string annotation_note;  ///< appended to the PV/rms line, e.g. "in the Φ120 mm aperture"
};

/// BGR colour of invalid pixels (mid grey, outside the viridis colour map).
inline constexpr unsigned char kInvalidGrey = 128;

/// Pixel layout of a written map, so callers and tests can locate the map inside the PNG.
struct MapPngLayout {
  int width_px = 0;       ///< PNG width
  int height_px = 0;      ///< PNG height
  int map_left_px = 0;    ///< column of the first map pixel
  int map_top_px = 0;     ///< row of the first map pixel
  int magnification = 1;  ///< PNG pixels per surface pixel (each direction)
};

/// Writes the map; throws std::invalid_argument for a surface without valid pixels or bad options,
/// std::runtime_error naming the path if it cannot be written.
MapPngLayout writeMapPng(const Surface& surface, const std::filesystem::path& png_path,
                         const MapPngOptions& options = {});

}  // namespace smoothsim::metrology::io

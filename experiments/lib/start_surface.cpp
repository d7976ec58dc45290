#include "experiments/lib/start_surface.hpp"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "metrology/detrend.hpp"
#include "metrology/io/surface_io.hpp"

namespace smoothsim::experiments {

namespace mio = metrology::io;

removal::MeasuredSurfaceOptions measuredSurfaceOptions(const SurfaceFileSpec& spec,
                                                       double clear_aperture_diameter_m) {
  removal::MeasuredSurfaceOptions o;
  try {
    o.remove_terms = metrology::fringeTermsByName(spec.remove);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("key 'surface.file_remove': ") + e.what());
  }
  o.placement.offset_m = spec.offset_m;
  o.placement.rotation_rad = spec.rotation_rad;
  o.clear_aperture_diameter_m = clear_aperture_diameter_m;
  o.max_fill_fraction = spec.max_fill_percent / 100.0;
  return o;
}

std::optional<KeyProblem> checkSurfaceFileSpec(const SurfaceFileSpec& spec) {
  if (!spec.measured()) return std::nullopt;
  const auto check = [](const std::string& key, const auto& parse) -> std::optional<KeyProblem> {
    try {
      parse();
    } catch (const std::invalid_argument& e) {
      return KeyProblem{key, e.what()};
    }
    return std::nullopt;
  };
  for (const auto& problem :
       {check("surface.file_remove", [&] { (void)metrology::fringeTermsByName(spec.remove); }),
        check("surface.file_unit_xy",
              [&] { if (!spec.unit_xy.empty()) (void)mio::parseLengthUnit(spec.unit_xy, "unit"); }),
        check("surface.file_unit_z",
              [&] { if (!spec.unit_z.empty()) (void)mio::parseLengthUnit(spec.unit_z, "unit"); }),
        check("surface.file", [&] { (void)mio::formatFromExtension(spec.file); })}) {
    if (problem) return problem;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.file, ec)) {
    return KeyProblem{"surface.file", fmt::format("'{}' is not a readable file", spec.file)};
  }
  return std::nullopt;
}

StartSurface readStartSurface(const SurfaceFileSpec& spec, const removal::InitialSurfaceSpec& grid,
                              double clear_aperture_diameter_m) {
  mio::ReadOptions read;
  if (!spec.unit_xy.empty()) read.lateral_unit = mio::parseLengthUnit(spec.unit_xy, "surface.file_unit_xy");
  if (!spec.unit_z.empty()) read.height_unit = mio::parseLengthUnit(spec.unit_z, "surface.file_unit_z");
  StartSurface out;
  out.file = spec.file;
  out.format = mio::formatName(mio::formatFromExtension(spec.file));
  const metrology::Surface map = mio::readSurface(spec.file, read);
  try {
    out.measured = removal::measuredInitialSurface(
        map, measuredSurfaceOptions(spec, clear_aperture_diameter_m), grid);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", spec.file, e.what()));
  }
  return out;
}

metrology::Surface startSurface(const removal::InitialSurfaceSpec& grid, std::uint64_t seed,
                                const StartSurface* measured) {
  if (measured) return measured->measured.surface;
  removal::InitialSurfaceSpec spec = grid;
  spec.background.seed = seed;
  return removal::makeInitialSurface(spec);
}

}  // namespace smoothsim::experiments

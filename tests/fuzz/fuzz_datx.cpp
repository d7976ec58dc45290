// Zygo .datx (metrology/io/datx.cpp): raw HDF5 files, or files built from a recipe over the
// names the reader looks for (h5_recipe.hpp).
#include "metrology/io/surface_io.hpp"
#include "tests/fuzz/fuzz_util.hpp"
#include "tests/fuzz/h5_recipe.hpp"
#include "tests/fuzz/surface_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = smoothsim::metrology::io;
  using namespace smoothsim::fuzz;
  static const H5Vocabulary kDatx{
      {"/Data/Surface/{S1}", "/Data/Surface/{S2}", "/MetaData", "/Data/Intensity/{I1}",
       "/Data/Surface/{S1}/x", "/Data/Surface/", "/Attributes/{A}/"},
      {"No Data", "Unit", "X Converter", "Y Converter", "Z Converter", "Wavelength",
       "Interferometric Scale Factor", "Obliquity Factor", "Lateral Resolution"},
      {"Root", "Measurement", "Surface", "Path", "{A}", "{B}", "/Data/Surface/{S1}",
       "/Data/Surface/{S2}", "/Data/Intensity/{I1}", "/Data", "Meters", "MilliMeters",
       "MicroMeters", "NanoMeters", "Angstroms", "Fringes", "Waves", "Pixels", "nm", ""}};
  const auto path = writeH5Input(data, size, "input.datx", kDatx);
  readsOrFailsCleanly([&] { checkSurface(io::readSurface(path)); });
  return 0;
}

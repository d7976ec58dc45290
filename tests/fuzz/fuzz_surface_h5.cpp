// Our HDF5 surface schema (metrology/io/surface_h5.cpp): raw HDF5 files, or files built from a
// recipe over the schema's names (h5_recipe.hpp).
#include "metrology/io/surface_io.hpp"
#include "tests/fuzz/fuzz_util.hpp"
#include "tests/fuzz/h5_recipe.hpp"
#include "tests/fuzz/surface_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = smoothsim::metrology::io;
  using namespace smoothsim::fuzz;
  static const H5Vocabulary kSchema{
      {"/height_m", "/valid", "/provenance/", "/provenance", "/height_m/x"},
      {"dx_m", "dy_m", "x0_m", "y0_m", "units", "source", "git_revision", "date"},
      {"m", "mm", "", "smoothsim", "2026-12-15T00:00:00Z"}};
  const auto path = writeH5Input(data, size, "input.h5", kSchema);
  readsOrFailsCleanly([&] {
    io::Provenance provenance;
    checkSurface(io::readSurfaceH5(path, &provenance));
  });
  return 0;
}

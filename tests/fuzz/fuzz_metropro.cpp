// MetroPro .dat (metrology/io/metropro.cpp): the header reader and the phase-map reader.
#include "metrology/io/surface_io.hpp"
#include "tests/fuzz/fuzz_util.hpp"
#include "tests/fuzz/surface_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = smoothsim::metrology::io;
  using namespace smoothsim::fuzz;
  const auto path = writeInputFile(data, size, "input.dat");
  readsOrFailsCleanly([&] { (void)io::readMetroProHeader(path); });
  readsOrFailsCleanly([&] { checkSurface(io::readSurface(path)); });
  return 0;
}

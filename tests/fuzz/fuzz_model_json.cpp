// Identified-model files (calibration/io/model_file.cpp): JSON parsing and validation.
#include "calibration/io/model_file.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = smoothsim::calibration::io;
  using namespace smoothsim::fuzz;
  const auto path = writeInputFile(data, size, "model.json");
  readsOrFailsCleanly([&] {
    const io::ModelFile file = io::readModelFile(path.string());
    if (file.model.flange_p_smr_m.empty()) contractViolation("a model without a reflector");
    (void)io::toJson(file).dump();  // what was read can be written again
  });
  return 0;
}

// Laser-tracker CSV data sets (calibration/io/dataset_csv.cpp), through the in-memory parser
// that readDataCsv calls after reading the file, with and without a default reflector.
#include <cmath>
#include <string>

#include "calibration/io/dataset_csv.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = smoothsim::calibration::io;
  using namespace smoothsim::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const int reflector : {0, 2}) {
    readsOrFailsCleanly([&] {
      const io::DataFile file = io::parseDataCsv(text, "fuzz.csv", reflector);
      if (file.measurements.empty() || file.line_numbers.size() != file.measurements.size()) {
        contractViolation("a data set without measurements or with a line per measurement");
      }
      for (const auto& m : file.measurements) {
        if (!m.q_rad.allFinite() || !m.tracker_p_smr_m.allFinite() || m.reflector < 0) {
          contractViolation("a measurement that is not finite or has a negative reflector");
        }
      }
    });
  }
  return 0;
}

// make_fftw_wisdom SIZES OUT — plans every transform listed in SIZES with FFTW_PATIENT through
// the project's own wrappers (so the wisdom matches their layouts exactly) and writes the wisdom
// in FFTW's text format to OUT, metrology/fftw_wisdom.txt, which the build compiles in (see
// metrology/fft.hpp, "Plans and wisdom"). bench/fftw_wisdom_sizes.txt lists the sizes and says
// where each comes from; regenerate after adding a size or changing a wrapper's layout:
//   build/bin/make_fftw_wisdom bench/fftw_wisdom_sizes.txt metrology/fftw_wisdom.txt
// Planning takes minutes (PATIENT times many candidate plans); run it on an idle machine, since
// a loaded one measures the candidates badly (the plan stays valid, only slower).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/io/atomic_file.hpp"
#include "common/stopwatch.hpp"
#include "metrology/fft.hpp"

namespace {

using smoothsim::metrology::FftRigour;

struct Size {
  std::string kind;  // fft2d, rows, cols
  long a = 0, b = 0;
  int line = 0;
};

std::vector<Size> readSizes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<Size> sizes;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    std::istringstream fields(text);
    Size s;
    s.line = line;
    if (!(fields >> s.kind)) continue;  // blank or comment
    std::string rest;
    if (!(fields >> s.a >> s.b) || (fields >> rest) ||
        (s.kind != "fft2d" && s.kind != "rows" && s.kind != "cols") || s.a < 1 || s.b < 1 ||
        s.a > 65536 || s.b > 65536) {
      throw std::runtime_error(path + ":" + std::to_string(line) +
                               ": expected 'fft2d|rows|cols ROWS COLS' with sizes in [1, 65536]");
    }
    sizes.push_back(s);
  }
  return sizes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_fftw_wisdom SIZES OUT\n"
                 "  plans each size of SIZES (lines 'fft2d|rows|cols ROWS COLS', # comments)\n"
                 "  with FFTW_PATIENT and writes the wisdom, FFTW's text format, to OUT\n"
                 "  (metrology/fftw_wisdom.txt). Minutes of planning; run on an idle machine.\n";
    return 2;
  }
  try {
    namespace m = smoothsim::metrology;
    const std::vector<Size> sizes = readSizes(argv[1]);
    m::forgetFftWisdom();  // measure afresh, not from the wisdom shipped now
    const auto start = smoothsim::Clock::now();
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const Size& s = sizes[i];
      const auto t0 = smoothsim::Clock::now();
      if (s.kind == "fft2d") {
        m::Fft2d plan(s.a, s.b, FftRigour::kPatient);
      } else if (s.kind == "rows") {
        m::RowFft plan(s.a, s.b, FftRigour::kPatient);
      } else {
        m::ColumnFft plan(s.a, s.b, FftRigour::kPatient);
      }
      std::fprintf(stderr, "[%zu/%zu] %s %ld x %ld planned in %.1f s\n", i + 1, sizes.size(),
                   s.kind.c_str(), s.a, s.b, smoothsim::secondsSince(t0));
    }
    const std::string wisdom = m::exportFftWisdom();
    smoothsim::io::writeTextAtomically(argv[2], wisdom);
    std::fprintf(stderr, "%zu sizes, %zu bytes of wisdom in %.0f s -> %s\n", sizes.size(),
                 wisdom.size(), smoothsim::secondsSince(start), argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "make_fftw_wisdom: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

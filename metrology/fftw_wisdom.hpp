#pragma once
// The FFTW wisdom shipped with the project, as the lines of FFTW's text format
// (metrology/fftw_wisdom.txt, written by bench/make_fftw_wisdom and compiled in through
// fftw_wisdom.cpp.in; see metrology/fft.hpp, "Plans and wisdom"). Private to the metrology
// module: callers use shippedFftWisdom().

#include <cstddef>

namespace smoothsim::metrology::detail {

extern const char* const kShippedFftWisdomLines[];
extern const std::size_t kShippedFftWisdomLineCount;

}  // namespace smoothsim::metrology::detail

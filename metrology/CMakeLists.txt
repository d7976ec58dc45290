# smoothsim::metrology — Surface, detrend, FFT band-pass, statistics, PSDs (pure core).
# FFTW is private to this module (fft.cpp). File formats live in metrology/io (separate target).
# The shipped FFTW wisdom (metrology/fft.hpp, "Plans and wisdom"): fftw_wisdom.txt, in FFTW's
# text format as bench/make_fftw_wisdom writes it, compiled in through fftw_wisdom.cpp.in.
set(wisdom_txt ${CMAKE_CURRENT_SOURCE_DIR}/fftw_wisdom.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${wisdom_txt})
file(READ ${wisdom_txt} wisdom)
string(FIND "${wisdom}" ")w\"" bad_delimiter)
if(NOT bad_delimiter EQUAL -1)
  message(FATAL_ERROR "${wisdom_txt}: contains )w\" and cannot be embedded as a raw string")
endif()
string(REGEX REPLACE "\n$" "" wisdom "${wisdom}")
string(REPLACE "\n" ")w\",\n    R\"w(" SMOOTHSIM_FFTW_WISDOM_LINES "${wisdom}")
configure_file(fftw_wisdom.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/fftw_wisdom.cpp @ONLY)

smoothsim_module(NAME metrology
  SOURCES fft.cpp ${CMAKE_CURRENT_BINARY_DIR}/fftw_wisdom.cpp aperture.cpp zernike.cpp detrend.cpp bandpass.cpp statistics.cpp profile.cpp
          psd.cpp evaluate.cpp resample.cpp harmonic_fill.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS smoothsim::common PkgConfig::FFTW3
  PCH <Eigen/Core>)
# metrology/io (file formats, PNG maps, plots) is its own module, listed in the top-level order.

# Core metrology tests: one executable, metrology_test. The metrology/io tests live in io/.
smoothsim_test(NAME metrology_test
  SOURCES aperture_test.cpp bandpass_test.cpp detrend_test.cpp evaluate_test.cpp profile_test.cpp
          psd_test.cpp statistics_test.cpp zernike_test.cpp resample_test.cpp harmonic_fill_test.cpp
          fft_test.cpp fft_wisdom_test.cpp
  DEPS smoothsim::metrology)

add_subdirectory(io)

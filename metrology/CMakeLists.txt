# smoothsim::metrology — Surface, detrend, FFT band-pass, statistics, PSDs (pure core).
# FFTW is private to this module (fft.cpp). File formats live in metrology/io (separate target).
smoothsim_module(NAME metrology
  SOURCES fft.cpp fftw_wisdom.cpp aperture.cpp zernike.cpp detrend.cpp bandpass.cpp statistics.cpp profile.cpp
          psd.cpp evaluate.cpp resample.cpp harmonic_fill.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS smoothsim::common PkgConfig::FFTW3
  PCH <Eigen/Core>)
# metrology/io (file formats, PNG maps, plots) is its own module, listed in the top-level order.

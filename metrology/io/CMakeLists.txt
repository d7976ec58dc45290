# smoothsim::metrology_io — surface file formats (MetroPro .dat, Zygo .datx, Gwyddion .gsf,
# CSV/xyz, our HDF5 schema), PNG false-colour maps (OpenCV) and PNG plots (PLplot).
# HDF5, OpenCV and PLplot are private to this target (DESIGN.md §2).
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5)  # GLOBAL: the io tests use it too
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

# smoothsim::atomic_file — write-to-temporary-then-rename for every output file (atomic_file.hpp
# says why it is its own target: calibration_io and experiments link it without metrology).
smoothsim_module(NAME atomic_file SOURCES atomic_file.cpp)

smoothsim_module(NAME metrology_io
  SOURCES binary_reader.cpp metropro.cpp datx.cpp gsf.cpp surface_h5.cpp xyz.cpp read_surface.cpp
          map_png.cpp plot.cpp psd_csv.cpp
  PUBLIC_DEPS smoothsim::metrology
  PRIVATE_DEPS smoothsim::atomic_file PkgConfig::HDF5 ${OpenCV_LIBS} PkgConfig::PLPLOT fmt::fmt)

# smoothsim::metrology_io — surface file formats (MetroPro .dat, Zygo .datx, Gwyddion .gsf,
# CSV/xyz, our HDF5 schema), PNG false-colour maps (OpenCV) and PNG/SVG/CSV figures (PLplot).
# OpenCV and PLplot are private to this target (DESIGN.md §2); HDF5 comes with common_io.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

smoothsim_module(NAME metrology_io
  SOURCES binary_reader.cpp metropro.cpp datx.cpp gsf.cpp surface_h5.cpp xyz.cpp read_surface.cpp
          png_file.cpp map_png.cpp figure_style.cpp figure_csv.cpp plot.cpp heat_map.cpp psd_csv.cpp
  PUBLIC_DEPS smoothsim::metrology smoothsim::common_io
  PRIVATE_DEPS ${OpenCV_LIBS} PkgConfig::PLPLOT fmt::fmt
  PCH <Eigen/Core> <fmt/format.h> <opencv2/core.hpp>
  COLD)

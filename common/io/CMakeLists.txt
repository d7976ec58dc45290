# smoothsim::common_io — what every io target shares: atomic, disk-full-safe output files
# (atomic_file.hpp), the one HDF5 layer (h5.hpp) and the output-directory lock and stale-temp
# cleaner (output_dir.hpp). HDF5 is PUBLIC here: h5.hpp exposes hid_t.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5)  # GLOBAL: io targets and tests use it
smoothsim_module(NAME common_io
  SOURCES atomic_file.cpp h5.cpp output_dir.cpp
  PUBLIC_DEPS PkgConfig::HDF5
  COLD)

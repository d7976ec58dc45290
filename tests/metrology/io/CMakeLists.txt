# metrology/io tests: formats (with the sample_metropro.dat fixture), round trips, malformed
# files, PNG maps and plots, and `smoothsim measure` end to end. The synthetic .datx is written
# with the HDF5 C API, PNGs are read back with OpenCV.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(nlohmann_json 3 REQUIRED)
set(METROLOGY_IO_TEST_SOURCES surface_io_test.cpp map_plot_test.cpp)
if(TARGET smoothsim)
  list(APPEND METROLOGY_IO_TEST_SOURCES measure_cli_test.cpp)
endif()
smoothsim_test(NAME metrology_io_test
  SOURCES ${METROLOGY_IO_TEST_SOURCES}
  DEPS smoothsim::metrology_io PkgConfig::HDF5 ${OpenCV_LIBS} fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET smoothsim)
  # The end-to-end test spawns the CLI binary: build it first.
  target_compile_definitions(metrology_io_test PRIVATE
                             SMOOTHSIM_BINARY="$<TARGET_FILE:smoothsim>")
  add_dependencies(metrology_io_test smoothsim)
endif()

# The atomic output helper (its own small executable: it needs none of the format libraries).
smoothsim_test(NAME atomic_file_test SOURCES atomic_file_test.cpp DEPS smoothsim::atomic_file)

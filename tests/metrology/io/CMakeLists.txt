# metrology/io tests: formats (with the sample_metropro.dat fixture), round trips, malformed
# files, PNG maps and plots, the figure style and files (PNG/SVG/CSV), and `smoothsim measure`
# end to end. The synthetic .datx is written with the HDF5 C API, PNGs are read back with OpenCV.
find_package(nlohmann_json 3 REQUIRED)
set(METROLOGY_IO_TEST_SOURCES surface_io_test.cpp map_plot_test.cpp figure_test.cpp)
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

# common/io (atomic files, the HDF5 layer): its own small executable, none of the format
# libraries. Kept here until tests/ has a common/ folder (tests/CMakeLists.txt is not ours).
smoothsim_test(NAME common_io_test SOURCES atomic_file_test.cpp h5_test.cpp output_dir_test.cpp
  DEPS smoothsim::common_io
  PCH <catch2/catch.hpp>)

# Disk full (issue 18): an LD_PRELOAD shim fails writes with ENOSPC (no tmpfs mount needed, so it
# runs in any CI sandbox); disk_full_writer runs one writer per process under it.
add_library(enospc_shim MODULE disk_full/enospc_shim.cpp)
target_link_libraries(enospc_shim PRIVATE ${CMAKE_DL_LIBS})
add_executable(disk_full_writer disk_full/disk_full_writer.cpp)
target_link_libraries(disk_full_writer PRIVATE smoothsim_warnings smoothsim::metrology_io
                      smoothsim::calibration_io smoothsim::kinematics)
smoothsim_test(NAME disk_full_test SOURCES disk_full/disk_full_test.cpp
  DEPS smoothsim::metrology_io fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(disk_full_test PRIVATE ENOSPC_SHIM="$<TARGET_FILE:enospc_shim>"
                           DISK_FULL_WRITER="$<TARGET_FILE:disk_full_writer>")
add_dependencies(disk_full_test enospc_shim disk_full_writer)
# The commands that write --out, end to end under the same shim.
if(TARGET smoothsim)
  smoothsim_test(NAME cli_disk_full_test SOURCES disk_full/cli_disk_full_test.cpp
    DEPS smoothsim::metrology_io fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_disk_full_test PRIVATE ENOSPC_SHIM="$<TARGET_FILE:enospc_shim>"
                             SMOOTHSIM_BINARY="$<TARGET_FILE:smoothsim>")
  add_dependencies(cli_disk_full_test enospc_shim smoothsim)
endif()

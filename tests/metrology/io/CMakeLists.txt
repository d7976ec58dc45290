# metrology/io tests: formats (with the sample_metropro.dat fixture), round trips, malformed
# files, PNG maps and plots. The synthetic .datx is written with the HDF5 C API, PNGs are read
# back with OpenCV.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
file(GLOB METROLOGY_IO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
smoothsim_test(NAME metrology_io_test
  SOURCES ${METROLOGY_IO_TEST_SOURCES}
  DEPS smoothsim::metrology_io PkgConfig::HDF5 ${OpenCV_LIBS} fmt::fmt)

# End to end: `smoothsim measure` on the fixture prints the Gwyddion 2.62 numbers as JSON.
if(TARGET smoothsim)
  add_test(NAME metrology_io:measure_cli_json
           COMMAND ${CMAKE_COMMAND} -DSMOOTHSIM=$<TARGET_FILE:smoothsim>
                   -DINPUT=${PROJECT_SOURCE_DIR}/tests/data/sample_metropro.dat
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_measure_json.cmake)
endif()

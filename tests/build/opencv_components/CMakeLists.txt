# A project of its own (ctest --build-and-test, tests/CMakeLists.txt): cmake/OpenCV.cmake without
# OpenCV's CMake package, as on a machine that has only the component packages ./run.sh
# experiments installs. The program writes a PNG through the three libraries and reads it back.
cmake_minimum_required(VERSION 3.25)
project(opencv_components LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
include(${SMOOTHSIM_ROOT}/cmake/OpenCV.cmake)
if(NOT TARGET smoothsim_opencv_imgcodecs)
  message(FATAL_ERROR "cmake/OpenCV.cmake did not take the component-package path")
endif()
add_executable(png_round_trip png_round_trip.cpp)
target_link_libraries(png_round_trip PRIVATE ${OpenCV_LIBS})

smoothsim_test(NAME calibration_test
  SOURCES scenario_test.cpp problem_test.cpp identifier_test.cpp
  DEPS smoothsim::calibration smoothsim::kinematics)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()

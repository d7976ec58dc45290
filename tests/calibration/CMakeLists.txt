smoothsim_test(NAME calibration_test
  SOURCES scenario_test.cpp protocol_test.cpp problem_test.cpp identifier_test.cpp registration_test.cpp
  DEPS smoothsim::calibration smoothsim::kinematics)
add_subdirectory(io)

# Our identifiers against Ceres Solver on the same problem (bench/ceres_identification.hpp).
find_package(Ceres QUIET)
if(Ceres_FOUND)
  smoothsim_test(NAME calibration_ceres_test
    SOURCES ceres_agreement_test.cpp
    DEPS smoothsim::calibration smoothsim::calibration_io smoothsim::kinematics Ceres::ceres)
else()
  message(STATUS "Ceres Solver not found (Debian libceres-dev): calibration_ceres_test not built")
endif()

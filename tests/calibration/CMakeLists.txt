smoothsim_test(NAME calibration_test
  SOURCES scenario_test.cpp problem_test.cpp identifier_test.cpp
  DEPS smoothsim::calibration smoothsim::kinematics)

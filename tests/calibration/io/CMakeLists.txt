smoothsim_test(NAME calibration_io_test
  SOURCES dataset_csv_test.cpp model_file_test.cpp tracker_calibration_test.cpp
  DEPS fmt::fmt smoothsim::calibration_io smoothsim::calibration smoothsim::kinematics)

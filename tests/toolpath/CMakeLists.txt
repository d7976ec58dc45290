# toolpath_test: the core (asphere, raster, placement, execution) against kinematics only, plus one
# test that compensates with models identified by the calibration module (it links calibration;
# the toolpath library does not, DESIGN.md §1).
smoothsim_test(NAME toolpath_test
  SOURCES asphere_test.cpp raster_test.cpp path_pattern_test.cpp execution_test.cpp
          calibrated_compensation_test.cpp touch_off_test.cpp reachability_test.cpp
          imported_path_test.cpp
  DEPS smoothsim::toolpath smoothsim::calibration)

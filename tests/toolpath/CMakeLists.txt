smoothsim_test(NAME toolpath_test
  SOURCES asphere_test.cpp raster_test.cpp execution_test.cpp
  DEPS smoothsim::toolpath)

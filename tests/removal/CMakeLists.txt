# Removal tests: one executable, removal_test.
smoothsim_test(NAME removal_test
  SOURCES bonded_layer_test.cpp contact_convergence_test.cpp pattern_engines_test.cpp
          print_through_test.cpp removal_test.cpp smoothing_factor_test.cpp measured_surface_test.cpp
  DEPS smoothsim::removal smoothsim::toolpath)

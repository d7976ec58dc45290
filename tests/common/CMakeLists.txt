# common: unit factors, the seeded random source (uniform, normal, shuffles), parallelFor.
smoothsim_test(NAME common_test
  SOURCES random_test.cpp units_test.cpp interval_test.cpp parallel_for_test.cpp
  DEPS smoothsim::common
  PCH <catch2/catch.hpp>)

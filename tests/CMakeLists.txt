find_package(Catch2 2 REQUIRED)
include(Catch)

# One shared Catch2 main (v2 single header), compiled once.
add_library(smoothsim_catch_main STATIC catch_main.cpp)
target_link_libraries(smoothsim_catch_main PUBLIC Catch2::Catch2)

# Architecture guard (DESIGN.md §2): the numerical core stays pure.
add_test(NAME architecture:core_is_pure
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_core_purity.cmake)
# The guard itself must be able to fail: run it on a fixture tree with a forbidden include.
add_test(NAME architecture:guard_detects_violation
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/architecture/violating_tree
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_core_purity.cmake)
set_tests_properties(architecture:guard_detects_violation PROPERTIES WILL_FAIL TRUE)

foreach(module IN ITEMS kinematics metrology calibration toolpath removal experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

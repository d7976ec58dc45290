find_package(Catch2 2 REQUIRED)
include(Catch)

# One shared Catch2 main (v2 single header), compiled once.
add_library(smoothsim_catch_main STATIC catch_main.cpp)
target_link_libraries(smoothsim_catch_main PUBLIC Catch2::Catch2)

# Architecture guard (DESIGN.md §1-2): the numerical core stays pure and the modules keep the
# top-level order (SMOOTHSIM_MODULES); every module include is backed by its link line.
set(arch ${CMAKE_CURRENT_SOURCE_DIR}/architecture)
add_test(NAME architecture:core_is_pure_and_ordered
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DMODULES=${SMOOTHSIM_MODULES}"
                 -P ${arch}/check_core_purity.cmake)
add_test(NAME architecture:includes_match_link_lines
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -DMANIFEST=${CMAKE_BINARY_DIR}/architecture/module_links.txt
                 -P ${arch}/check_module_links.cmake)
# The guards themselves must be able to fail: each runs on a fixture tree with one kind of
# violation and passes only if its output names that violation (a crash of the script fails).
foreach(case IN ITEMS purity order io_from_core)
  add_test(NAME architecture:guard_detects_${case}
           COMMAND ${CMAKE_COMMAND} -DROOT=${arch}/violating_tree/${case} "-DMODULES=${SMOOTHSIM_MODULES}"
                   -P ${arch}/check_core_purity.cmake)
endforeach()
set_tests_properties(architecture:guard_detects_purity PROPERTIES
                     PASS_REGULAR_EXPRESSION "metrology/bad.cpp: #include <iostream> \\(the core stays pure")
set_tests_properties(architecture:guard_detects_order PROPERTIES
                     PASS_REGULAR_EXPRESSION "module kinematics must not include toolpath, listed after it")
set_tests_properties(architecture:guard_detects_io_from_core PROPERTIES
                     PASS_REGULAR_EXPRESSION "core module calibration must not include the io target metrology/io")
add_test(NAME architecture:links_detect_missing_dependency
         COMMAND ${CMAKE_COMMAND} -DROOT=${arch}/violating_tree/links
                 -DMANIFEST=${arch}/violating_tree/links/module_links.txt
                 -P ${arch}/check_module_links.cmake)
set_tests_properties(architecture:links_detect_missing_dependency PROPERTIES
                     PASS_REGULAR_EXPRESSION "removal/simulate.hpp: #include \"toolpath/path.hpp\" \\(removal does not link the module toolpath\\)")

# cmake/OpenCV.cmake without OpenCV's CMake package (the packages of ./run.sh experiments): a
# separate project, configured, built and run.
add_test(NAME build:opencv_from_component_packages
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/build/opencv_components
                 ${CMAKE_CURRENT_BINARY_DIR}/build/opencv_components
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DSMOOTHSIM_ROOT=${PROJECT_SOURCE_DIR}
                                 -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON
                 --test-command png_round_trip)
set_tests_properties(build:opencv_from_component_packages PROPERTIES
                     PASS_REGULAR_EXPRESSION "-byte PNG, identical")
# Neither the CMake package nor the libraries (every prefix ignored): the configure error names
# the missing component and the Debian package to install.
add_test(NAME build:opencv_missing_names_the_package
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/build/opencv_components
                 -B ${CMAKE_CURRENT_BINARY_DIR}/build/opencv_missing
                 -DSMOOTHSIM_ROOT=${PROJECT_SOURCE_DIR} -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON
                 "-DCMAKE_IGNORE_PREFIX_PATH=/usr$<SEMICOLON>/")
set_tests_properties(build:opencv_missing_names_the_package PROPERTIES
                     PASS_REGULAR_EXPRESSION "OpenCV core not found .*install the Debian[ \n]+package[ \n]+libopencv-core-dev")

# One test directory per module, in the module order (tests/metrology/io and
# tests/calibration/io are added by their module's test directory).
foreach(module IN ITEMS common kinematics metrology calibration toolpath removal experiments)
  add_subdirectory(${module})
endforeach()

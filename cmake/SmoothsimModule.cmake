# smoothsim_module(NAME name SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One static library per module, exported as smoothsim::<name>. Includes are rooted at the
# repository top (#include "metrology/psd.hpp").
function(smoothsim_module)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target smoothsim_${ARG_NAME})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(smoothsim::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE smoothsim_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# smoothsim_test(NAME name SOURCES ... DEPS ...)
# One Catch2 v2 executable; every TEST_CASE becomes its own ctest entry.
function(smoothsim_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE smoothsim_catch_main smoothsim_warnings ${ARG_DEPS})
  target_compile_definitions(${ARG_NAME} PRIVATE
    SMOOTHSIM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    SMOOTHSIM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  catch_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}:")
endfunction()

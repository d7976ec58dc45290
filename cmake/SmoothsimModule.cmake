# smoothsim_precompile(<target> <header>...): with SMOOTHSIM_PCH, the third-party <header>s
# are parsed once per target into a precompiled header instead of once per source file
# (BENCHMARKS.md, "Time to an answer": CLI11 alone costs ~4 s of parsing per source file). Only
# headers the target's include path reaches; the sources still include what they use (the
# build with SMOOTHSIM_PCH=OFF and SMOOTHSIM_UNITY=OFF, ./run.sh fuzz, checks that they do).
function(smoothsim_precompile target)
  if(SMOOTHSIM_PCH AND ARGN)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# smoothsim_fast_build(<target> [COLD]): with SMOOTHSIM_UNITY, the target's sources are
# compiled as unity batches of 8 (each template instantiated and optimised once per batch, not
# once per file); COLD (code off the hot path: the CLI, the io layers, the experiments'
# orchestration) compiles a Release build at -O1 instead of -O3. Both leave every result bit
# for bit the same (no -ffast-math, no FMA contraction: GCC keeps IEEE order at every level);
# BENCHMARKS.md "Time to an answer" has the build and run times.
function(smoothsim_fast_build target)
  cmake_parse_arguments(ARG "COLD" "" "" ${ARGN})
  if(SMOOTHSIM_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  if(ARG_COLD)
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
endfunction()

# smoothsim_module(NAME name SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [PCH <header>...]
#                  [COLD])
# One static library per module, exported as smoothsim::<name>. Includes are rooted at the
# repository top (#include "metrology/psd.hpp"). Every module is recorded (with the directory of
# its sources) for the include-against-link-line check, smoothsim_write_module_manifest().
# PCH: the heavy third-party headers its sources include (smoothsim_precompile; used when
# SMOOTHSIM_UNITY is off). COLD: see smoothsim_fast_build.
function(smoothsim_module)
  cmake_parse_arguments(ARG "COLD" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;PCH" ${ARGN})
  set(target smoothsim_${ARG_NAME})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(smoothsim::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE smoothsim_warnings ${ARG_PRIVATE_DEPS})
  if(NOT SMOOTHSIM_UNITY)
    # A unity batch parses each header once already: with only 1–3 batches per module, building
    # the precompiled header cost more than it saved (BENCHMARKS.md "Time to an answer").
    smoothsim_precompile(${target} ${ARG_PCH})
  endif()
  if(ARG_COLD)
    smoothsim_fast_build(${target} COLD)
  else()
    smoothsim_fast_build(${target})
  endif()
  file(RELATIVE_PATH dir ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${target} PROPERTIES SMOOTHSIM_MODULE_DIR ${dir})
  set_property(GLOBAL APPEND PROPERTY SMOOTHSIM_MODULE_TARGETS ${target})
endfunction()

# _smoothsim_usage_closure(<target> <out-var>): the module targets whose headers <target> may
# include: its direct link dependencies and, through them, what they link PUBLIC (CMake's usage
# requirements; $<LINK_ONLY:...> entries, the PRIVATE links of a static library, do not count).
function(_smoothsim_usage_closure target out)
  get_target_property(todo ${target} LINK_LIBRARIES)
  set(seen "")
  while(todo)
    list(POP_FRONT todo dep)
    if(NOT TARGET ${dep} OR dep MATCHES "^\\$<")
      continue()
    endif()
    get_target_property(real ${dep} ALIASED_TARGET)
    if(real)
      set(dep ${real})
    endif()
    if(dep IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${dep})
    get_target_property(next ${dep} INTERFACE_LINK_LIBRARIES)
    if(next)
      list(APPEND todo ${next})
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# smoothsim_write_module_manifest(<file>): one line per module directory,
#   <dir>=<dir>,<allowed dir>,...
# the directories of the modules its targets link (a directory with two targets gets the union).
function(smoothsim_write_module_manifest file)
  get_property(targets GLOBAL PROPERTY SMOOTHSIM_MODULE_TARGETS)
  set(dirs "")
  foreach(target IN LISTS targets)
    get_target_property(dir ${target} SMOOTHSIM_MODULE_DIR)
    list(APPEND dirs ${dir})
    _smoothsim_usage_closure(${target} closure)
    foreach(dep IN LISTS closure)
      get_target_property(dep_dir ${dep} SMOOTHSIM_MODULE_DIR)
      if(dep_dir)
        list(APPEND allowed_${dir} ${dep_dir})
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES dirs)
  set(content "")
  foreach(dir IN LISTS dirs)
    set(allowed ${dir} ${allowed_${dir}})
    list(REMOVE_DUPLICATES allowed)
    list(JOIN allowed "," allowed)
    string(APPEND content "${dir}=${allowed}\n")
  endforeach()
  file(WRITE ${file} "${content}")
endfunction()

# smoothsim_test(NAME name SOURCES ... DEPS ... [PCH <header>...])
# One Catch2 v2 executable; every TEST_CASE becomes its own ctest entry. Test inputs come from
# the repository: SMOOTHSIM_DATA_DIR (data/: the IRB120 + FARO set, the MetroPro sample) and
# SMOOTHSIM_TEST_DATA_DIR (tests/data/: small fixtures of the tests themselves).
# PCH (default: Catch2, Eigen and fmt, which every test but common's includes): smoothsim_precompile.
function(smoothsim_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;PCH" ${ARGN})
  if(NOT DEFINED ARG_PCH)
    set(ARG_PCH <catch2/catch.hpp> <Eigen/Dense> <Eigen/Geometry> <fmt/format.h>)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE smoothsim_catch_main smoothsim_warnings ${ARG_DEPS})
  smoothsim_precompile(${ARG_NAME} ${ARG_PCH})
  target_compile_definitions(${ARG_NAME} PRIVATE
    SMOOTHSIM_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SMOOTHSIM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  catch_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}:")
endfunction()

cmake_minimum_required(VERSION 3.25)
project(smoothsim VERSION 0.1.0 LANGUAGES CXX)

# --- Global settings ---------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SMOOTHSIM_WERROR "Treat warnings as errors (on in CI)" OFF)
if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(SMOOTHSIM_WERROR ON CACHE BOOL "" FORCE)
endif()
option(SMOOTHSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SMOOTHSIM_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(SMOOTHSIM_PCH "Precompiled third-party headers per target (cmake/SmoothsimModule.cmake)" ON)
option(SMOOTHSIM_UNITY "Unity builds of the module libraries (cmake/SmoothsimModule.cmake)" ON)
# Reliability builds (./run.sh sanitize, ./run.sh fuzz; README "Sanitizers and fuzzing").
option(SMOOTHSIM_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SMOOTHSIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies the sanitizers)" OFF)
if(SMOOTHSIM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SMOOTHSIM_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
if(SMOOTHSIM_SANITIZE OR SMOOTHSIM_FUZZ)
  set(SMOOTHSIM_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                                -fno-omit-frame-pointer)
  add_compile_options(${SMOOTHSIM_SANITIZER_FLAGS})
  add_link_options(${SMOOTHSIM_SANITIZER_FLAGS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Under ASan GCC 12 warns maybe-uninitialized inside libstdc++ (std::regex, std::function)
    # and stringop-overflow / array-bounds on vector::resize(size() - k) (a memset bound of
    # 2^64 - k on a path the instrumentation invents): false positives; the normal build keeps
    # these warnings.
    add_compile_options(-Wno-maybe-uninitialized -Wno-stringop-overflow -Wno-array-bounds)
  endif()
  if(SMOOTHSIM_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library
  endif()
endif()

add_library(smoothsim_warnings INTERFACE)
target_compile_options(smoothsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wnull-dereference)
if(SMOOTHSIM_WERROR)
  target_compile_options(smoothsim_warnings INTERFACE -Werror)
endif()

# --- Third-party dependencies (all from Debian's packages; run.sh installs them) ----------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(fmt REQUIRED)
find_package(OpenMP)
include(cmake/OpenCV.cmake)  # OpenCV_LIBS: core, imgproc, imgcodecs

include(cmake/SmoothsimModule.cmake)
include(cmake/GitRevision.cmake)

# --- Modules, listed once, in dependency order (DESIGN.md §1: data flows left to right) --------
#   common -> every module,  kinematics -> calibration,  kinematics -> toolpath -> removal,
#   metrology -> removal,  everything -> experiments. A module never includes a module listed after it, and the core
#   (common, kinematics, metrology, calibration, toolpath, removal) never includes an io target
#   (<module>/io); tests/architecture checks both against this list and every include against the
#   module's link line.
#   common/io (smoothsim_common_io: atomic files, the HDF5 layer) goes right after common.
set(SMOOTHSIM_MODULES common common/io kinematics metrology metrology/io calibration calibration/io toolpath
                      removal experiments)
foreach(module IN LISTS SMOOTHSIM_MODULES)
  add_subdirectory(${module})
endforeach()

if(SMOOTHSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SMOOTHSIM_BUILD_TESTS OR SMOOTHSIM_FUZZ)
  add_subdirectory(tests/fuzz)  # fuzz targets (SMOOTHSIM_FUZZ) or their regression ctests
endif()
if(SMOOTHSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Every module's allowed include directories, from its link line, for
# tests/architecture/check_module_links.cmake (after every target is defined).
smoothsim_write_module_manifest(${CMAKE_BINARY_DIR}/architecture/module_links.txt)

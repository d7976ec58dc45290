# The command line: thin commands over the core (STYLE.md "Experiments are thin").
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Each subcommand lives in its own command_<name>.cpp and is registered in main.cpp.
file(GLOB SMOOTHSIM_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/command_*.cpp)
add_library(smoothsim_cli STATIC cli_util.cpp ${SMOOTHSIM_COMMAND_SOURCES})
target_include_directories(smoothsim_cli PUBLIC ${PROJECT_SOURCE_DIR} ${SMOOTHSIM_GENERATED_DIR})
target_link_libraries(smoothsim_cli PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE smoothsim_warnings)
add_dependencies(smoothsim_cli smoothsim_git_revision)
# Link every module (and io target) that exists so far, in dependency order.
foreach(module IN ITEMS kinematics metrology atomic_file metrology_io calibration calibration_io toolpath
                    removal)
  if(TARGET smoothsim_${module})
    target_link_libraries(smoothsim_cli PUBLIC smoothsim::${module})
  endif()
endforeach()

# `toolpath` (command_toolpath.cpp) writes toolpath.h5 with the HDF5 C API and draws the Fig 9
# maps with OpenCV.
if(NOT TARGET PkgConfig::HDF5)
  pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5)
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(smoothsim_cli PRIVATE PkgConfig::HDF5 ${OpenCV_LIBS})

# `experiment run`: the Experiments I-III pipeline, summary and report helpers (the config reader
# reuses simulate's TOML parser, simulate_config.cpp, and needs toml++); h5_writer.cpp writes
# experiments.h5 and calibration.h5.
target_sources(smoothsim_cli PRIVATE pipeline.cpp fit.cpp summary.cpp report.cpp h5_writer.cpp)

# `simulate` (and `experiment run`): the TOML config parser, simulate_config.cpp, with toml++
# from Debian's libtomlplusplus-dev.
find_package(tomlplusplus REQUIRED)
target_sources(smoothsim_cli PRIVATE simulate_config.cpp)
target_link_libraries(smoothsim_cli PUBLIC tomlplusplus::tomlplusplus)  # in simulate_config.hpp

# `sweep` (command_sweep.cpp): cases on threads and MPI ranks (OpenMPI from Debian's
# libopenmpi-dev; a plain run does not initialize MPI, sweep_runner.hpp). The C API, found
# through the CXX component (the project enables no C language) without the C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
target_sources(smoothsim_cli PRIVATE sweep.cpp sweep_store.cpp sweep_runner.cpp)
target_link_libraries(smoothsim_cli PRIVATE MPI::MPI_CXX Threads::Threads)

add_executable(smoothsim main.cpp)
target_link_libraries(smoothsim PRIVATE smoothsim_cli smoothsim_warnings)

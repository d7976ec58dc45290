# experiments/: the paper's experiments on top of the core, in three layers (ARCHITECTURE.md):
#   smoothsim_experiments     lib/  configs, the wiring of a group, fit, sweeps (no CLI; reads its
#                                   inputs: configs, a measured map, a path file; writes no files)
#   smoothsim_experiments_io  io/   every file the experiments write: HDF5, JSON, report, figures
#   smoothsim_cli + smoothsim cli/  one thin command_<name>.cpp per subcommand (CLI11)
# Each layer links only the one below it and the modules it includes.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
# `sweep`: cases on threads and MPI ranks (OpenMPI; a plain run does not initialize MPI). The C
# API, found through the CXX component (the project enables no C language).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

smoothsim_module(NAME experiments
  SOURCES lib/config_keys.cpp lib/config_key_table.cpp lib/simulate_config.cpp lib/pipeline.cpp
          lib/run_experiments.cpp
          lib/fit.cpp lib/sweep.cpp lib/sweep_runner.cpp lib/utc_now.cpp lib/groups.cpp
          lib/realisations.cpp lib/paper_metrology.cpp lib/parameter_table.cpp lib/budget.cpp
          lib/start_surface.cpp lib/path_file.cpp lib/part_placement.cpp lib/robot_setup.cpp
  PUBLIC_DEPS smoothsim::kinematics smoothsim::metrology smoothsim::calibration smoothsim::toolpath
              smoothsim::removal tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  # metrology_io: [surface] file (lib/start_surface.cpp); calibration_io: the [robot] true_model
  # and [[group]] model files (lib/robot_setup.cpp)
  PRIVATE_DEPS smoothsim::metrology_io smoothsim::calibration_io smoothsim::git_revision fmt::fmt MPI::MPI_CXX
               Threads::Threads
  PCH <Eigen/Dense> <Eigen/Geometry> <fmt/format.h> <nlohmann/json.hpp> <toml++/toml.h>
  COLD)

smoothsim_module(NAME experiments_io
  SOURCES io/h5_writer.cpp io/summary.cpp io/report.cpp io/report_figure.cpp io/sweep_store.cpp
          io/sweep_report.cpp
          io/toolpath_h5.cpp io/toolpath_figures.cpp io/toolpath_summary.cpp
          io/calibration_output.cpp
          io/realisation_store.cpp io/realisation_report.cpp io/measure_output.cpp
          io/budget_report.cpp
  PUBLIC_DEPS smoothsim::experiments
  PRIVATE_DEPS smoothsim::metrology_io smoothsim::common_io smoothsim::git_revision PkgConfig::HDF5
               ${OpenCV_LIBS} fmt::fmt
  PCH <Eigen/Dense> <Eigen/Geometry> <fmt/format.h> <nlohmann/json.hpp> <toml++/toml.h>
  COLD)

smoothsim_module(NAME cli
  SOURCES cli/cli_util.cpp cli/options.cpp
          cli/command_calibrate.cpp cli/command_check.cpp cli/command_evaluate.cpp
          cli/command_experiment_calibration.cpp cli/command_experiment_fit.cpp
          cli/command_experiment_run.cpp cli/command_kinematics.cpp cli/command_measure.cpp
          cli/command_simulate.cpp cli/command_sweep.cpp cli/command_toolpath.cpp cli/realisations_run.cpp
  PUBLIC_DEPS CLI11::CLI11 smoothsim::experiments_io
  PRIVATE_DEPS smoothsim::calibration_io smoothsim::metrology_io smoothsim::common_io
               smoothsim::git_revision PkgConfig::HDF5 ${OpenCV_LIBS} fmt::fmt
  PCH <CLI/CLI.hpp> <Eigen/Dense> <Eigen/Geometry> <fmt/format.h> <nlohmann/json.hpp> <toml++/toml.h>
  COLD)

add_executable(smoothsim cli/main.cpp cli/allocation.cpp)
target_link_libraries(smoothsim PRIVATE smoothsim::cli smoothsim::common_io smoothsim::git_revision
                      fmt::fmt smoothsim_warnings)
smoothsim_fast_build(smoothsim COLD)
# allocation.cpp replaces operator new/delete: in one unity file with main.cpp, GCC would see the
# replacement inline and flag every new/delete pair as mismatched.
set_source_files_properties(cli/allocation.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

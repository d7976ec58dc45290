# The tests mirror experiments/: lib/ (configs, fit, sweep expansion: the library alone, no
# CLI11), io/ (the result store), cli/ (end to end through the commands or the binary).
smoothsim_test(NAME experiments_lib_test
               SOURCES lib/config_test.cpp lib/fit_test.cpp lib/sweep_test.cpp
                       lib/second_reflector_test.cpp lib/height_reference_test.cpp lib/budget_test.cpp
                       lib/inputs_test.cpp lib/robot_setup_test.cpp lib/run_experiments_test.cpp
               DEPS smoothsim_experiments smoothsim_calibration_io)
smoothsim_test(NAME experiments_io_test SOURCES io/sweep_store_test.cpp io/sweep_report_test.cpp
                       io/realisation_store_test.cpp
                       io/summary_reference_test.cpp
               DEPS smoothsim_experiments_io)
# `experiment run` / `check` in process through the commands (the CLI library).
smoothsim_test(NAME experiments_cli_test SOURCES cli/experiment_run_test.cpp DEPS smoothsim_cli)

# The report page in headless Chromium (skipped, exit 77, where chromium is not installed).
add_executable(report_render_test cli/report_render_test.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(report_render_test PRIVATE ${OpenCV_LIBS} PkgConfig::HDF5
                      nlohmann_json::nlohmann_json smoothsim_warnings)
add_test(NAME experiments:report_renders_in_headless_chromium
         COMMAND report_render_test $<TARGET_FILE:smoothsim> ${PROJECT_SOURCE_DIR}/experiments/configs)
set_tests_properties(experiments:report_renders_in_headless_chromium PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)

# The sweep report page in headless Chromium, from a tiny real sweep (3 cases), and the same page
# after a resumed run (skipped, exit 77, where chromium is not installed).
add_executable(sweep_report_render_test cli/sweep_report_render_test.cpp)
target_link_libraries(sweep_report_render_test PRIVATE ${OpenCV_LIBS} smoothsim_warnings)
add_test(NAME experiments:sweep_report_renders_in_headless_chromium
         COMMAND sweep_report_render_test $<TARGET_FILE:smoothsim> ${PROJECT_SOURCE_DIR}/experiments/configs)
set_tests_properties(experiments:sweep_report_renders_in_headless_chromium PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)

# Bad-input suite: one ctest per row of bad_input_cases.txt (every command × missing file, wrong
# format, NaN, out-of-range value, unknown key, existing output): the exact exit code and the
# exact one-line stderr message (bad_input_case.cmake). Fixtures in bad_input/.
set(SMOOTHSIM_BAD_INPUT_TABLE ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_cases.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SMOOTHSIM_BAD_INPUT_TABLE})
file(READ ${SMOOTHSIM_BAD_INPUT_TABLE} bad_input_table)  # not file(STRINGS): rows hold '[' and ';'
string(REGEX MATCHALL "\n[a-z_]+:[a-z_]+ \\| " bad_input_rows "\n${bad_input_table}")
foreach(row IN LISTS bad_input_rows)
  string(REGEX MATCH "[a-z_]+:[a-z_]+" case "${row}")
  string(REPLACE ":" "_" scratch "${case}")
  # ASan's allocator aborts on a request above its limit (or, with allocator_may_return_null,
  # prints its own warning line) instead of letting operator new throw std::bad_alloc: the
  # one-line out-of-memory message is tested in the plain build only.
  if(SMOOTHSIM_SANITIZE AND case MATCHES "out_of_memory")
    continue()
  endif()
  add_test(NAME bad_input:${case}
           COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:smoothsim> -DTABLE=${SMOOTHSIM_BAD_INPUT_TABLE}
                   -DROW=${case} -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/bad_input
                   -DREPO=${PROJECT_SOURCE_DIR}
                   -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/bad_input_scratch/${scratch}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_case.cmake)
  set_tests_properties(bad_input:${case} PROPERTIES LABELS bad_input TIMEOUT 300)
endforeach()

# `smoothsim sweep` end to end through the
# real binary: a sweep under mpirun -np 2 and on 2 threads gives the one-process table
# (SKIP, exit 77, without mpirun), and a run killed after its first case file resumes.
find_program(SMOOTHSIM_MPIRUN NAMES mpirun mpiexec)
if(NOT SMOOTHSIM_MPIRUN)
  set(SMOOTHSIM_MPIRUN "")
endif()
add_executable(sweep_e2e_test cli/sweep_e2e_test.cpp)
target_link_libraries(sweep_e2e_test PRIVATE smoothsim_warnings)
foreach(mode IN ITEMS mpi_equals_one_process kill_and_resume)
  add_test(NAME experiments:sweep_${mode}
           COMMAND sweep_e2e_test ${mode} $<TARGET_FILE:smoothsim>
                   ${PROJECT_SOURCE_DIR}/experiments/configs "${SMOOTHSIM_MPIRUN}")
  set_tests_properties(experiments:sweep_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# Ctrl-C while the outputs are written: ended by SIGINT, no temporary left, outputs complete.
add_test(NAME experiments:sigint_leaves_no_partial_output
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt_test.sh $<TARGET_FILE:smoothsim>
                 ${PROJECT_SOURCE_DIR}/experiments/configs
                 ${CMAKE_CURRENT_BINARY_DIR}/interrupt_scratch)
set_tests_properties(experiments:sigint_leaves_no_partial_output PROPERTIES TIMEOUT 600)

# --force writes into an existing output directory, replaces same-named files, keeps the others.
add_test(NAME experiments:force_replaces_outputs_keeps_others
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/force_test.sh $<TARGET_FILE:smoothsim>
                 ${PROJECT_SOURCE_DIR}/data/sample_metropro.dat
                 ${CMAKE_CURRENT_BINARY_DIR}/force_scratch)
set_tests_properties(experiments:force_replaces_outputs_keeps_others PROPERTIES TIMEOUT 300)

# A second run into a --out DIR another run holds (OutputDirLock): exit 2, one line naming it.
add_test(NAME experiments:second_run_into_locked_out_dir_exits_2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/output_lock_test.sh $<TARGET_FILE:smoothsim>
                 ${PROJECT_SOURCE_DIR}/experiments/configs
                 ${CMAKE_CURRENT_BINARY_DIR}/output_lock_scratch)
set_tests_properties(experiments:second_run_into_locked_out_dir_exits_2 PROPERTIES TIMEOUT 300)

# One wiring: `toolpath` and `experiment run` report the same path_en_rms_mm for BC and M5.
find_package(nlohmann_json 3 REQUIRED)
add_executable(toolpath_wiring_test cli/toolpath_wiring_test.cpp)
target_link_libraries(toolpath_wiring_test PRIVATE nlohmann_json::nlohmann_json smoothsim_warnings)
add_test(NAME experiments:toolpath_and_experiment_run_share_the_wiring
         COMMAND toolpath_wiring_test $<TARGET_FILE:smoothsim> ${PROJECT_SOURCE_DIR}/experiments/configs
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# --quick keeps the default's 12 passes (issue 15): > 300 s under ASan on 2 cores.
set_tests_properties(experiments:toolpath_and_experiment_run_share_the_wiring PROPERTIES TIMEOUT 1500)

# `experiment run --realisations 3` under mpirun -np 2 = on 2 threads (SKIP, exit 77, without
# mpirun).
add_executable(realisations_mpi_test cli/realisations_mpi_test.cpp)
target_link_libraries(realisations_mpi_test PRIVATE nlohmann_json::nlohmann_json smoothsim_warnings)
add_test(NAME experiments:realisations_mpi_equals_threads
         COMMAND realisations_mpi_test $<TARGET_FILE:smoothsim> ${PROJECT_SOURCE_DIR}/experiments/configs
                 "${SMOOTHSIM_MPIRUN}")
set_tests_properties(experiments:realisations_mpi_equals_threads PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

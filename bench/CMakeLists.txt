# Benchmarks (Google Benchmark), one executable per source, each linked to the modules it
# includes. bench/run_all.sh runs them all and prints the summary table (target bench_all);
# results and the machine go into BENCHMARKS.md.
find_package(benchmark REQUIRED)
# Ceres Solver only for ceres_bench (our LM/CILM against Ceres on the same problem).
find_package(Ceres QUIET)

set(SMOOTHSIM_BENCH_TARGETS "")
# smoothsim_bench(<name> <module>...): bench/<name>.cpp as the executable <name>.
function(smoothsim_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE benchmark::benchmark smoothsim_warnings ${ARGN})
  target_compile_definitions(${name} PRIVATE SMOOTHSIM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  set(SMOOTHSIM_BENCH_TARGETS ${SMOOTHSIM_BENCH_TARGETS} ${name} PARENT_SCOPE)
endfunction()
smoothsim_bench(kinematics_bench smoothsim::common smoothsim::kinematics)
smoothsim_bench(metrology_bench smoothsim::common smoothsim::metrology)
smoothsim_bench(toolpath_bench smoothsim::common smoothsim::kinematics smoothsim::toolpath)
smoothsim_bench(removal_bench smoothsim::removal)
smoothsim_bench(calibration_bench smoothsim::calibration)
if(Ceres_FOUND)
  smoothsim_bench(ceres_bench smoothsim::kinematics smoothsim::calibration smoothsim::calibration_io
                  Ceres::ceres)
else()
  message(STATUS "Ceres Solver not found (Debian libceres-dev): ceres_bench is not built")
endif()

# The FFTW wisdom generator (not a benchmark): bench/make_fftw_wisdom.cpp.
add_executable(make_fftw_wisdom make_fftw_wisdom.cpp)
target_link_libraries(make_fftw_wisdom PRIVATE smoothsim_warnings smoothsim::metrology
                      smoothsim::common_io)

# `cmake --build <dir> --target bench_all`: every benchmark at full length, then the table
# (bench/run_all.sh; the smoothsim binary for the `experiment run all` figure).
add_custom_target(bench_all
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_all.sh --build-dir ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Running every benchmark (several minutes) and printing the summary table")
add_dependencies(bench_all ${SMOOTHSIM_BENCH_TARGETS} smoothsim)

# Smoke test (label bench-smoke): every benchmark executable runs its cheap benchmarks once,
# so the benchmarks cannot rot, and the summary script reduces their JSON (run_all.sh --smoke).
if(SMOOTHSIM_BUILD_TESTS)
  add_test(NAME bench-smoke:run_all
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_all.sh --smoke --build-dir ${CMAKE_BINARY_DIR}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_run)
  set_tests_properties(bench-smoke:run_all PROPERTIES LABELS bench-smoke TIMEOUT 120)
  # The table script on a recorded run: every figure and ratio as expected.
  add_test(NAME bench-smoke:summarize_fixture
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/summarize.py --self-test)
  set_tests_properties(bench-smoke:summarize_fixture PROPERTIES LABELS bench-smoke)
endif()

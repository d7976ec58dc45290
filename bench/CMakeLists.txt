# Benchmarks (Google Benchmark). Each bench/<name>_bench.cpp becomes the executable <name>_bench,
# linked to every module that exists. bench/run_all.sh runs them all and prints the summary table
# (target bench_all); results and the machine go into BENCHMARKS.md.
find_package(benchmark REQUIRED)
# Ceres Solver only for ceres_bench (our LM/CILM against Ceres on the same problem).
find_package(Ceres QUIET)
set(SMOOTHSIM_IRB120_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/irb120_faro" CACHE PATH
    "The real IRB120 + FARO data set (train_smr1.csv, read only) for ceres_bench")

file(GLOB SMOOTHSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
set(SMOOTHSIM_BENCH_TARGETS "")
foreach(src IN LISTS SMOOTHSIM_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "ceres_bench" AND NOT Ceres_FOUND)
    message(STATUS "Ceres Solver not found (Debian libceres-dev): ceres_bench is not built")
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark smoothsim_warnings)
  foreach(module IN ITEMS kinematics metrology metrology_io calibration calibration_io toolpath removal)
    if(TARGET smoothsim_${module})
      target_link_libraries(${name} PRIVATE smoothsim::${module})
    endif()
  endforeach()
  list(APPEND SMOOTHSIM_BENCH_TARGETS ${name})
endforeach()
if(TARGET ceres_bench)
  target_link_libraries(ceres_bench PRIVATE Ceres::ceres)
  target_compile_definitions(ceres_bench PRIVATE
    SMOOTHSIM_IRB120_DATA_DIR="${SMOOTHSIM_IRB120_DATA_DIR}")
endif()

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

# Benchmarks (Google Benchmark). Each bench/<name>_bench.cpp becomes the executable <name>_bench,
# linked to every module that exists. Results and the machine go into BENCHMARKS.md.
find_package(benchmark REQUIRED)
file(GLOB SMOOTHSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src IN LISTS SMOOTHSIM_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark smoothsim_warnings)
  foreach(module IN ITEMS kinematics metrology metrology_io calibration calibration_io toolpath removal)
    if(TARGET smoothsim_${module})
      target_link_libraries(${name} PRIVATE smoothsim::${module})
    endif()
  endforeach()
endforeach()

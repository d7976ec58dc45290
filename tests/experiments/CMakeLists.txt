# End-to-end tests of `smoothsim experiment run` / `fit` / `check` (in-process through the CLI
# library).
smoothsim_test(NAME experiments_test
               SOURCES experiment_run_test.cpp fit_test.cpp
               DEPS smoothsim_cli)

# The report page in headless Chromium (skipped, exit 77, where chromium is not installed).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(report_render_test report_render_test.cpp)
target_link_libraries(report_render_test PRIVATE ${OpenCV_LIBS} smoothsim_warnings)
add_test(NAME experiments:report_renders_in_headless_chromium
         COMMAND report_render_test $<TARGET_FILE:smoothsim> ${PROJECT_SOURCE_DIR}/experiments/configs)
set_tests_properties(experiments:report_renders_in_headless_chromium PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS browser)

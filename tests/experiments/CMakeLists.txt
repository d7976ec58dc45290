# End-to-end tests of `smoothsim experiment run` / `check` (in-process through the CLI library).
smoothsim_test(NAME experiments_test
               SOURCES experiment_run_test.cpp
               DEPS smoothsim_cli)

# One row of the bad-input table (bad_input_cases.txt), run as one ctest:
#   cmake -DBIN=smoothsim -DTABLE=bad_input_cases.txt -DROW=<name> -DDATA=<fixture dir>
#         -DREPO=<source root> -DSCRATCH=<fresh dir> -P bad_input_case.cmake
# A row is "name | exit code | stderr line | arguments": fields split at the first three " | ".
# The row is read here (not passed on the command line), so messages may hold ';' and quotes.
# Passes when smoothsim, run in SCRATCH, exits with exactly that code and its stderr is exactly
# that one line (so: no stack trace, no "terminate called", no HDF5/OpenCV diagnostics).
# @DATA@, @REPO@ and @SCRATCH@ in the arguments and in the expected line stand for the paths.
foreach(var BIN TABLE ROW DATA REPO SCRATCH)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "bad_input_case.cmake: -D${var}=... missing")
  endif()
endforeach()

# Read as one string, not as a CMake list: messages hold '[', ']' and ';', which lists mangle.
file(READ "${TABLE}" table)
string(REGEX MATCHALL "\n${ROW} \\| " names "\n${table}")
list(LENGTH names n_rows)
if(NOT n_rows EQUAL 1)
  message(FATAL_ERROR "${TABLE}: ${n_rows} rows named '${ROW}', expected one")
endif()
string(REGEX MATCH "\n${ROW} \\| [^\n]*" row "\n${table}")
string(SUBSTRING "${row}" 1 -1 rest)
foreach(field NAME EXIT EXPECTED)
  string(FIND "${rest}" " | " at)
  if(at LESS 0)
    message(FATAL_ERROR "${TABLE}: row '${ROW}' has fewer than four ' | '-separated fields")
  endif()
  string(SUBSTRING "${rest}" 0 ${at} ${field})
  math(EXPR at "${at} + 3")
  string(SUBSTRING "${rest}" ${at} -1 rest)
endforeach()
set(command "${rest}")
foreach(name DATA REPO SCRATCH)
  string(REPLACE "@${name}@" "${${name}}" command "${command}")
  string(REPLACE "@${name}@" "${${name}}" EXPECTED "${EXPECTED}")
endforeach()
separate_arguments(arguments UNIX_COMMAND "${command}")

# A fresh scratch directory holding an earlier run's output directory and files (--force cases).
file(REMOVE_RECURSE "${SCRATCH}")
file(MAKE_DIRECTORY "${SCRATCH}/existing")
file(WRITE "${SCRATCH}/existing/previous_run.txt" "an earlier run\n")
file(WRITE "${SCRATCH}/existing/sample_metropro_map.png" "an earlier measure --out existing\n")
file(WRITE "${SCRATCH}/existing.json" "{}\n")
file(WRITE "${SCRATCH}/existing.csv" "x\n")

execute_process(COMMAND "${BIN}" ${arguments}
                WORKING_DIRECTORY "${SCRATCH}"
                RESULT_VARIABLE code
                OUTPUT_VARIABLE out
                ERROR_VARIABLE err
                TIMEOUT 300)

set(problems "")
if(NOT "${code}" STREQUAL "${EXIT}")
  string(APPEND problems "  exit code '${code}', expected ${EXIT}\n")
endif()
string(REGEX MATCHALL "\n" newlines "${err}")
list(LENGTH newlines n_lines)
if(NOT n_lines EQUAL 1 OR NOT err MATCHES "\n$")
  string(APPEND problems "  stderr has ${n_lines} line break(s), expected exactly one line\n")
endif()
string(REGEX REPLACE "\n$" "" line "${err}")
if(NOT line STREQUAL EXPECTED)
  string(APPEND problems "  stderr line differs, expected:\n  ${EXPECTED}\n")
endif()
if(problems)
  message(FATAL_ERROR "smoothsim ${command}\n${problems}--- stderr ---\n${err}--- stdout ---\n${out}")
endif()
message(STATUS "ok: exit ${code}: ${line}")

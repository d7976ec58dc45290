# smoothsim::common — what every module shares: unit scale factors (units.hpp) and the seeded
# random source with its normal draws and shuffles (random.hpp), the summary of N realisations
# with its 95 % intervals (interval.hpp), independent tasks on threads (parallel_for.hpp), the
# huge-page hint for large arrays (huge_pages.hpp), elapsed time (stopwatch.hpp). Pure, first in the module order.
find_package(Threads REQUIRED)
smoothsim_module(NAME common
  SOURCES random.cpp interval.cpp parallel_for.cpp huge_pages.cpp
  PRIVATE_DEPS Threads::Threads)

# common/io (atomic output files, the HDF5 layer, the output-directory lock) is the io target
# smoothsim_common_io, listed after common in the top-level SMOOTHSIM_MODULES.

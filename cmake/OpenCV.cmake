# OpenCV core, imgproc and imgcodecs (the PNG maps and figures of the io targets): OpenCV_LIBS
# names their targets. Through OpenCV's CMake package when libopencv-dev is installed (what
# ./run.sh test installs); otherwise straight from the component packages
# libopencv-{core,imgproc,imgcodecs}-dev, which is all ./run.sh experiments installs: only the
# meta package libopencv-dev carries the CMake package, and it pulls every other OpenCV module
# with it (VTK, GDAL, Qt: ~110 MB more to download; BENCHMARKS.md "Time to an answer").
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OpenCV_FOUND)
  find_path(SMOOTHSIM_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  set(OpenCV_LIBS "")
  foreach(component core imgproc imgcodecs)
    find_library(SMOOTHSIM_OPENCV_${component} opencv_${component})
    if(NOT SMOOTHSIM_OPENCV_INCLUDE_DIR OR NOT SMOOTHSIM_OPENCV_${component})
      message(FATAL_ERROR "OpenCV ${component} not found (header opencv2/core.hpp: "
                          "${SMOOTHSIM_OPENCV_INCLUDE_DIR}, library opencv_${component}: "
                          "${SMOOTHSIM_OPENCV_${component}}): install the Debian package "
                          "libopencv-${component}-dev or libopencv-dev")
    endif()
    # Imported: its include directory is a system one, as through OpenCV's own package.
    add_library(smoothsim_opencv_${component} SHARED IMPORTED)
    set_target_properties(smoothsim_opencv_${component} PROPERTIES
      IMPORTED_LOCATION ${SMOOTHSIM_OPENCV_${component}}
      INTERFACE_INCLUDE_DIRECTORIES ${SMOOTHSIM_OPENCV_INCLUDE_DIR})
    list(APPEND OpenCV_LIBS smoothsim_opencv_${component})
  endforeach()
  message(STATUS "OpenCV from its component packages (no CMake package): ${SMOOTHSIM_OPENCV_INCLUDE_DIR}")
endif()

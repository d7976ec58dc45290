# smoothsim::removal — Preston removal under a semi-rigid smoothing pad, path-error coupling,
# the exact (A) and sliced-FFT (B) engines, initial ripple surfaces.
smoothsim_module(NAME removal
  SOURCES tool.cpp process.cpp pad_kernel.cpp engine_common.cpp engine_exact.cpp engine_fft.cpp
          box_plan.cpp
          simulate.cpp initial_surface.cpp print_through.cpp bonded_layer.cpp
          measured_surface.cpp
  PUBLIC_DEPS smoothsim::metrology smoothsim::toolpath Eigen3::Eigen
  PRIVATE_DEPS smoothsim::common fmt::fmt
  PCH <Eigen/Core> <Eigen/Geometry> <fmt/format.h>)

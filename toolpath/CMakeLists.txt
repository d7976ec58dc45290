# smoothsim::toolpath — aspheres, raster smoothing paths, placement, execution through the robot,
# compensation with an identified model (pure core; sees only kinematics types, DESIGN.md §1).
smoothsim_module(NAME toolpath
  SOURCES asphere.cpp path_options.cpp smoothing_path.cpp imported_path.cpp raster.cpp spiral.cpp pseudo_random.cpp
          placement.cpp execution.cpp touch_off.cpp error_budget.cpp reachability.cpp
  PUBLIC_DEPS smoothsim::kinematics Eigen3::Eigen
  PRIVATE_DEPS smoothsim::common fmt::fmt
  PCH <Eigen/Core> <Eigen/Geometry> <fmt/format.h>)

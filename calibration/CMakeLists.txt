# smoothsim::calibration — simulated tracker data, the identification problem (one or several
# reflectors, frames, non-geometric terms), six identifiers, robust IRLS, the paper's comparison
# protocol, tracker-frame registration and calibration (pure core; file formats live in
# calibration/io).
smoothsim_module(NAME calibration
  SOURCES scenario.cpp problem.cpp metrics.cpp identifier.cpp gradient_identifiers.cpp
          search_identifiers.cpp protocol.cpp registration.cpp tracker_model.cpp
          tracker_solver.cpp tracker_calibration.cpp
  PUBLIC_DEPS smoothsim::common smoothsim::kinematics Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt
  PCH <Eigen/Dense> <Eigen/Geometry> <fmt/format.h>)
# calibration/io (CSV data sets, model files) is its own module, listed in the top-level order.

# smoothsim::kinematics — robot models, FK, analytic Jacobians, IK, the perturbed "true" robot.
smoothsim_module(NAME kinematics
  SOURCES robot_model.cpp parameters.cpp forward_kinematics.cpp jacobians.cpp inverse_kinematics.cpp perturbed_robot.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS smoothsim::common fmt::fmt
  PCH <Eigen/Core> <Eigen/Geometry> <fmt/format.h>)

# The tracker extension of the calibration core (frames, several reflectors, compliance, Huber
# IRLS; pure, sources in calibration/) — its own target until it is folded into
# smoothsim::calibration (calibration/tracker_problem.hpp explains the plan).
smoothsim_module(NAME calibration_tracker
  SOURCES ../registration.cpp ../tracker_model.cpp ../tracker_problem.cpp ../tracker_solver.cpp
          ../tracker_calibration.cpp
  PUBLIC_DEPS smoothsim::calibration smoothsim::kinematics Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)

# smoothsim::calibration_io — CSV data sets and identified-model files (JSON).
find_package(nlohmann_json 3 REQUIRED)
smoothsim_module(NAME calibration_io
  SOURCES dataset_csv.cpp model_file.cpp sha256.cpp
  PUBLIC_DEPS smoothsim::calibration_tracker nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)

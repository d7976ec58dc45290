# smoothsim::calibration_io — CSV data sets and identified-model files (JSON).
find_package(nlohmann_json 3 REQUIRED)
smoothsim_module(NAME calibration_io
  SOURCES dataset_csv.cpp model_file.cpp sha256.cpp
  PUBLIC_DEPS smoothsim::calibration nlohmann_json::nlohmann_json
  PRIVATE_DEPS smoothsim::common_io fmt::fmt
  PCH <Eigen/Dense> <Eigen/Geometry> <fmt/format.h> <nlohmann/json.hpp>
  COLD)

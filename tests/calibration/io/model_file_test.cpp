// Model files: calibrate → write → read → evaluate gives identical numbers; bad files are refused.
#include "calibration/io/dataset_csv.hpp"
#include "calibration/io/model_file.hpp"
#include "calibration/tracker_calibration.hpp"
#include "tracker_test_util.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cal = smoothsim::calibration;
namespace io = smoothsim::calibration::io;

TEST_CASE("model file round trip on real data gives bit-identical predictions", "[calibration_io]") {
  const io::DataFile f = io::readDataCsv(std::string(SMOOTHSIM_TEST_DATA_DIR) + "/irb120_faro_slice.csv");
  REQUIRE(f.measurements.size() == 360);
  cal::TrackerCalibrationOptions o;
  o.method = "ILM";
  o.terms = cal::TermSet::kGeometricComplianceGain;
  const cal::TrackerCalibrationResult r = cal::calibrateTracker(smoothsim::kinematics::irb120(), f.measurements, {}, o);
  io::ModelFile file;
  file.model = r.model;
  file.robot = "irb120";
  file.term_set = cal::toString(o.terms);
  file.provenance = {{"data", {{{"path", f.path}, {"sha256", f.sha256}}}}, {"method", o.method}};
  const std::string path = (std::filesystem::temp_directory_path() / "smoothsim_model_round_trip.json").string();
  io::writeModelFile(file, path);
  const io::ModelFile back = io::readModelFile(path);
  const std::vector<double> before = cal::predictionErrors(r.model, f.measurements);
  const std::vector<double> after = cal::predictionErrors(back.model, f.measurements);
  CHECK(before == after);  // exactly
  CHECK(back.model.has_compliance);
  CHECK(back.model.has_joint_gain);
  CHECK(back.term_set == "geometric+compliance+gain");
  CHECK(back.provenance["data"][0]["sha256"] == f.sha256);
  // Human-readable keys carry units.
  const nlohmann::json j = io::toJson(file);
  CHECK(j["frames"]["tracker_T_base"]["translation_mm"][0].get<double>() == Approx(r.model.identified.world_T_base.translation().x() * 1e3));
  CHECK(j["nominal"]["joints"][1]["a_mm"].get<double>() == Approx(270.0));
  CHECK(j["deviation"].contains("dtheta2_rad"));
  CHECK(j["terms"]["compliance"].contains("c3_wrist_rad_per_m"));
  std::remove(path.c_str());
}

TEST_CASE("bad model files are refused with the key and the path", "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(2, true, false);
  io::ModelFile file;
  file.model = truth;
  file.robot = "irb120";
  file.term_set = "geometric";
  nlohmann::json j = io::toJson(file);
  CHECK(io::modelFromJson(j, "m.json").model.flange_p_smr_m.size() == 2);
  nlohmann::json missing = j;
  missing["frames"].erase("flange_p_smr_m");
  CHECK_THROWS_WITH(io::modelFromJson(missing, "m.json"), "m.json: missing key 'frames.flange_p_smr_m'");
  nlohmann::json not_rotation = j;
  not_rotation["frames"]["tracker_T_base"]["rotation_matrix"][0][0] = 2.0;
  CHECK_THROWS_WITH(io::modelFromJson(not_rotation, "m.json"), Catch::Contains("is not a rotation"));
  CHECK_THROWS_WITH(io::modelFromJson(nlohmann::json{{"format", "x"}}, "m.json"), Catch::Contains("not a smoothsim model file"));
  CHECK_THROWS_AS(io::readModelFile("/nonexistent/model.json"), std::runtime_error);
  const std::string path = (std::filesystem::temp_directory_path() / "smoothsim_bad_model.json").string();
  std::ofstream(path) << "{ not json";
  CHECK_THROWS_WITH(io::readModelFile(path), Catch::Contains("not valid JSON"));
  std::remove(path.c_str());
}

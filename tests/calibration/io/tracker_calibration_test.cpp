// Tracker-frame calibration: registration, exact recovery of synthetic frames and errors,
// analytic Jacobian, Huber outlier handling, and real IRB120 data.
#include "calibration/metrics.hpp"
#include "calibration/registration.hpp"
#include "calibration/tracker_calibration.hpp"
#include "calibration/io/dataset_csv.hpp"
#include "tracker_test_util.hpp"

#include <catch2/catch.hpp>


namespace cal = smoothsim::calibration;
namespace km = smoothsim::kinematics;

namespace {

double rotationAngle(const km::Pose& a, const km::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace

TEST_CASE("Kabsch recovers a rigid transform exactly", "[calibration_io]") {
  smoothsim::common::Rng rng(3);
  Eigen::Matrix3Xd a(3, 20);
  for (int i = 0; i < 20; ++i) a.col(i) = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  km::Pose T = km::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).matrix();
  T.translation() = Eigen::Vector3d(3, -1, 2);
  const km::Pose R = cal::kabsch(a, T * a);
  CHECK(rotationAngle(R, T) < 1e-14);
  CHECK((R.translation() - T.translation()).norm() < 1e-14);
  CHECK(R.linear().determinant() == Approx(1.0));
  CHECK_THROWS_AS(cal::kabsch(a.leftCols(2), a.leftCols(2)), std::invalid_argument);
}

TEST_CASE("registration recovers tracker_T_base and three SMR offsets from noise-free data", "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(3, false, false);
  const cal::MeasurementSet data = cal::test::measure(truth, 60, 11);
  const cal::RegistrationSummary r = cal::registerFrames(truth.nominal, data);
  CHECK(r.converged);
  CHECK(r.rmse_m < 1e-10);
  CHECK((r.tracker_T_base.translation() - truth.identified.world_T_base.translation()).norm() < 1e-9);
  CHECK(rotationAngle(r.tracker_T_base, truth.identified.world_T_base) < 1e-9);
  for (int k = 0; k < 3; ++k) CHECK((r.flange_p_smr_m[static_cast<std::size_t>(k)] - truth.flange_p_smr_m[static_cast<std::size_t>(k)]).norm() < 1e-9);
}

TEST_CASE("frames-only calibration recovers the frames exactly (1 and 3 reflectors, gradient methods)", "[calibration_io]") {
  for (int reflectors : {1, 3}) {
  for (const char* method : {"LM", "ILM", "CILM"}) {
    const cal::TrackerModel truth = cal::test::trueModel(reflectors, false, false);
    const cal::MeasurementSet data = cal::test::measure(truth, 50, 12);
    cal::TrackerCalibrationOptions o;
    o.terms = cal::TermSet::kFrames;
    o.method = method;
    const cal::TrackerCalibrationResult r = cal::calibrateTracker(truth.nominal, data, {}, o);
    INFO("reflectors " << reflectors << " method " << method);
    const km::Pose& T = r.model.identified.world_T_base;
    CHECK((T.translation() - truth.identified.world_T_base.translation()).norm() < 1e-9);
    CHECK(rotationAngle(T, truth.identified.world_T_base) < 1e-9);
    for (int k = 0; k < reflectors; ++k) {
      CHECK((r.model.flange_p_smr_m[static_cast<std::size_t>(k)] - truth.flange_p_smr_m[static_cast<std::size_t>(k)]).norm() < 1e-9);
    }
    CHECK(cal::errorMetrics(r.train_errors_m).rmse_m < 1e-10);
  }
  }
}

TEST_CASE("noise-free frames + DH errors + compliance + gains: predictions and non-geometric terms recovered",
          "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(3, true, true);
  const cal::MeasurementSet train = cal::test::measure(truth, 80, 13);
  const cal::MeasurementSet test = cal::test::measure(truth, 30, 14);
  cal::TrackerCalibrationOptions o;
  o.method = "ILM";
  o.terms = cal::TermSet::kGeometricComplianceGain;
  const cal::TrackerCalibrationResult r = cal::calibrateTracker(truth.nominal, train, test, o);
  INFO(r.summary.BriefReport());
  CHECK(cal::errorMetrics(r.train_errors_m).rmse_m < 1e-9);
  CHECK(cal::errorMetrics(cal::predictionErrors(r.model, test)).rmse_m < 1e-9);
  // Compliance shapes are configuration-dependent: not absorbed by DH entries, so identified exactly.
  for (int k = 0; k < cal::kNumComplianceTerms; ++k) {
    CHECK(r.model.compliance_rad_per_m[static_cast<std::size_t>(k)] ==
          Approx(truth.compliance_rad_per_m[static_cast<std::size_t>(k)]).margin(1e-8));
  }
  for (int j = 0; j < 5; ++j) CHECK(r.model.joint_gain[j] == Approx(truth.joint_gain[j]).margin(1e-8));
  // The identifiability report names the merges the issue expects.
  auto status = [&](const std::string& name) {
    for (const auto& p : r.identifiability.parameters) if (p.name == name) return p.status;
    return cal::ParameterStatus::kFixedByMask;
  };
  CHECK(status("dd2_m") == cal::ParameterStatus::kHayati);
  CHECK(status("dbeta2_rad") == cal::ParameterStatus::kFree);
  CHECK(status("base_rz_rad") == cal::ParameterStatus::kMerged);  // ≡ Δθ1
  CHECK(status("base_tz_m") == cal::ParameterStatus::kMerged);    // ≡ Δd1
  CHECK(r.identifiability.observability_index_o1 > 0.0);
  CHECK(std::isfinite(r.identifiability.free_condition_number));
}

TEST_CASE("mm-level DH errors are fitted exactly from the registration: reflector centres free, last link merged",
          "[calibration_io]") {
  // The rigid registration on the nominal chain absorbs part of the DH errors into a wrong
  // reflector centre (here millimetres off). Were the centre's correction carried by the
  // first-order-equivalent rotations Δθ6/Δα6 (the greedy order before 2026-12-14), the fit could
  // not reach it; with the centres kept (exact, linear) it is fitted to the noise floor.
  cal::TrackerModel truth = cal::test::trueModel(1, false, false);
  km::ParamVector delta = km::ParamVector::Zero();
  smoothsim::common::Rng rng(21);
  for (int i = 0; i < 30; ++i) delta[i] = (km::isLengthParameter(i) ? 2e-3 : 3e-3) * rng.normal();
  const km::Pose base = truth.identified.world_T_base;
  truth.identified = km::perturbed(truth.nominal, delta);
  truth.identified.world_T_base = base;
  truth.identified.flange_T_tool.translation() = truth.flange_p_smr_m[0];
  const cal::MeasurementSet data = cal::test::measure(truth, 80, 22);
  cal::TrackerCalibrationOptions o;
  o.method = "LM";
  const cal::TrackerCalibrationResult r = cal::calibrateTracker(truth.nominal, data, {}, o);
  INFO(r.summary.BriefReport() << "; registration RMSE " << r.registration.rmse_m * 1e3 << " mm");
  CHECK(r.registration.rmse_m > 1e-3);  // the nominal is far off
  CHECK((r.registration.flange_p_smr_m[0] - truth.flange_p_smr_m[0]).norm() > 1e-3);
  CHECK(cal::errorMetrics(r.train_errors_m).rmse_m < 1e-9);
  auto status = [&](const std::string& name) {
    for (const auto& p : r.identifiability.parameters) if (p.name == name) return p.status;
    return cal::ParameterStatus::kFixedByMask;
  };
  for (const char* name : {"tool_tx_m", "tool_ty_m", "tool_tz_m"}) CHECK(status(name) == cal::ParameterStatus::kFree);
  for (const char* name : {"dalpha6_rad", "da6_m", "dd6_m", "dtheta6_rad"}) {
    INFO(name);
    CHECK(status(name) == cal::ParameterStatus::kMerged);
  }
  CHECK(r.free_parameters.size() == 27);  // 4R + 2P + 3 for a point target (Everett et al.)
}

TEST_CASE("all six identifiers run on the tracker problem (3 reflectors, compliance, Huber)", "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(3, true, false);
  cal::TrackerModel compliant = truth;
  compliant.has_compliance = true;
  compliant.compliance_rad_per_m = {2e-3, 4e-3, 6e-3};
  const cal::MeasurementSet train = cal::test::measure(compliant, 25, 23, 0.01e-3);
  cal::TrackerCalibrationOptions o;
  o.terms = cal::TermSet::kGeometricCompliance;
  o.huber_threshold_m = 0.05e-3;
  o.max_iterations = 80;  // keeps the metaheuristics (×IRLS rounds) short; GA share scaled
  for (const std::string& method : cal::methodNames()) {
    o.method = method;
    const cal::TrackerCalibrationResult r = cal::calibrateTracker(truth.nominal, train, {}, o);
    INFO(r.summary.BriefReport());
    CHECK(r.summary.method == method);
    CHECK(r.free_parameters.size() == 36);  // 27 + 6 for SMRs 2, 3 + 3 compliance terms
    const double rmse = cal::errorMetrics(r.train_errors_m).rmse_m;
    CHECK(std::isfinite(rmse));
    CHECK(rmse < r.registration.rmse_m);  // every method improves on the registered nominal
    if (method == "LM" || method == "ILM" || method == "CILM") CHECK(rmse < 0.02e-3);  // the noise
  }
}

TEST_CASE("IdentificationProblem Jacobian (3 reflectors, compliance, gains, weights) matches central differences", "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(3, true, true);
  const cal::MeasurementSet data = cal::test::measure(truth, 15, 15);
  cal::TrackerModel start = truth;
  start.identified = truth.nominal;
  start.identified.world_T_base = truth.identified.world_T_base;
  start.has_compliance = start.has_joint_gain = false;
  start.joint_gain.setZero();
  start.compliance_rad_per_m = {};
  cal::ParameterMask mask;
  mask.base = mask.tool = true;
  cal::IdentificationProblem p(start, data, {}, mask, {.compliance = true, .joint_gain = true});
  p.setWeights(std::vector<double>(data.size(), 0.7));
  smoothsim::common::Rng rng(5);
  Eigen::VectorXd x(p.numParameters());
  // Base rotation entries: the analytic column is first order at x ≠ 0 (problem.hpp), so keep
  // them at zero; every other entry is exact anywhere.
  for (int k = 0; k < p.numParameters(); ++k) {
    x[k] = p.parameterName(k).rfind("base_r", 0) == 0 ? 0.0 : 0.3 * p.columnScales()[k] * 1e-3 * rng.normal();
  }
  Eigen::MatrixXd J;
  p.jacobian(x, &J);
  for (int k = 0; k < p.numParameters(); ++k) {
    const double h = 1e-4 * p.columnScales()[k] * 1e-3;
    Eigen::VectorXd xp = x, xm = x, rp, rm;
    xp[k] += h;
    xm[k] -= h;
    p.residuals(xp, &rp);
    p.residuals(xm, &rm);
    const Eigen::VectorXd fd = (rp - rm) / (2 * h);
    INFO(p.parameterName(k));
    CHECK((fd - J.col(k)).norm() <= 1e-6 * std::max(1.0, J.col(k).norm()));
  }
}

TEST_CASE("Huber IRLS reports gross outliers and resists them", "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(1, true, false);
  cal::MeasurementSet train = cal::test::measure(truth, 120, 16, 0.01e-3);
  const cal::MeasurementSet test = cal::test::measure(truth, 40, 17);
  const std::vector<int> bad = {5, 40, 77, 100};
  for (int i : bad) train[static_cast<std::size_t>(i)].tracker_p_smr_m += Eigen::Vector3d(2e-3, -1e-3, 1.5e-3);
  cal::TrackerCalibrationOptions o;
  o.method = "ILM";
  const double plain = cal::errorMetrics(cal::predictionErrors(cal::calibrateTracker(truth.nominal, train, {}, o).model, test)).rmse_m;
  o.huber_threshold_m = 0.05e-3;
  const cal::TrackerCalibrationResult r = cal::calibrateTracker(truth.nominal, train, {}, o);
  const double robust = cal::errorMetrics(cal::predictionErrors(r.model, test)).rmse_m;
  CHECK(robust < 0.3 * plain);
  REQUIRE(r.outliers.size() >= bad.size());
  std::vector<int> top;
  for (std::size_t k = 0; k < bad.size(); ++k) top.push_back(r.outliers[k].index);
  std::sort(top.begin(), top.end());
  CHECK(top == bad);
  CHECK(r.outliers[0].weight < 0.05);
}

TEST_CASE("cross-validation folds keep the reflectors of one pose together", "[calibration_io]") {
  const cal::TrackerModel truth = cal::test::trueModel(3, false, false);
  const cal::MeasurementSet data = cal::test::measure(truth, 20, 18);
  const std::vector<int> fold = cal::poseFolds(data, 4, 9);
  for (std::size_t i = 0; i < data.size(); i += 3) {
    CHECK(fold[i] == fold[i + 1]);
    CHECK(fold[i] == fold[i + 2]);
  }
  std::vector<int> count(4, 0);
  for (int f : fold) ++count[static_cast<std::size_t>(f)];
  CHECK(count == std::vector<int>{15, 15, 15, 15});
  CHECK(cal::poseFolds(data, 4, 9) == fold);  // seeded
  CHECK_THROWS_AS(cal::poseFolds(data, 1, 9), std::invalid_argument);
  CHECK_THROWS_AS(cal::poseFolds(data, 21, 9), std::invalid_argument);
}

TEST_CASE("real IRB120 data: geometric calibration beats frames-only by >= 30 % on a held-out fold",
          "[calibration_io][real]") {
  // The train set data/irb120_faro/train_smr1.csv (700 poses, SMR 1). Fold 0 of 5 (fold seed 1),
  // CILM, measured 2026-12-14: frames 0.835 mm, geometric 0.522 mm (−37.5 %), + compliance
  // 0.448 mm; the other folds −34 … −43 %; before the reflector centres led the identifiability
  // order (Δθ6/Δα6 carried their corrections) fold 0 was 0.565 mm (−32 %) — the 0.55 mm bound
  // below catches that defect.
  const cal::MeasurementSet data =
      cal::io::readDataCsv(std::string(SMOOTHSIM_DATA_DIR) + "/irb120_faro/train_smr1.csv").measurements;
  const std::vector<int> fold = cal::poseFolds(data, 5, 1);
  cal::MeasurementSet train, test;
  for (std::size_t i = 0; i < data.size(); ++i) (fold[i] == 0 ? test : train).push_back(data[i]);
  cal::TrackerCalibrationOptions o;
  o.method = "CILM";
  auto heldOut = [&](cal::TermSet terms) {
    o.terms = terms;
    return cal::errorMetrics(cal::predictionErrors(cal::calibrateTracker(km::irb120(), train, {}, o).model, test)).rmse_m;
  };
  const double frames = heldOut(cal::TermSet::kFrames);
  const double geometric = heldOut(cal::TermSet::kGeometric);
  const double compliance = heldOut(cal::TermSet::kGeometricCompliance);
  INFO("frames " << frames * 1e3 << " mm, geometric " << geometric * 1e3
                      << " mm, + compliance " << compliance * 1e3 << " mm");
  CHECK(frames > 0.5e-3);  // the nominal DH is really off by ~0.9 mm
  CHECK(geometric <= 0.7 * frames);
  CHECK(geometric <= 0.55e-3);
  CHECK(compliance < geometric);
}

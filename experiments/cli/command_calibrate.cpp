// `smoothsim calibrate`: identify a robot from laser-tracker data (DESIGN.md §6, issue 5).
// Thin: read CSV data sets (calibration/io) → calibration::calibrateTracker / crossValidateTracker
// → print (text or --json) and write the identified model file (calibration/io/model_file.hpp).

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibration/io/dataset_csv.hpp"
#include "calibration/io/model_file.hpp"
#include "calibration/metrics.hpp"
#include "calibration/tracker_calibration.hpp"
#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/lib/utc_now.hpp"
#include "kinematics/robot_model.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

namespace cal = smoothsim::calibration;
using nlohmann::json;

struct CalibrateArgs {
  std::string robot = "irb120";
  std::vector<std::string> data;
  std::string method = "cilm";
  std::string terms = "geometric";
  double huber_mm = 0.0;
  std::string out;
  bool json_output = false;
  bool force = false;
  int cv = 0;
  std::uint64_t seed = 1;
  int max_iterations = 0;
};

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

json identifiabilityJson(const cal::IdentifiabilityReport& id) {
  json params = json::array();
  for (const cal::ParameterReport& p : id.parameters) {
    params.push_back({{"name", p.name}, {"status", cal::toString(p.status)}, {"reason", p.reason}});
  }
  return {{"num_candidates", id.num_candidates},
          {"rank", id.rank},
          {"candidate_condition_number", std::isfinite(id.candidate_condition_number)
                                             ? json(id.candidate_condition_number) : json(nullptr)},
          {"free_condition_number", id.free_condition_number},
          {"observability_index_o1", id.observability_index_o1},
          {"num_measurements", id.num_measurements},
          {"parameters", params}};
}

void printIdentifiability(const cal::IdentifiabilityReport& id, std::size_t free) {
  fmt::print("identifiability (column-scaled Jacobian at the registered nominal, {} measurements):\n", id.num_measurements);
  fmt::print("  candidates {}, rank {}, condition {:.3g} → free {}, condition {:.3g}, "
             "observability O1 = {:.4g} (Borm & Menq)\n",
             id.num_candidates, id.rank, id.candidate_condition_number, free,
             id.free_condition_number, id.observability_index_o1);
  for (const cal::ParameterReport& p : id.parameters) {
    if (p.status == cal::ParameterStatus::kFree) continue;
    fmt::print("  {:<20} {:<9} {}\n", p.name, cal::toString(p.status), p.reason);
  }
}

void run(const CalibrateArgs& a) {
  if (!a.out.empty()) checkOutputFile(a.out, a.force);
  const kinematics::RobotModel nominal = kinematics::robotByName(a.robot);
  const std::vector<cal::io::DataFile> files = cal::io::readDataCsvs(a.data);
  const cal::MeasurementSet all = cal::io::concatenate(files);
  // Measurement index → "file:line" for the outlier report.
  std::vector<std::string> origin;
  for (const auto& f : files) {
    for (int line : f.line_numbers) origin.push_back(fmt::format("{}:{}", f.path, line));
  }

  cal::TrackerCalibrationOptions o;
  o.method = upper(a.method);
  o.terms = cal::termSetByName(a.terms);
  if (!(a.huber_mm >= 0.0 && std::isfinite(a.huber_mm))) {
    throw std::invalid_argument(fmt::format("--huber-mm {} must be >= 0 (0 = least squares)", a.huber_mm));
  }
  o.huber_threshold_m = a.huber_mm * 1e-3;
  o.seed = a.seed;
  o.max_iterations = a.max_iterations;
  o.registration.source = fmt::format("{}", fmt::join(a.data, ", "));  // named in its errors

  json out = {{"robot", a.robot}, {"method", o.method}, {"terms", cal::toString(o.terms)},
              {"huber_mm", a.huber_mm}, {"seed", a.seed}, {"measurements", all.size()}};
  if (a.cv != 0) {
    const cal::CrossValidation cv = cal::crossValidateTracker(nominal, all, o, a.cv, a.seed);
    json folds = json::array();
    for (int f = 0; f < cv.folds; ++f) {
      folds.push_back({{"test_rmse_mm", cv.fold_test_rmse_m[static_cast<std::size_t>(f)] * 1e3},
                       {"time_s", cv.fold_time_s[static_cast<std::size_t>(f)]}});
    }
    out["cv"] = {{"folds", cv.folds}, {"rmse_mm", cv.rmse_m * 1e3}, {"mean_mm", cv.mean_m * 1e3},
                 {"max_mm", cv.max_m * 1e3}, {"mean_fold_rmse_mm", cv.mean_fold_rmse_m * 1e3},
                 {"std_fold_rmse_mm", cv.std_fold_rmse_m * 1e3}, {"per_fold", folds}};
    if (!a.json_output) {
      fmt::print("{}-fold cross-validation ({} {}, {} measurements, folds over poses, seed {}):\n", cv.folds,
                 o.method, cal::toString(o.terms), all.size(), a.seed);
      for (int f = 0; f < cv.folds; ++f) {
        fmt::print("  fold {}: test RMSE {:.4f} mm ({:.2f} s)\n", f + 1,
                   cv.fold_test_rmse_m[static_cast<std::size_t>(f)] * 1e3, cv.fold_time_s[static_cast<std::size_t>(f)]);
      }
      fmt::print("  pooled held-out RMSE {:.4f} mm, mean {:.4f} mm, max {:.4f} mm; fold RMSE {:.4f} ± {:.4f} mm\n",
                 cv.rmse_m * 1e3, cv.mean_m * 1e3, cv.max_m * 1e3, cv.mean_fold_rmse_m * 1e3, cv.std_fold_rmse_m * 1e3);
    }
    if (a.out.empty()) {
      if (a.json_output) printJson(out);
      return;
    }
  }

  const cal::TrackerCalibrationResult r = cal::calibrateTracker(nominal, all, {}, o);
  const cal::ErrorMetrics train = cal::errorMetrics(r.train_errors_m);
  json outliers = json::array();
  for (const cal::Outlier& ol : r.outliers) {
    outliers.push_back({{"measurement", ol.index}, {"source", origin[static_cast<std::size_t>(ol.index)]},
                        {"error_mm", ol.error_m * 1e3}, {"weight", ol.weight}});
  }
  const kinematics::Pose& T = r.model.identified.world_T_base;
  json fit = {{"termination", cal::toString(r.summary.termination)},
              {"message", r.summary.message},
              {"iterations", r.summary.iterations},
              {"irls_iterations", r.irls_iterations},
              {"time_s", r.time_s},
              {"registration_rmse_mm", r.registration.rmse_m * 1e3},
              {"registration_iterations", r.registration.iterations},
              {"train_rmse_mm", train.rmse_m * 1e3},
              {"train_mean_mm", train.mean_m * 1e3},
              {"train_max_mm", train.max_m * 1e3},
              {"free_parameters", r.free_parameters},
              {"identifiability", identifiabilityJson(r.identifiability)},
              {"outliers", outliers}};
  if (out.contains("cv")) fit["cv"] = out["cv"];
  out["fit"] = fit;

  if (!a.out.empty()) {
    cal::io::ModelFile file;
    file.model = r.model;
    file.robot = a.robot;
    file.term_set = cal::toString(o.terms);
    file.fit = fit;
    json data = json::array();
    for (const auto& f : files) data.push_back({{"path", f.path}, {"sha256", f.sha256}, {"measurements", f.measurements.size()}});
    file.provenance = {{"data", data},
                       {"method", o.method},
                       {"options", {{"terms", file.term_set}, {"huber_mm", a.huber_mm}, {"seed", a.seed},
                                    {"max_iterations", a.max_iterations}, {"cv_folds", a.cv}}},
                       {"date_utc", utcNow()},
                       {"git_revision", smoothsim::kGitRevision},
                       {"smoothsim_version", smoothsim::kVersion}};
    cal::io::writeModelFile(file, a.out);
    out["model_file"] = a.out;
  }
  if (a.json_output) {
    printJson(out);
    return;
  }
  fmt::print("data: {} measurement(s) from {} file(s), {} reflector(s)\n", all.size(), files.size(),
             r.model.flange_p_smr_m.size());
  fmt::print("registration (Kabsch + reflector offsets on the nominal): RMSE {:.4f} mm in {} rounds\n",
             r.registration.rmse_m * 1e3, r.registration.iterations);
  printIdentifiability(r.identifiability, r.free_parameters.size());
  fmt::print("{} ({} free): {} after {} iterations ({}), {:.2f} s\n", o.method,
             r.free_parameters.size(), cal::toString(r.summary.termination), r.summary.iterations,
             r.summary.message, r.time_s);
  fmt::print("train RMSE {:.4f} mm, mean {:.4f} mm, max {:.4f} mm\n", train.rmse_m * 1e3, train.mean_m * 1e3,
             train.max_m * 1e3);
  const Eigen::Vector3d euler = T.linear().eulerAngles(0, 1, 2) * 180.0 / M_PI;
  fmt::print("tracker_T_base: t = ({:.3f}, {:.3f}, {:.3f}) mm, xyz Euler ({:.4f}, {:.4f}, {:.4f}) deg\n",
             T.translation().x() * 1e3, T.translation().y() * 1e3, T.translation().z() * 1e3, euler.x(),
             euler.y(), euler.z());
  for (std::size_t k = 0; k < r.model.flange_p_smr_m.size(); ++k) {
    const Eigen::Vector3d& s = r.model.flange_p_smr_m[k];
    fmt::print("flange_p_smr{}: ({:.3f}, {:.3f}, {:.3f}) mm\n", k + 1, s.x() * 1e3, s.y() * 1e3, s.z() * 1e3);
  }
  if (r.model.has_compliance) {
    for (int k = 0; k < cal::kNumComplianceTerms; ++k) {
      fmt::print("{}: {:.6g}\n", cal::complianceTermName(k), r.model.compliance_rad_per_m[static_cast<std::size_t>(k)]);
    }
  }
  if (r.model.has_joint_gain) {
    for (int k = 0; k < cal::kNumGainTerms; ++k) fmt::print("{}: {:.6g}\n", cal::gainTermName(k), r.model.joint_gain[k]);
  }
  if (a.huber_mm > 0.0) {
    fmt::print("Huber k = {} mm: {} IRLS rounds, {} down-weighted measurement(s){}\n", a.huber_mm, r.irls_iterations,
               r.outliers.size(), r.outliers.empty() ? "" : " (largest first):");
    for (std::size_t k = 0; k < std::min<std::size_t>(r.outliers.size(), 20); ++k) {
      const cal::Outlier& ol = r.outliers[k];
      fmt::print("  {}  error {:.4f} mm  weight {:.3f}\n", origin[static_cast<std::size_t>(ol.index)], ol.error_m * 1e3, ol.weight);
    }
  }
  if (!a.out.empty()) fmt::print("model written to {}\n", a.out);
}

}  // namespace

void addCalibrateCommand(CLI::App& app) {
  const auto [cmd, args] = addCommand<CalibrateArgs>(
      app, "calibrate",
      "Identify a robot from laser-tracker data (CSV: q1_deg..q6_deg,x_mm,y_mm,z_mm[,smr], tracker "
      "frame). Registers tracker_T_base and the reflector centres (Kabsch + linear offset solve), "
      "prints the identifiability analysis (rank, condition, observability O1, fixed/merged "
      "parameters and why), identifies frames + robot errors jointly, writes a model file (JSON).",
      run);
  addRobotOption(cmd, args->robot, "Nominal robot preset");
  addRequiredOption(cmd, "--data", args->data,
                    "Data set CSV; repeat for several reflectors (reflector = order of --data unless "
                    "the file has an smr column)");
  addDefaultedOption(cmd, "--method", args->method,
                     "Identifier: cilm, ilm, lm, ipso, ga-msaa, ekf-qibas (every one runs on every "
                     "data set and term set)");
  addDefaultedOption(cmd, "--terms", args->terms,
                     "Model terms: frames (base + reflectors on the nominal DH), geometric (+ DH "
                     "errors, Hayati beta on joint 2), geometric+compliance (+ gravity compliance of "
                     "J2/J3), geometric+compliance+gain (+ joint transmission-ratio errors)");
  addDefaultedOption(cmd, "--huber-mm", args->huber_mm,
                     "Huber threshold [mm] for a robust fit (IRLS); 0 = least squares");
  addOutOption(cmd, args->out, "Write the identified model to this JSON file (must be new, or --force)");
  addForceFlag(cmd, args->force);
  addJsonFlag(cmd, args->json_output);
  cmd->add_option("--cv", args->cv, "K-fold cross-validation over poses (K >= 2): prints held-out RMSE");
  addSeedOption(cmd, args->seed, "Seed of the fold shuffle and the stochastic identifiers");
  addDefaultedOption(cmd, "--max-iterations", args->max_iterations,
                     "Identifier iterations (0 = method default; GA-MSAA keeps its GA share, "
                     "EKF-QIBAS needs >= 2)");
}

}  // namespace smoothsim::cli

#include "calibration/problem.hpp"

#include "kinematics/forward_kinematics.hpp"
#include "kinematics/jacobians.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::calibration {
namespace km = kinematics;

namespace {

// Greedy selection order (problem.hpp): offsets and twists first, then lengths, then frames.
std::vector<int> priorityOrder() {
  std::vector<int> order;
  for (int group : {km::param::kTheta, km::param::kAlpha, km::param::kA, km::param::kD,
                    km::param::kBeta}) {
    for (int i = 0; i < km::kNumJoints; ++i) order.push_back(group + i);
  }
  for (int i = km::param::kToolTranslation; i < km::kNumParams; ++i) order.push_back(i);
  for (int i = km::param::kBaseTranslation; i < km::param::kToolTranslation; ++i) {
    order.push_back(i);
  }
  return order;
}

bool inGroupMask(const km::RobotModel& model, const ParameterMask& mask, int i) {
  if (i < km::param::kA) return mask.alpha;
  if (i < km::param::kD) return mask.a;
  if (i < km::param::kTheta) return mask.d;  // Hayati joints are handled by the caller
  if (i < km::param::kBeta) return mask.theta;
  if (i < km::param::kBaseTranslation) {
    return mask.beta && model.joints[static_cast<std::size_t>(i - km::param::kBeta)].hayati;
  }
  if (i < km::param::kToolTranslation) return mask.base;
  return mask.tool;
}

bool isHayatiD(const km::RobotModel& model, int i) {
  return i >= km::param::kD && i < km::param::kTheta &&
         model.joints[static_cast<std::size_t>(i - km::param::kD)].hayati;
}

// Stacked position Jacobian ∂p/∂δ (3n × 39) at `model` over `samples`.
Eigen::MatrixXd stackedLayoutJacobian(const km::RobotModel& model, const MeasurementSet& samples) {
  Eigen::MatrixXd J(3 * static_cast<Eigen::Index>(samples.size()), km::kNumParams);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    J.middleRows<3>(3 * static_cast<Eigen::Index>(i)) =
        km::positionParameterJacobian(model, samples[i].q_rad);
  }
  return J;
}

double conditionNumber(const Eigen::VectorXd& sv) {
  if (sv.size() == 0) return 1.0;
  const double smallest = sv.minCoeff();
  return smallest > 0.0 ? sv.maxCoeff() / smallest : std::numeric_limits<double>::infinity();
}

std::string pretty(int i) {
  // "dtheta5_rad" -> "Δθ5" for reasons written in words.
  static constexpr const char* kGroups[] = {"Δα", "Δa", "Δd", "Δθ", "Δβ"};
  if (i < km::param::kBaseTranslation) {
    return fmt::format("{}{}", kGroups[i / km::kNumJoints], i % km::kNumJoints + 1);
  }
  return km::parameterName(i);
}

}  // namespace

const char* toString(ParameterStatus status) {
  switch (status) {
    case ParameterStatus::kFree: return "free";
    case ParameterStatus::kFixedByMask: return "fixed";
    case ParameterStatus::kHayati: return "hayati";
    case ParameterStatus::kInvisible: return "invisible";
    case ParameterStatus::kMerged: return "merged";
  }
  return "?";
}

bool ProblemOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(length_bound_m > 0.0 && std::isfinite(length_bound_m))) {
    return fail(fmt::format("ProblemOptions.length_bound_m = {} must be > 0", length_bound_m));
  }
  if (!(angle_bound_rad > 0.0 && std::isfinite(angle_bound_rad))) {
    return fail(fmt::format("ProblemOptions.angle_bound_rad = {} must be > 0", angle_bound_rad));
  }
  if (!(independence_tolerance > 0.0 && independence_tolerance < 1.0)) {
    return fail(fmt::format("ProblemOptions.independence_tolerance = {} must be in (0, 1)",
                            independence_tolerance));
  }
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0)) {
    return fail(fmt::format("ProblemOptions.rank_tolerance = {} must be in (0, 1)",
                            rank_tolerance));
  }
  return true;
}

IdentifiabilityReport identifiability(const km::RobotModel& model, const MeasurementSet& samples,
                                      const ParameterMask& mask, const ProblemOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("identifiability: " + why);
  if (samples.empty()) throw std::invalid_argument("identifiability: no samples");
  for (int i : mask.fixed) {
    if (i < 0 || i >= km::kNumParams) {
      throw std::invalid_argument(fmt::format(
          "ParameterMask.fixed: index {} outside the layout [0, {})", i, km::kNumParams));
    }
  }
  const Eigen::MatrixXd J = stackedLayoutJacobian(model, samples);
  const double rows = static_cast<double>(J.rows());
  Eigen::VectorXd norms(km::kNumParams);
  for (int i = 0; i < km::kNumParams; ++i) norms[i] = J.col(i).norm() / std::sqrt(rows);

  IdentifiabilityReport report;
  report.rank_tolerance = options.rank_tolerance;
  std::vector<ParameterReport> entries(km::kNumParams);
  std::vector<int> candidates;
  for (int i = 0; i < km::kNumParams; ++i) {
    entries[i].index = i;
    entries[i].name = km::parameterName(i);
    entries[i].column_norm = norms[i];
    const bool fixed = std::find(mask.fixed.begin(), mask.fixed.end(), i) != mask.fixed.end();
    const bool hayati_d = mask.d && isHayatiD(model, i);
    if (hayati_d && !fixed) {
      entries[i].status = ParameterStatus::kHayati;
      candidates.push_back(i);
    } else if (inGroupMask(model, mask, i) && !isHayatiD(model, i) && !fixed) {
      entries[i].status = ParameterStatus::kFree;
      candidates.push_back(i);
    } else {
      entries[i].status = ParameterStatus::kFixedByMask;
    }
  }
  report.num_candidates = static_cast<int>(candidates.size());

  // Column-scaled candidate Jacobian (zero columns stay zero) and its singular values.
  const double max_norm = norms.maxCoeff();
  auto scaled = [&](int i) -> Eigen::VectorXd {
    const double n = norms[i] * std::sqrt(rows);
    return n > 1e-14 * max_norm * std::sqrt(rows) ? Eigen::VectorXd(J.col(i) / n)
                                                  : Eigen::VectorXd::Zero(J.rows());
  };
  Eigen::MatrixXd Jc(J.rows(), static_cast<Eigen::Index>(candidates.size()));
  for (std::size_t k = 0; k < candidates.size(); ++k) Jc.col(static_cast<Eigen::Index>(k)) = scaled(candidates[k]);
  report.candidate_singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(Jc).singularValues();
  const auto& sv = report.candidate_singular_values;
  report.rank = sv.size() == 0 ? 0
                               : static_cast<int>((sv.array() > options.rank_tolerance * sv[0]).count());
  report.candidate_condition_number = conditionNumber(sv);

  // Greedy rank-revealing selection: keep a candidate if its unit column keeps a residual above
  // the tolerance after projection on the columns kept so far (modified Gram–Schmidt basis).
  std::vector<int> kept;
  std::vector<Eigen::VectorXd> basis;
  for (int i : priorityOrder()) {
    ParameterReport& e = entries[static_cast<std::size_t>(i)];
    if (e.status != ParameterStatus::kFree) continue;
    if (!mask.reduce_to_identifiable) {
      kept.push_back(i);
      continue;
    }
    Eigen::VectorXd v = scaled(i);
    if (v.squaredNorm() == 0.0) {
      e.status = ParameterStatus::kInvisible;
      e.reason = fmt::format("{} does not move the reflector (column RMS {:.2e})", pretty(i),
                             e.column_norm);
      continue;
    }
    for (const auto& b : basis) v -= b.dot(v) * b;
    const double residual = v.norm();
    if (residual < options.independence_tolerance) {
      e.status = ParameterStatus::kMerged;
      continue;
    }
    basis.push_back(v / residual);
    kept.push_back(i);
  }
  std::sort(kept.begin(), kept.end());

  // Absorption weights of every dropped candidate on the kept ones (least squares, unscaled), and
  // the reasons in words.
  Eigen::MatrixXd Jk(J.rows(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) Jk.col(static_cast<Eigen::Index>(k)) = J.col(kept[k]);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jk);
  report.combinations = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(kept.size()), km::kNumParams);
  for (std::size_t k = 0; k < kept.size(); ++k) report.combinations(static_cast<Eigen::Index>(k), kept[k]) = 1.0;
  for (int i : candidates) {
    ParameterReport& e = entries[static_cast<std::size_t>(i)];
    if (e.status == ParameterStatus::kFree) continue;
    if (kept.empty() || e.column_norm == 0.0) continue;
    const Eigen::VectorXd w = qr.solve(Eigen::VectorXd(J.col(i)));
    report.combinations.col(i) = w;
    if (e.status == ParameterStatus::kInvisible) continue;
    std::string terms;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const double wk = w[static_cast<Eigen::Index>(k)];
      const double relative = std::abs(wk) * norms[kept[k]] / e.column_norm;
      if (relative > 1e-3) terms += fmt::format(" {:+.4g}·{}", wk, pretty(kept[k]));
    }
    const std::string prefix = e.status == ParameterStatus::kHayati
                                   ? fmt::format("Hayati joint: β replaces d, and {} acts as", pretty(i))
                                   : fmt::format("{} acts as", pretty(i));
    e.reason = fmt::format("{}{} (column dependent to {:.1e}); merged into those", prefix, terms,
                           (Jk * w - J.col(i)).norm() / (e.column_norm * std::sqrt(rows)));
  }

  Eigen::MatrixXd Jf(J.rows(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) Jf.col(static_cast<Eigen::Index>(k)) = scaled(kept[k]);
  report.free_singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(Jf).singularValues();
  report.free_condition_number = conditionNumber(report.free_singular_values);
  for (int i : candidates) report.parameters.push_back(entries[static_cast<std::size_t>(i)]);
  return report;
}

CalibrationProblem::CalibrationProblem(km::RobotModel nominal, MeasurementSet train,
                                       MeasurementSet test, const ParameterMask& mask,
                                       const ProblemOptions& options)
    : nominal_(std::move(nominal)), train_(std::move(train)), test_(std::move(test)) {
  if (train_.empty()) throw std::invalid_argument("CalibrationProblem: the training set is empty");
  for (const MeasurementSet* set : {&train_, &test_}) {
    for (const Measurement& m : *set) {
      if (m.reflector != 0) {
        throw std::invalid_argument(fmt::format(
            "CalibrationProblem: measurement with reflector {}: only reflector 0 (the model's "
            "flange_T_tool) is supported so far",
            m.reflector));
      }
      if (!m.q_rad.allFinite() || !m.tracker_p_smr_m.allFinite()) {
        throw std::invalid_argument("CalibrationProblem: a measurement is not finite");
      }
    }
  }
  reflectors_.push_back(nominal_.flange_T_tool.translation());
  report_ = calibration::identifiability(nominal_, train_, mask, options);
  for (const ParameterReport& e : report_.parameters) {
    if (e.status == ParameterStatus::kFree) free_.push_back(e.index);
  }
  std::sort(free_.begin(), free_.end());
  const int n = numParameters();
  scales_.resize(n);
  lower_.resize(n);
  upper_.resize(n);
  for (int k = 0; k < n; ++k) {
    const int i = free_[static_cast<std::size_t>(k)];
    const auto it = std::find_if(report_.parameters.begin(), report_.parameters.end(),
                                 [&](const ParameterReport& e) { return e.index == i; });
    scales_[k] = 1.0 / it->column_norm;
    const double bound = km::isLengthParameter(i) ? options.length_bound_m : options.angle_bound_rad;
    lower_[k] = -bound;
    upper_[k] = bound;
  }
}

std::string CalibrationProblem::parameterName(int k) const {
  return km::parameterName(free_.at(static_cast<std::size_t>(k)));
}

bool CalibrationProblem::isLength(int k) const {
  return km::isLengthParameter(free_.at(static_cast<std::size_t>(k)));
}

km::ParamVector CalibrationProblem::layoutErrors(const Eigen::VectorXd& x) const {
  if (x.size() != numParameters()) {
    throw std::invalid_argument(fmt::format("CalibrationProblem: x has {} entries, expected {}",
                                            x.size(), numParameters()));
  }
  km::ParamVector full = km::ParamVector::Zero();
  for (int k = 0; k < numParameters(); ++k) full[free_[static_cast<std::size_t>(k)]] = x[k];
  return full;
}

km::RobotModel CalibrationProblem::identifiedModel(const Eigen::VectorXd& x) const {
  return km::perturbed(nominal_, -layoutErrors(x));  // G* = G − x (paper eq. 13)
}

km::RobotModel CalibrationProblem::applyJointErrors(const km::RobotModel& model,
                                                    const Eigen::VectorXd& x) const {
  km::ParamVector joint_part = layoutErrors(x);
  joint_part.tail<km::kNumParams - km::param::kBaseTranslation>().setZero();
  return km::perturbed(model, -joint_part);
}

Eigen::VectorXd CalibrationProblem::combinationsOf(const km::ParamVector& x_full) const {
  return report_.combinations * x_full;
}

void CalibrationProblem::residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r) const {
  const km::RobotModel model = identifiedModel(x);
  r->resize(numResiduals());
  for (std::size_t i = 0; i < train_.size(); ++i) {
    r->segment<3>(3 * static_cast<Eigen::Index>(i)) =
        km::toolPosition(model, train_[i].q_rad) - train_[i].tracker_p_smr_m;
  }
}

void CalibrationProblem::jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) const {
  const km::RobotModel model = identifiedModel(x);
  J->resize(numResiduals(), numParameters());
  for (std::size_t i = 0; i < train_.size(); ++i) {
    const km::PositionParamJacobian Jp = km::positionParameterJacobian(model, train_[i].q_rad);
    for (int k = 0; k < numParameters(); ++k) {
      // ∂r/∂x = −∂p/∂δ since the model is G − x.
      J->block<3, 1>(3 * static_cast<Eigen::Index>(i), k) = -Jp.col(free_[static_cast<std::size_t>(k)]);
    }
  }
}

void CalibrationProblem::residualBlock(const Eigen::VectorXd& x, int i, Eigen::Vector3d* r,
                                       Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const {
  const km::RobotModel model = identifiedModel(x);
  const Measurement& m = train_.at(static_cast<std::size_t>(i));
  *r = km::toolPosition(model, m.q_rad) - m.tracker_p_smr_m;
  const km::PositionParamJacobian Jp = km::positionParameterJacobian(model, m.q_rad);
  J->resize(3, numParameters());
  for (int k = 0; k < numParameters(); ++k) J->col(k) = -Jp.col(free_[static_cast<std::size_t>(k)]);
}

void CalibrationProblem::pointErrors(const Eigen::VectorXd& x, const MeasurementSet& set,
                                     std::vector<double>* errors) const {
  const km::RobotModel model = identifiedModel(x);
  errors->resize(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    (*errors)[i] = (km::toolPosition(model, set[i].q_rad) - set[i].tracker_p_smr_m).norm();
  }
}

double CalibrationProblem::cost(const Eigen::VectorXd& x) const {
  return errorMetrics(trainErrors(x)).rmse_m;
}

std::vector<double> CalibrationProblem::trainErrors(const Eigen::VectorXd& x) const {
  std::vector<double> e;
  pointErrors(x, train_, &e);
  return e;
}

std::vector<double> CalibrationProblem::testErrors(const Eigen::VectorXd& x) const {
  std::vector<double> e;
  pointErrors(x, test_, &e);
  return e;
}

double CalibrationProblem::testRmse(const Eigen::VectorXd& x) const {
  return errorMetrics(testErrors(x)).rmse_m;
}

}  // namespace smoothsim::calibration

#include "calibration/tracker_problem.hpp"

#include "kinematics/forward_kinematics.hpp"
#include "kinematics/jacobians.hpp"
#include "kinematics/parameters.hpp"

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

constexpr int kReflectorStart = km::kNumParams;

bool isHayatiD(const km::RobotModel& model, int i) {
  return i >= km::param::kD && i < km::param::kTheta &&
         model.joints[static_cast<std::size_t>(i - km::param::kD)].hayati;
}

double conditionNumber(const Eigen::VectorXd& sv) {
  if (sv.size() == 0) return 1.0;
  const double smallest = sv.minCoeff();
  return smallest > 0.0 ? sv.maxCoeff() / smallest : std::numeric_limits<double>::infinity();
}

}  // namespace

std::vector<double> huberWeights(const std::vector<double>& errors_m, double threshold_m) {
  if (!(threshold_m > 0.0 && std::isfinite(threshold_m))) {
    throw std::invalid_argument(
        fmt::format("huberWeights: threshold {} m must be > 0 and finite", threshold_m));
  }
  std::vector<double> w(errors_m.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = errors_m[i] <= threshold_m ? 1.0 : threshold_m / errors_m[i];
  }
  return w;
}

TrackerProblem::TrackerProblem(TrackerModel start, MeasurementSet train, MeasurementSet test,
                               const ParameterMask& mask, const TrackerTerms& terms,
                               const ProblemOptions& options)
    : start_(std::move(start)), train_(std::move(train)), test_(std::move(test)) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("TrackerProblem: " + why);
  if (train_.empty()) throw std::invalid_argument("TrackerProblem: the training set is empty");
  const int R = numReflectors();
  if (R < 1) throw std::invalid_argument("TrackerProblem: the start model has no reflector");
  start_.identified.flange_T_tool.translation() = start_.flange_p_smr_m[0];
  for (const MeasurementSet* set : {&train_, &test_}) {
    for (const Measurement& m : *set) {
      if (m.reflector < 0 || m.reflector >= R) {
        throw std::invalid_argument(fmt::format(
            "TrackerProblem: measurement of reflector {} but the model has {} reflector(s)",
            m.reflector, R));
      }
      if (!m.q_rad.allFinite() || !m.tracker_p_smr_m.allFinite()) {
        throw std::invalid_argument("TrackerProblem: a measurement is not finite");
      }
    }
  }
  for (int i : mask.fixed) {
    if (i < 0 || i >= km::kNumParams) {
      throw std::invalid_argument(fmt::format(
          "ParameterMask.fixed: index {} outside the layout [0, {})", i, km::kNumParams));
    }
  }
  compliance_start_ = km::kNumParams + 3 * (R - 1);
  gain_start_ = compliance_start_ + kNumComplianceTerms;
  layout_size_ = gain_start_ + kNumGainTerms;
  joint_terms_ = terms.compliance || terms.joint_gain || start_.has_compliance || start_.has_joint_gain;
  weights_.assign(train_.size(), 1.0);

  // Candidates and their status (problem.hpp rules for the 39 entries).
  const km::RobotModel& nominal = start_.identified;
  std::vector<ParameterReport> entries(static_cast<std::size_t>(layout_size_));
  std::vector<int> candidates;
  for (int i = 0; i < layout_size_; ++i) {
    ParameterReport& e = entries[static_cast<std::size_t>(i)];
    e.index = i;
    e.name = layoutName(i);
    bool wanted = false;
    if (i < km::param::kA) wanted = mask.alpha;
    else if (i < km::param::kD) wanted = mask.a;
    else if (i < km::param::kTheta) wanted = mask.d;
    else if (i < km::param::kBeta) wanted = mask.theta;
    else if (i < km::param::kBaseTranslation) {
      wanted = mask.beta && nominal.joints[static_cast<std::size_t>(i - km::param::kBeta)].hayati;
    } else if (i < km::param::kToolTranslation) wanted = mask.base;
    else if (i < compliance_start_) wanted = mask.tool;
    else if (i < gain_start_) wanted = terms.compliance;
    else wanted = terms.joint_gain;
    if (std::find(mask.fixed.begin(), mask.fixed.end(), i) != mask.fixed.end()) wanted = false;
    if (!wanted) {
      e.status = ParameterStatus::kFixedByMask;
    } else if (isHayatiD(nominal, i)) {
      e.status = ParameterStatus::kHayati;
      e.reason = fmt::format("joint {} is parallel to the next one: Hayati β replaces d",
                             i - km::param::kD + 1);
      candidates.push_back(i);
    } else {
      e.status = ParameterStatus::kFree;
      candidates.push_back(i);
    }
  }

  // Full Jacobian at x = 0 and its column RMS norms.
  Eigen::MatrixXd J(numResiduals(), layout_size_);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jb;
  Eigen::Vector3d e_unused;
  for (std::size_t i = 0; i < train_.size(); ++i) {
    pointResidual(start_, train_[i], &e_unused, &Jb);
    J.middleRows<3>(3 * static_cast<Eigen::Index>(i)) = Jb;
  }
  const double rows = static_cast<double>(J.rows());
  Eigen::VectorXd norms(layout_size_);
  for (int i = 0; i < layout_size_; ++i) {
    norms[i] = J.col(i).norm() / std::sqrt(rows);
    entries[static_cast<std::size_t>(i)].column_norm = norms[i];
  }
  const double max_norm = norms.maxCoeff();
  auto scaled = [&](int i) -> Eigen::VectorXd {
    return norms[i] > 1e-14 * max_norm ? Eigen::VectorXd(J.col(i) / (norms[i] * std::sqrt(rows)))
                                       : Eigen::VectorXd::Zero(J.rows());
  };

  IdentifiabilityReport& report = ident_.report;
  report.num_candidates = static_cast<int>(candidates.size());
  report.rank_tolerance = options.rank_tolerance;
  Eigen::MatrixXd Jc(J.rows(), static_cast<Eigen::Index>(candidates.size()));
  for (std::size_t k = 0; k < candidates.size(); ++k) Jc.col(static_cast<Eigen::Index>(k)) = scaled(candidates[k]);
  report.candidate_singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(Jc).singularValues();
  const Eigen::VectorXd& sv = report.candidate_singular_values;
  report.rank = sv.size() == 0 ? 0 : static_cast<int>((sv.array() > options.rank_tolerance * sv[0]).count());
  report.candidate_condition_number = conditionNumber(sv);

  // Greedy rank-revealing selection (problem.hpp): joint offsets, twists, lengths, offsets, β,
  // then reflector 0, further reflectors, compliance, and the base last (the base absorbs what the
  // chain cannot, e.g. Δθ1 ≡ base rz and Δd1 ≡ base tz, so the joint names survive).
  std::vector<int> order;
  for (int group : {km::param::kTheta, km::param::kAlpha, km::param::kA, km::param::kD, km::param::kBeta}) {
    for (int j = 0; j < km::kNumJoints; ++j) order.push_back(group + j);
  }
  for (int i = km::param::kToolTranslation; i < layout_size_; ++i) order.push_back(i);
  for (int i = km::param::kBaseTranslation; i < km::param::kToolTranslation; ++i) order.push_back(i);
  std::vector<int> kept;
  std::vector<Eigen::VectorXd> basis;
  for (int i : order) {
    ParameterReport& e = entries[static_cast<std::size_t>(i)];
    if (e.status != ParameterStatus::kFree) continue;
    if (!mask.reduce_to_identifiable) {
      kept.push_back(i);
      continue;
    }
    Eigen::VectorXd v = scaled(i);
    if (v.squaredNorm() == 0.0) {
      e.status = ParameterStatus::kInvisible;
      e.reason = fmt::format("{} does not move the reflectors (column RMS {:.2e})", e.name, e.column_norm);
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

  // Absorption of every dropped candidate by the kept ones, in words.
  Eigen::MatrixXd Jk(J.rows(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) Jk.col(static_cast<Eigen::Index>(k)) = J.col(kept[k]);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jk);
  report.combinations = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(kept.size()), layout_size_);
  for (std::size_t k = 0; k < kept.size(); ++k) report.combinations(static_cast<Eigen::Index>(k), kept[k]) = 1.0;
  for (int i : candidates) {
    ParameterReport& e = entries[static_cast<std::size_t>(i)];
    if (e.status == ParameterStatus::kFree || e.status == ParameterStatus::kInvisible) continue;
    if (kept.empty() || e.column_norm == 0.0) continue;
    const Eigen::VectorXd w = qr.solve(Eigen::VectorXd(J.col(i)));
    report.combinations.col(i) = w;
    std::string combination;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const double wk = w[static_cast<Eigen::Index>(k)];
      if (std::abs(wk) * norms[kept[k]] / e.column_norm > 1e-3) {
        combination += fmt::format(" {:+.4g}·{}", wk, entries[static_cast<std::size_t>(kept[k])].name);
      }
    }
    const double dependence = (Jk * w - J.col(i)).norm() / (e.column_norm * std::sqrt(rows));
    const std::string what = e.status == ParameterStatus::kHayati
                                 ? e.reason + fmt::format("; {} acts as", e.name)
                                 : fmt::format("{} acts as", e.name);
    e.reason = fmt::format("{}{} (column dependent to {:.1e}); merged into those", what, combination, dependence);
  }

  Eigen::MatrixXd Jf(J.rows(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) Jf.col(static_cast<Eigen::Index>(k)) = scaled(kept[k]);
  report.free_singular_values = Eigen::JacobiSVD<Eigen::MatrixXd>(Jf).singularValues();
  report.free_condition_number = conditionNumber(report.free_singular_values);
  for (int i : candidates) report.parameters.push_back(entries[static_cast<std::size_t>(i)]);
  // O1 of the scaled free Jacobian (unit-RMS columns over 3n rows, so σ_k/√n is per pose).
  ident_.num_poses = static_cast<int>(train_.size());
  const Eigen::VectorXd& fsv = report.free_singular_values;
  if (fsv.size() > 0 && fsv.minCoeff() > 0.0) {
    ident_.observability_index_o1 =
        std::exp(fsv.array().log().mean()) / std::sqrt(static_cast<double>(train_.size()));
  }

  free_ = kept;
  const int m = numParameters();
  if (static_cast<int>(train_.size()) < m) {
    throw std::invalid_argument(fmt::format(
        "TrackerProblem: {} training measurements, fewer than the {} free parameters", train_.size(), m));
  }
  scales_.resize(m);
  lower_.resize(m);
  upper_.resize(m);
  for (int k = 0; k < m; ++k) {
    const int i = free_[static_cast<std::size_t>(k)];
    scales_[k] = 1.0 / norms[i];
    // Frames come from a registration good to the robot errors: the same box as the DH entries.
    const double bound = isLength(k) ? options.length_bound_m : options.angle_bound_rad;
    lower_[k] = -bound;
    upper_[k] = bound;
  }
}

std::string TrackerProblem::layoutName(int i) const {
  if (i < 0 || i >= layout_size_) {
    throw std::invalid_argument(fmt::format("TrackerProblem: layout index {} outside [0, {})", i, layout_size_));
  }
  if (i < km::kNumParams) return km::parameterName(i);
  if (i < compliance_start_) {
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    return fmt::format("smr{}_t{}_m", (i - kReflectorStart) / 3 + 2, kAxes[(i - kReflectorStart) % 3]);
  }
  if (i < gain_start_) return complianceTermName(i - compliance_start_);
  return gainTermName(i - gain_start_);
}

std::string TrackerProblem::parameterName(int k) const { return layoutName(free_.at(static_cast<std::size_t>(k))); }

bool TrackerProblem::isLength(int k) const {
  const int i = free_.at(static_cast<std::size_t>(k));
  if (i < km::kNumParams) return km::isLengthParameter(i);
  return i < compliance_start_;
}

Eigen::VectorXd TrackerProblem::layoutErrors(const Eigen::VectorXd& x) const {
  if (x.size() != numParameters()) {
    throw std::invalid_argument(
        fmt::format("TrackerProblem: x has {} entries, expected {}", x.size(), numParameters()));
  }
  Eigen::VectorXd full = Eigen::VectorXd::Zero(layout_size_);
  for (int k = 0; k < numParameters(); ++k) full[free_[static_cast<std::size_t>(k)]] = x[k];
  return full;
}

TrackerModel TrackerProblem::model(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd full = layoutErrors(x);
  TrackerModel out = start_;
  out.identified = km::perturbed(start_.identified, -full.head<km::kNumParams>());  // G − x
  out.flange_p_smr_m[0] = out.identified.flange_T_tool.translation();
  for (int r = 1; r < numReflectors(); ++r) {
    out.flange_p_smr_m[static_cast<std::size_t>(r)] -= full.segment<3>(kReflectorStart + 3 * (r - 1));
  }
  auto any_free = [&](int begin, int end) {
    return std::any_of(free_.begin(), free_.end(), [&](int i) { return i >= begin && i < end; });
  };
  out.has_compliance = start_.has_compliance || any_free(compliance_start_, gain_start_);
  out.has_joint_gain = start_.has_joint_gain || any_free(gain_start_, layout_size_);
  for (int k = 0; k < kNumComplianceTerms; ++k) {
    out.compliance_rad_per_m[static_cast<std::size_t>(k)] -= full[compliance_start_ + k];
  }
  out.joint_gain -= full.segment<kNumGainTerms>(gain_start_);
  return out;
}

void TrackerProblem::pointResidual(const TrackerModel& model, const Measurement& m, Eigen::Vector3d* e,
                                   Eigen::Matrix<double, 3, Eigen::Dynamic>* J_full) const {
  km::RobotModel robot = model.identified;
  robot.flange_T_tool.translation() = model.flange_p_smr_m[static_cast<std::size_t>(m.reflector)];
  const km::JointVector q = deflectedJoints(model, m.q_rad);
  *e = km::toolPosition(robot, q) - m.tracker_p_smr_m;
  if (J_full == nullptr) return;
  const km::PositionParamJacobian Jp = km::positionParameterJacobian(robot, q);
  // ∂r/∂x = −∂p/∂δ (the model is G − x).
  J_full->setZero(3, layout_size_);
  J_full->leftCols<km::param::kToolTranslation>() = -Jp.leftCols<km::param::kToolTranslation>();
  const int tool_col = m.reflector == 0 ? km::param::kToolTranslation : kReflectorStart + 3 * (m.reflector - 1);
  J_full->middleCols<3>(tool_col) = -Jp.rightCols<3>();
  // Joint terms: ∂p/∂c = ∂p/∂q · ∂Δq/∂c (joint Jacobian at the deflected joints).
  if (joint_terms_) {
    const km::JointJacobian Jq = km::jointJacobian(robot, q);
    J_full->middleCols<kNumComplianceTerms>(compliance_start_) =
        -Jq.topRows<3>() * complianceBasis(model.nominal, m.q_rad);
    J_full->middleCols<kNumGainTerms>(gain_start_) = -Jq.topRows<3>() * m.q_rad.asDiagonal();
  }
}

void TrackerProblem::residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r) const {
  const TrackerModel mdl = model(x);
  r->resize(numResiduals());
  Eigen::Vector3d e;
  for (std::size_t i = 0; i < train_.size(); ++i) {
    pointResidual(mdl, train_[i], &e, nullptr);
    r->segment<3>(3 * static_cast<Eigen::Index>(i)) = std::sqrt(weights_[i]) * e;
  }
}

void TrackerProblem::jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) const {
  const TrackerModel mdl = model(x);
  J->resize(numResiduals(), numParameters());
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jb;
  Eigen::Vector3d e;
  for (std::size_t i = 0; i < train_.size(); ++i) {
    pointResidual(mdl, train_[i], &e, &Jb);
    const double sw = std::sqrt(weights_[i]);
    for (int k = 0; k < numParameters(); ++k) {
      J->block<3, 1>(3 * static_cast<Eigen::Index>(i), k) = sw * Jb.col(free_[static_cast<std::size_t>(k)]);
    }
  }
}

void TrackerProblem::residualBlock(const Eigen::VectorXd& x, int i, Eigen::Vector3d* r,
                                   Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const {
  const TrackerModel mdl = model(x);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jb;
  pointResidual(mdl, train_.at(static_cast<std::size_t>(i)), r, &Jb);
  const double sw = std::sqrt(weights_[static_cast<std::size_t>(i)]);
  *r *= sw;
  J->resize(3, numParameters());
  for (int k = 0; k < numParameters(); ++k) J->col(k) = sw * Jb.col(free_[static_cast<std::size_t>(k)]);
}

void TrackerProblem::errors(const Eigen::VectorXd& x, const MeasurementSet& set, std::vector<double>* e) const {
  *e = predictionErrors(model(x), set);
}

double TrackerProblem::cost(const Eigen::VectorXd& x) const {
  const std::vector<double> e = trainErrors(x);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    num += weights_[i] * e[i] * e[i];
    den += weights_[i];
  }
  return den > 0.0 ? std::sqrt(num / den) : 0.0;
}

std::vector<double> TrackerProblem::trainErrors(const Eigen::VectorXd& x) const {
  std::vector<double> e;
  errors(x, train_, &e);
  return e;
}

std::vector<double> TrackerProblem::testErrors(const Eigen::VectorXd& x) const {
  std::vector<double> e;
  errors(x, test_, &e);
  return e;
}

double TrackerProblem::testRmse(const Eigen::VectorXd& x) const {
  return errorMetrics(testErrors(x)).rmse_m;
}

void TrackerProblem::setWeights(std::vector<double> weights) {
  if (weights.size() != train_.size()) {
    throw std::invalid_argument(fmt::format("TrackerProblem::setWeights: {} weights for {} measurements",
                                            weights.size(), train_.size()));
  }
  for (double w : weights) {
    if (!(w >= 0.0 && std::isfinite(w))) {
      throw std::invalid_argument(fmt::format("TrackerProblem::setWeights: weight {} must be >= 0", w));
    }
  }
  weights_ = std::move(weights);
}

}  // namespace smoothsim::calibration

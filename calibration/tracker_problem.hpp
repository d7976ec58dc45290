#pragma once
// Calibration from laser-tracker data in the tracker frame (DESIGN.md §6, issue 5): the
// identification problem of problem.hpp extended by
//   * the frames: tracker_T_base (6: layout base entries) and one centre per reflector on the
//     flange (reflector 0 = the layout tool entries, reflectors 1.. their own 3 entries each),
//   * gravity-driven compliance of joints 2/3 (3 coefficients, tracker_model.hpp),
//   * per-measurement weights (IRLS for a robust Huber loss, see huberWeights()).
// It keeps the conventions of CalibrationProblem so that it can be folded into it: the same sign
// (x = G − G_true, the model at x is G − x; for reflectors s = s_start − x, for compliance
// c = c_start − x), the same column scaling, bounds and identifiability report type, and the same
// accessors (numParameters, residuals, jacobian, residualBlock, cost, train/test errors).
//
// Extended layout (size kinematics::kNumParams + 3·(R − 1) + kNumComplianceTerms):
//   [0, 39)       kinematics/parameters.hpp (base = tracker_T_base, tool = reflector 0)
//   [39, 39+3(R−1))  reflector r ≥ 1 translation in the flange frame [m] ("smr2_tx_m", …)
//   next 3        compliance coefficients [rad/m] (tracker_model.hpp), candidates only when enabled
//   last 6        joint gains g_j [1] (tracker_model.hpp), candidates only when enabled

#include "calibration/measurement.hpp"
#include "calibration/problem.hpp"
#include "calibration/tracker_model.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace smoothsim::calibration {

/// The identifiability report of problem.hpp plus the observability index of Borm & Menq (1991),
/// O1 = (σ_1 ⋯ σ_m)^(1/m) / √n over the column-scaled free Jacobian (m free parameters, n poses):
/// the geometric mean of the singular values per pose; larger is better conditioned.
struct TrackerIdentifiability {
  IdentifiabilityReport report;  ///< ParameterReport::index is an extended-layout index
  double observability_index_o1 = 0.0;
  int num_poses = 0;
};

/// Non-geometric terms to identify (tracker_model.hpp).
struct TrackerTerms {
  bool compliance = false;  ///< gravity compliance of J2/J3 (3 coefficients)
  bool joint_gain = false;  ///< transmission-ratio errors of the six joints
};

class TrackerProblem {
 public:
  /// `start`: the model the problem linearises around (usually registerFrames() on the nominal);
  /// its flange_p_smr_m sets the reflector count R; measurements must use reflectors 0..R−1.
  /// `mask`: DH groups as in problem.hpp; `mask.base` frees tracker_T_base, `mask.tool` frees
  /// every reflector centre. `terms` adds the non-geometric terms as candidates.
  /// Throws std::invalid_argument on an empty training set, a bad reflector index, non-finite
  /// data, fewer training poses than free parameters, or invalid options.
  TrackerProblem(TrackerModel start, MeasurementSet train, MeasurementSet test,
                 const ParameterMask& mask, const TrackerTerms& terms = {},
                 const ProblemOptions& options = {});

  [[nodiscard]] int numParameters() const { return static_cast<int>(free_.size()); }
  [[nodiscard]] int numResiduals() const { return 3 * static_cast<int>(train_.size()); }
  [[nodiscard]] int numResidualBlocks() const { return static_cast<int>(train_.size()); }
  [[nodiscard]] int numReflectors() const { return static_cast<int>(start_.flange_p_smr_m.size()); }
  [[nodiscard]] const std::vector<int>& freeIndices() const { return free_; }  ///< extended layout
  [[nodiscard]] std::string parameterName(int k) const;
  [[nodiscard]] bool isLength(int k) const;
  /// Name of an extended-layout entry ("dtheta2_rad", "smr2_tx_m", "c3_wrist_rad_per_m").
  [[nodiscard]] std::string layoutName(int i) const;

  /// r(x): √w_i·(p(G − x, q_i) − m_i) stacked over the training set (3n) [m].
  void residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r) const;
  /// J = ∂r/∂x (3n × numParameters), analytic (first order in the base rotation at x ≠ 0, as
  /// problem.hpp).
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) const;
  void residualBlock(const Eigen::VectorXd& x, int i, Eigen::Vector3d* r,
                     Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const;
  /// Weighted train RMS, sqrt(Σ w_i‖e_i‖² / Σ w_i) [m] (plain train RMSE for unit weights).
  [[nodiscard]] double cost(const Eigen::VectorXd& x) const;
  [[nodiscard]] std::vector<double> trainErrors(const Eigen::VectorXd& x) const;  ///< unweighted
  [[nodiscard]] std::vector<double> testErrors(const Eigen::VectorXd& x) const;
  [[nodiscard]] double testRmse(const Eigen::VectorXd& x) const;
  [[nodiscard]] bool hasTest() const { return !test_.empty(); }

  /// Per training measurement weights w_i ≥ 0 (IRLS); default all 1. Throws on a size mismatch
  /// or a negative/non-finite weight.
  void setWeights(std::vector<double> weights);
  [[nodiscard]] const std::vector<double>& weights() const { return weights_; }

  [[nodiscard]] const Eigen::VectorXd& columnScales() const { return scales_; }
  [[nodiscard]] const Eigen::VectorXd& lowerBounds() const { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upperBounds() const { return upper_; }

  /// x scattered into the extended layout (zeros elsewhere), paper sign.
  [[nodiscard]] Eigen::VectorXd layoutErrors(const Eigen::VectorXd& x) const;
  /// The identified model at x (G − x for every entry).
  [[nodiscard]] TrackerModel model(const Eigen::VectorXd& x) const;
  [[nodiscard]] const TrackerModel& start() const { return start_; }
  [[nodiscard]] const MeasurementSet& train() const { return train_; }
  [[nodiscard]] const MeasurementSet& test() const { return test_; }
  [[nodiscard]] const TrackerIdentifiability& identifiability() const { return ident_; }

 private:
  // Unweighted residual and, if J != nullptr, its Jacobian over the full extended layout.
  void pointResidual(const TrackerModel& model, const Measurement& m, Eigen::Vector3d* e,
                     Eigen::Matrix<double, 3, Eigen::Dynamic>* J_full) const;
  void errors(const Eigen::VectorXd& x, const MeasurementSet& set, std::vector<double>* e) const;

  TrackerModel start_;
  MeasurementSet train_, test_;
  std::vector<double> weights_;
  int layout_size_ = 0;
  bool joint_terms_ = false;  // non-geometric terms active (candidates or in the start model)
  int compliance_start_ = 0, gain_start_ = 0;  // extended-layout offsets
  std::vector<int> free_;
  Eigen::VectorXd scales_, lower_, upper_;
  TrackerIdentifiability ident_;
};

/// Huber IRLS weights for per-point error norms e_i [m]: w = 1 for e ≤ k, k/e beyond
/// (Huber 1964; the IRLS weight ψ(e)/e of ρ(e) = e²/2 | k·e − k²/2). k > 0 [m].
std::vector<double> huberWeights(const std::vector<double>& errors_m, double threshold_m);

}  // namespace smoothsim::calibration

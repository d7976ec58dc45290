#pragma once
// The identification problem (paper §2, eq. 1–7), apart from any solver (STYLE.md §4).
//
// Free-parameter vector x. Every identifier sees only: numParameters(), residuals(x), jacobian(x),
// cost (train RMSE), bounds, column scales and the held-out test set. The entries of x are a
// subset of the 39-entry kinematic layout (kinematics/parameters.hpp) chosen by a ParameterMask and
// reduced to an identifiable set (identifiability report below). Later extensions (several
// reflectors each with its own flange_T_smr, compliance terms) add entries to x and rows to the
// residual without touching the identifiers.
//
// Sign (paper eq. 13): x = G − G_true, the identified model is G* = G − x. So the model at x is
// kinematics::perturbed(nominal, −x) and the residual r(x) = p(G − x, q) − p_measured.

#include "calibration/measurement.hpp"
#include "calibration/metrics.hpp"
#include "kinematics/parameters.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace smoothsim::calibration {

/// Which groups of the 39-entry layout are candidates for identification.
struct ParameterMask {
  bool alpha = true;   ///< Δα_1..6
  bool a = true;       ///< Δa_1..6
  bool d = true;       ///< Δd_i (not on Hayati joints: there β replaces d, Hayati & Mirmirani 1985)
  bool theta = true;   ///< Δθ_1..6 (joint-offset errors)
  bool beta = true;    ///< Δβ_i on Hayati joints only (TX200: joint 2)
  bool base = false;   ///< world_T_base translation + rotation (6); known in the paper's setting
  bool tool = false;   ///< flange_T_tool translation (3); known in the paper's setting
  /// Drop candidates whose (column-scaled) Jacobian column lies in the span of the columns kept
  /// before it (greedy rank-revealing selection in `kPriority` order, see identifiability()).
  bool reduce_to_identifiable = true;
  std::vector<int> fixed;  ///< further layout indices to keep at zero

  /// The paper's problem: the 24 DH errors (eq. 5) with β for d on the Hayati joint, reduced to
  /// the identifiable set. The default.
  static ParameterMask Paper() { return {}; }
};

/// Why a candidate is not free.
enum class ParameterStatus { kFree, kFixedByMask, kHayati, kInvisible, kMerged };

struct ParameterReport {
  int index = 0;                 ///< layout index (kinematics/parameters.hpp)
  std::string name;              ///< kinematics::parameterName(index)
  ParameterStatus status = ParameterStatus::kFree;
  double column_norm = 0.0;      ///< RMS of its Jacobian column over the samples [m/unit]
  std::string reason;            ///< for a non-free entry: what absorbs it, in words
};

/// Identifiability of the candidates at the nominal model over the training samples.
struct IdentifiabilityReport {
  int num_candidates = 0;            ///< mask candidates (before reduction)
  int rank = 0;                      ///< numerical rank of the scaled candidate Jacobian
  double rank_tolerance = 0.0;       ///< relative singular-value threshold used for the rank
  Eigen::VectorXd candidate_singular_values;  ///< of the column-scaled candidate Jacobian
  double candidate_condition_number = 0.0;    ///< σ_max/σ_min of it (inf when rank deficient)
  Eigen::VectorXd free_singular_values;       ///< of the column-scaled free Jacobian
  double free_condition_number = 0.0;         ///< σ_max/σ_min of the reduced problem
  std::vector<ParameterReport> parameters;    ///< every candidate, free or not, layout order
  /// First-order identifiable combinations: row k of C (numParameters × 39) maps the full
  /// layout error vector x (paper sign) to what free parameter k converges to,
  ///   c_k = x_{free k} + Σ_j w_kj x_j   (j over dropped candidates; least-squares absorption).
  Eigen::MatrixXd combinations;
};

struct ProblemOptions {
  double length_bound_m = 1.5e-3;  ///< search box half-width for lengths [m] (our choice: ≥ 1.5×
                                   ///< the largest paper_tx200 length error incl. absorbed terms)
  double angle_bound_rad = 2.6179938779914945e-3;  ///< half-width for angles [rad] (0.15°, same)
  double independence_tolerance = 1e-6;  ///< a scaled column whose residual after projection on
                                         ///< the kept columns is below this is dependent, (0, 1)
  double rank_tolerance = 1e-9;  ///< σ_i/σ_max below this counts as zero for the rank, (0, 1)
  bool IsValid(std::string* error) const;
};

class CalibrationProblem {
 public:
  /// `nominal`: the model in the measurement frame (world = tracker, tool = reflector 0).
  /// `train` are fitted, `test` are only evaluated (per-iteration test RMSE, final metrics).
  /// Throws std::invalid_argument on an empty training set or invalid options/mask indices.
  CalibrationProblem(kinematics::RobotModel nominal,
                     MeasurementSet train,
                     MeasurementSet test,
                     const ParameterMask& mask = ParameterMask::Paper(),
                     const ProblemOptions& options = {});

  [[nodiscard]] int numParameters() const { return static_cast<int>(free_.size()); }
  [[nodiscard]] int numResiduals() const { return 3 * static_cast<int>(train_.size()); }
  [[nodiscard]] const std::vector<int>& freeIndices() const { return free_; }  ///< into layout
  [[nodiscard]] std::string parameterName(int k) const;
  [[nodiscard]] bool isLength(int k) const;

  /// r(x) = p(G − x, q_i) − p_measured,i stacked over the training set (3n) [m].
  void residuals(const Eigen::VectorXd& x, Eigen::VectorXd* r) const;
  /// Block i of r and J (one training measurement: 3 rows), for sequential estimators (EKF).
  [[nodiscard]] int numResidualBlocks() const { return static_cast<int>(train_.size()); }
  void residualBlock(const Eigen::VectorXd& x, int i, Eigen::Vector3d* r,
                     Eigen::Matrix<double, 3, Eigen::Dynamic>* J) const;
  /// J = ∂r/∂x (3n × numParameters), analytic (kinematics::positionParameterJacobian at G − x;
  /// exact for DH, β and tool entries, first order for the base rotation at x ≠ 0).
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd* J) const;
  /// Train RMSE (paper eq. 14) at x [m]; the objective every identifier minimises (eq. 1, ‖ΔE‖₂).
  [[nodiscard]] double cost(const Eigen::VectorXd& x) const;
  /// Per-point error norms on the training / test set [m].
  [[nodiscard]] std::vector<double> trainErrors(const Eigen::VectorXd& x) const;
  [[nodiscard]] std::vector<double> testErrors(const Eigen::VectorXd& x) const;
  [[nodiscard]] double testRmse(const Eigen::VectorXd& x) const;
  [[nodiscard]] bool hasTest() const { return !test_.empty(); }

  /// s_k = 1/‖J_:,k‖ at x = 0 (RMS over residual rows): x_k/s_k is dimensionless and the scaled
  /// Jacobian J·diag(s) has columns of unit RMS (Jacobi column scaling).
  [[nodiscard]] const Eigen::VectorXd& columnScales() const { return scales_; }
  /// The search box of the metaheuristics, around zero error (ProblemOptions bounds).
  [[nodiscard]] const Eigen::VectorXd& lowerBounds() const { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upperBounds() const { return upper_; }

  /// x scattered into the 39-entry layout (zeros elsewhere), paper sign.
  [[nodiscard]] kinematics::ParamVector layoutErrors(const Eigen::VectorXd& x) const;
  /// The identified model G* = G − x (paper eq. 13), in the measurement frame.
  [[nodiscard]] kinematics::RobotModel identifiedModel(const Eigen::VectorXd& x) const;
  /// G* = G − x applied to another model of the same robot (e.g. the world-frame nominal with the
  /// process tool): joint entries only; base/tool entries of x refer to the measurement frames
  /// and are not transferred.
  [[nodiscard]] kinematics::RobotModel applyJointErrors(const kinematics::RobotModel& model,
                                                        const Eigen::VectorXd& x) const;
  /// The first-order identifiable combinations C·x_full of a full layout error (paper sign).
  [[nodiscard]] Eigen::VectorXd combinationsOf(const kinematics::ParamVector& x_full) const;

  [[nodiscard]] const kinematics::RobotModel& nominal() const { return nominal_; }
  [[nodiscard]] const MeasurementSet& train() const { return train_; }
  [[nodiscard]] const MeasurementSet& test() const { return test_; }
  [[nodiscard]] const IdentifiabilityReport& identifiability() const { return report_; }
  /// Reflector centres in the flange frame [m]; entry 0 is nominal().flange_T_tool.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& reflectors() const { return reflectors_; }

 private:
  void pointErrors(const Eigen::VectorXd& x, const MeasurementSet& set,
                   std::vector<double>* errors) const;

  kinematics::RobotModel nominal_;
  MeasurementSet train_, test_;
  std::vector<Eigen::Vector3d> reflectors_;
  std::vector<int> free_;
  Eigen::VectorXd scales_, lower_, upper_;
  IdentifiabilityReport report_;
};

/// The identifiability analysis the constructor runs (also usable alone): candidates of `mask`,
/// scaled Jacobian at `model` over `samples`, SVD (rank, condition), greedy selection in the order
///   Δθ, Δα, Δa, Δd, Δβ, tool, base   (joint offsets and twists first: the errors most often real),
/// a candidate kept only if its scaled column is independent of those kept before it.
IdentifiabilityReport identifiability(const kinematics::RobotModel& model,
                                      const MeasurementSet& samples,
                                      const ParameterMask& mask,
                                      const ProblemOptions& options = {});

/// "free", "fixed", "hayati", "invisible", "merged".
const char* toString(ParameterStatus status);

}  // namespace smoothsim::calibration

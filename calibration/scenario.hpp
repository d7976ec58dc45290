#pragma once
// Simulated laser-tracker data of an error-perturbed Stäubli TX200 (DESIGN.md §4.1, paper §2–3).
//
// Named scenarios:
//   "paper_tx200"    nominal + all 24 DH errors + Hayati β2 + gravity compliance on J2/J3 + periodic
//                    gear errors on every joint + tracker noise. Magnitudes (scenario.cpp, one
//                    comment each) were tuned so that over the workspace box the uncompensated RMSE
//                    is ≈ 0.98 mm and the best geometric (DH) calibration leaves ≈ 0.33 mm: the
//                    part DH cannot absorb is the compliance and gear error, plus the noise.
//                    Default seed: BC 0.96 mm over the 1500 poses, LM test RMSE 0.32 mm over the
//                    10 protocol cases. The magnitudes are fixed, the draws are not: other seeds
//                    give BC 1.3–2.1 mm and LM 0.36–0.65 mm (seeds 1–4), since the sign pattern of
//                    24 random DH errors and gear phases dominates the sum. The regime (and the
//                    scenario test) holds for the default seed.
//   "geometric_only" the same geometric errors restricted to the identifiable parameterisation
//                    of the default mask (the exactly redundant Δd2 and Δθ6 are zero, see
//                    problem.hpp), no non-geometric effects, no noise: a known answer for tests.
//
// Frames: world = robot base (the TX200 stands at the world origin, z up). The tracker stands at
// world_T_tracker; measurements are SMR centres in the tracker frame. The SMR sits on axis 6,
// flange_T_smr = Tz(150 mm) by default (a nest on the smoothing device in place of the tool,
// paper §2; ScenarioOptions::flange_p_smr_m moves it).
//
// Workspace box (paper §3.2.1: 1400 × 2000 × 900 mm; Fig 3 shows it in front of the robot): in the
// base frame x ∈ [300, 1700] mm (reach direction), y ∈ [−1000, 1000] mm, z ∈ [200, 1100] mm (the
// TX200 shoulder is at z = 642 mm). Poses are drawn with the TCP uniform in the box, the tool axis
// within `max_tilt` of straight down and a uniform spin about it, solved by the nominal closed-form
// IK on the branch nearest an elbow-up reference, within the joint limits; unreachable draws are
// redrawn.

#include "calibration/measurement.hpp"
#include "calibration/tracker_model.hpp"
#include "kinematics/parameters.hpp"
#include "kinematics/perturbed_robot.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace smoothsim::calibration {

struct WorkspaceBox {
  Eigen::Vector3d min_m{0.3, -1.0, 0.2};  ///< lower corner in the robot base frame [m]
  Eigen::Vector3d max_m{1.7, 1.0, 1.1};   ///< upper corner in the robot base frame [m]
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
};

struct ScenarioOptions {
  std::string name = "paper_tx200";     ///< "paper_tx200" or "geometric_only"
  std::uint64_t seed = 20230919;        ///< seeds errors, poses and noise (default: paper's date)
  int num_poses = 1500;                 ///< measured poses, ≥ 1 (paper §3.2.1: 1500)
  double max_tilt_rad = 0.5235987755982988;  ///< tool axis within 30° of down (our choice:
                                             ///< orientation spread that keeps J5 off its limits)
  WorkspaceBox workspace;               ///< where the TCP is sampled (see above)
  /// Reflector (SMR) centre in the flange frame [m], finite. Default: the nest 150 mm out on
  /// axis 6. (0, 0, 0.25) puts it at the contact point of toolpath::Placement's default smoothing
  /// tool (paper §2: "the SMR replaces the smoothing tool"), so the calibration is fitted where
  /// the path is run. Only the sampled poses depend on it (the TCP in the box is the SMR); the
  /// error, gear and noise draws do not.
  Eigen::Vector3d flange_p_smr_m{0.0, 0.0, 0.150};
  /// Further reflectors in the flange frame [m], each finite, measured at every pose as well
  /// (real tracker set-ups carry 2–3 nests on the tool; a second point elsewhere on the tool makes
  /// the flange orientation, the tool tilt, observable from positions). Default none. Their data
  /// go to PaperScenario::extra_measurements from a noise stream of their own: `measurements`,
  /// the poses and every other draw stay as without them.
  std::vector<Eigen::Vector3d> extra_flange_p_smr_m;
  bool IsValid(std::string* error) const;
};

/// The scenario: everything another module needs to run the "true" robot or to calibrate it.
struct PaperScenario {
  std::string name;
  std::uint64_t seed = 0;
  kinematics::RobotModel nominal;     ///< TX200 nominal, world = base, tool = SMR (flange_T_smr)
  kinematics::PerturbedRobot truth;   ///< the true robot in the same frames (tool = SMR)
  kinematics::ParamVector true_delta = kinematics::ParamVector::Zero();  ///< G_true − G (39)
  kinematics::Pose world_T_tracker = kinematics::Pose::Identity();  ///< tracker in the world
  kinematics::Pose flange_T_smr = kinematics::Pose::Identity();     ///< reflector on the flange
  double tracker_noise_m = 0.0;        ///< σ of the isotropic Gaussian noise per axis [m]
  WorkspaceBox workspace;
  MeasurementSet measurements;         ///< num_poses measurements, tracker frame
  /// Every reflector centre in the flange frame [m]: flange_T_smr's first, then the extra ones.
  std::vector<Eigen::Vector3d> flange_p_smr_m;
  /// extra_measurements[k][i]: reflector k + 1 (Measurement::reflector = k + 1) at pose i of
  /// `measurements`, tracker frame, same noise level. Empty without extra reflectors.
  std::vector<MeasurementSet> extra_measurements;

  /// The nominal model expressed in the tracker frame (world_T_base := tracker_T_world ·
  /// world_T_base, tool = SMR): the model a calibration against `measurements` starts from.
  [[nodiscard]] kinematics::RobotModel trackerNominal() const;
  /// The start of a calibration with every reflector (IdentificationProblem): trackerNominal()
  /// as nominal and identified model, flange_p_smr_m as the (known) reflector centres.
  [[nodiscard]] TrackerModel trackerStart() const;
  /// Paper's sign (eq. 13): x_true = G − G_true = −true_delta.
  [[nodiscard]] kinematics::ParamVector paperTrueErrors() const { return -true_delta; }
};

/// Builds the named scenario (throws std::invalid_argument on an unknown name or invalid options).
PaperScenario makeScenario(const ScenarioOptions& options = {});

/// The names makeScenario accepts.
std::vector<std::string> scenarioNames();

/// `count` commanded configurations of `nominal` whose TCP lies in `box` (see the header comment),
/// seeded. Throws std::runtime_error if the box is (nearly) unreachable.
std::vector<kinematics::JointVector> sampleWorkspacePoses(const kinematics::RobotModel& nominal,
                                                          const WorkspaceBox& box,
                                                          double max_tilt_rad,
                                                          int count,
                                                          std::uint64_t seed);

}  // namespace smoothsim::calibration

#pragma once
// Experiments I–III of the paper (§4.2) end to end, one group at a time (DESIGN.md §1, §5):
//   calibration scenario → identified model of the group's method → raster path over the asphere
//   → execution through the true robot (compensated with that model, or not: BC) → removal
//   (engine B) of the group's initial surface → metrology (piston/tilt removed, 1–10 mm FFT
//   band-pass, aperture) of the initial and the final surface, incl. a cross-section.
// Configs: experiments/configs/exp{1,2,3}.toml (format in experiments/README.md). Every key is an
// entry of the key registry (config_keys.hpp), which parses both this config and the one of
// `smoothsim simulate`: the removal sections ([surface], [tool], [process], [path], [engine])
// fill `removal`; [experiment], [robot], [calibration], [metrology], [quick] and the [[group]]
// list the fields below; [fit] is the record `experiment fit` writes. [robot] (robot_setup.hpp):
// the nominal preset and, optionally, the real robot from a model file of `smoothsim calibrate`;
// a group may compensate with a model file instead of an identified method.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration/problem.hpp"
#include "calibration/scenario.hpp"
#include "experiments/lib/part_placement.hpp"
#include "experiments/lib/robot_setup.hpp"
#include "experiments/lib/simulate_config.hpp"
#include "experiments/lib/start_surface.hpp"
#include "kinematics/perturbed_robot.hpp"
#include "metrology/evaluate.hpp"
#include "metrology/profile.hpp"
#include "metrology/psd.hpp"
#include "removal/simulate.hpp"
#include "toolpath/asphere.hpp"
#include "toolpath/execution.hpp"
#include "toolpath/path.hpp"
#include "toolpath/placement.hpp"
#include "toolpath/touch_off.hpp"

namespace smoothsim::experiments {

/// The paper's published numbers of one group (DESIGN.md §5), where it gives them [nm].
struct PaperValues {
  std::optional<double> initial_pv_nm, initial_rms_nm, final_pv_nm, final_rms_nm, cross_pv_nm,
      cross_rms_nm;
};

struct GroupConfig {
  std::string name;    ///< as the config spells it ("BC", "M1", "M3", "M5", "CILM"): a label;
                       ///< `toolpath --group` finds it through groups.hpp
  std::string method = "none";  ///< identifier (calibration::methodNames()), "none" (BC) or
                                ///< "true-geometry" (groups.hpp)
  /// [[group]] model: a model file (calibrate's) to compensate with instead of `method` (which
  /// the group then must not give); "" (default): none. Relative: the config's directory.
  std::string model;
  std::optional<RobotModelFile> model_file;  ///< `model` as read by loadExperimentConfig
  std::uint64_t surface_seed = 1;  ///< seed of this group's initial-surface background (own
                                   ///< part); the config's default is 1 + the group's index
  PaperValues paper;
  /// BC: no compensation (method "none" and no model file).
  [[nodiscard]] bool baseline() const { return method == "none" && model.empty(); }
};

struct ExperimentConfig {
  std::string id;     ///< "I", "II", "III"
  std::string title;
  std::string path;   ///< the config file
  std::string asphere_id;  ///< [experiment] asphere: whose asphere (experimentAsphere); default id
  toolpath::Asphere asphere;
  SimulateConfig removal;  ///< [surface], [tool], [process], [engine] (simulate's parser)
  // [process], the experiment's keys (simulate has no robot): how the operator sets the tool
  // height (toolpath/touch_off.hpp). height_reference = "nominal" (default; the paper's NC code)
  // or "touch_off"; touch_off_x_mm, touch_off_y_mm: where the tool is brought onto the part,
  // part frame, on the part (default the part centre).
  toolpath::HeightReference height_reference = toolpath::HeightReference::kNominal;
  Eigen::Vector2d touch_off_xy_m = Eigen::Vector2d::Zero();  ///< [m]
  // [robot] (robot_setup.hpp): the controller's nominal robot (kinematics::robotByName) and the
  // real robot: "" (default) the simulated calibration scenario's, else a model file of
  // `smoothsim calibrate` (relative: the config's directory), read into true_model_file.
  std::string robot_preset = "tx200";
  std::string true_model;
  std::optional<RobotModelFile> true_model_file;
  // [calibration]
  std::string scenario = "paper_tx200";
  std::uint64_t scenario_seed = calibration::ScenarioOptions{}.seed;
  int calibration_poses = 150;     ///< one protocol case (paper §3.2.1: 150 samples)
  double train_fraction = 0.8;
  /// The reflector at the tool's contact point (paper §2: "the SMR replaces the smoothing tool"),
  /// else at the scenario's default nest (150 mm on the flange axis, 100 mm short of the tool).
  bool smr_at_tool_point = true;
  /// 0: the paper's single reflector. > 0: a second reflector this many mm up the tool axis from
  /// the first (towards the flange), measured at every calibration pose, so the identification
  /// sees the flange orientation ([calibration] second_smr_mm; toolpath --second-smr-mm).
  double second_smr_mm = 0.0;
  // [part]: the part's placement in the robot base frame (part_placement.hpp; unset components
  // keep toolpath::Placement's default)
  PartKeys part;
  // [metrology]
  double aperture_fraction = 0.8;
  double band_min_mm = 1.0, band_max_mm = 10.0;
  double cross_section_angle_deg = 0.0;
  // [quick]: the coarser grid and dwell step of --quick (same passes and calibration poses:
  // the physics regime of the default; issue 15 item 5)
  double quick_spacing_mm = 0.4;
  double quick_step_mm = 1.0;
  bool quick_fft_measure = false;  ///< FFTW_ESTIMATE: planning would dominate a small run
  // [fit.nominal], [fit.touch_off]: what `experiment fit` stored under each height reference,
  // flattened "<reference>.<key>" → value (date, values; a legacy [fit] table: "<key>").
  std::map<std::string, std::string> fit;
  /// The removal options with [fit.<reference>]'s fitted values, for each reference other than
  /// height_reference whose fit the config stores: what a run under that reference uses, so each
  /// regime meets the paper at its own best process (the key lines hold height_reference's).
  /// Only the removal options (tool, process physics) follow a fit; the surface and the path are
  /// the key lines' under every reference.
  std::map<toolpath::HeightReference, removal::SimulationOptions> removal_fitted;
  std::vector<GroupConfig> groups;
};

/// Reads and validates a config. Throws std::runtime_error (file/TOML) or std::invalid_argument
/// (naming the key and its line). `max_grid_pixels`: the simulated surface's grid limit
/// (removal::InitialSurfaceSpec::max_grid_pixels; the CLI's --max-grid-pixels).
ExperimentConfig loadExperimentConfig(
    const std::string& path, std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels);

/// The same from an already parsed table (e.g. a config with a sweep's overrides applied):
/// `source` names it in the messages and becomes ExperimentConfig::path; each key's line is
/// that of its node's own source.
ExperimentConfig loadExperimentConfig(
    const toml::table& root, const std::string& source,
    std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels);

struct RunOptions {
  bool quick = false;                 ///< apply [quick]
  std::optional<std::uint64_t> seed;  ///< replaces every seed by seed + offset (scenario, surfaces)
  /// Replaces [process] height_reference (`experiment run --height-reference`).
  std::optional<toolpath::HeightReference> height_reference;
  /// Also rerun each group's removal per error-budget variant (experiments/lib/budget.hpp;
  /// `experiment run --budget`): fills GroupResult::budget.
  bool budget = false;
};

/// The final band-passed statistics of one error-budget variant (experiments/lib/budget.hpp).
struct BudgetOutcome {
  std::string variant;  ///< toolpath::budgetVariants() name
  double final_pv_m = 0.0, final_rms_m = 0.0;
};

/// Everything one group produced.
struct GroupResult {
  GroupConfig config;
  /// Of the identified model on the scenario's test poses (BC: the nominal; TRUTH: 0). None (not
  /// applicable) for a model-file group and for every group under a true_model: no simulated
  /// tracker measurements of that robot exist to test on (the file's own fit record has its RMSE).
  std::optional<double> calibration_test_rmse_m;
  std::string calibration_summary;        ///< BriefReport of the identifier (BC: empty)
  double identify_time_s = 0.0;           ///< of the identifier (BC, TRUTH: 0)
  /// The compensation model (world frame, carrying the tool; a model file's joint terms as
  /// joint_deflection); none for BC.
  std::optional<kinematics::PerturbedRobot> identified;
  toolpath::Path path;
  toolpath::Execution execution;          ///< every dwell point: target, commanded, actual, q
                                          ///< (error: after the touch-off, if any)
  toolpath::HeightReference height_reference = toolpath::HeightReference::kNominal;
  std::optional<toolpath::TouchOff> touch_off;  ///< as performed (touch_off reference only)
  toolpath::PathErrorStatistics path_errors;  ///< over the clear aperture
  std::vector<toolpath::PathError> errors;  ///< per dwell point (zero at failed IK points)
  metrology::Surface initial, final_surface;
  metrology::Evaluation initial_eval, final_eval;  ///< with PSD of the band-passed surface
  metrology::Profile initial_cross, final_cross;   ///< through the centre, in the aperture
  removal::SimulationSummary removal;
  removal::PressureStats pressure;
  std::vector<BudgetOutcome> budget;  ///< one per budget variant; empty unless asked for
  double time_s = 0.0;
};

struct ExperimentResult {
  ExperimentConfig config;  ///< as used (after --quick / --seed)
  std::uint64_t scenario_seed = 0;
  /// Nominal model on the test poses; none under a true_model (no tracker measurements).
  std::optional<double> calibration_bc_rmse_m;
  /// The measured start surface of [surface] file (every group's), if any.
  std::optional<StartSurface> start_surface;
  toolpath::Placement placement;  ///< where the part was ([part])
  std::vector<GroupResult> groups;
  double time_s = 0.0;
};

/// Progress reports: (stage text). The caller decides whether and how to print.
using ProgressFn = std::function<void(const std::string&)>;

/// `base + offset` (a seed derived from another; `what` names it), or std::invalid_argument
/// naming the seed when the sum does not fit in uint64 (it would wrap silently onto another seed).
std::uint64_t derivedSeed(std::uint64_t base, std::uint64_t offset, const std::string& what);

/// The config with --quick / --seed applied (what runExperiment uses).
ExperimentConfig effectiveConfig(const ExperimentConfig& config, const RunOptions& options);

/// What every group of one experiment shares: the calibration scenario and its problem, the
/// controller (nominal) and true robot carrying the tool, the raster path and the metrology
/// settings. Built once per experiment (runExperiment, the fit). Under a [robot] true_model
/// (robot_setup.hpp) the truth is the model file's robot, the controller robot.preset's nominal
/// at the world origin, and there is no scenario (default-constructed) and no problem (null).
struct ExperimentSetup {
  ExperimentConfig config;  ///< effective (after --quick / --seed)
  calibration::PaperScenario scenario;  ///< empty under a true_model
  /// Train: the first train_fraction of the poses (every reflector); test: the rest, first
  /// reflector only. A CalibrationProblem with one reflector (the paper's), else an
  /// IdentificationProblem that also identifies the second reflector's centre.
  std::shared_ptr<const calibration::IdentificationProblem> problem;
  /// Nominal model on the test poses; none under a true_model (no tracker measurements).
  std::optional<double> calibration_bc_rmse_m;
  toolpath::Placement placement;
  kinematics::RobotModel controller;   ///< nominal robot + tool (what the controller believes)
  kinematics::PerturbedRobot truth;    ///< true robot + tool
  toolpath::Path path;  ///< generated by [path]'s pattern, or read from [path] file
  metrology::EvaluateOptions evaluation;
  /// [surface] file read and placed on the part once (every group starts from it); none: each
  /// group's synthetic surface from its surface_seed.
  std::optional<StartSurface> start_surface;
  /// Every execution's and touch-off's options: robot.preset's IK reference posture
  /// (defaultExecutionOptions).
  toolpath::ExecutionOptions execution;
};

/// Also checks, before anything is identified or removed, that the controller reaches every
/// dwell point within its joint limits (std::invalid_argument: the config, [part]'s placement
/// and the first unreachable dwell point, toolpath::describeUnreachable).
ExperimentSetup prepareExperiment(const ExperimentConfig& config, const RunOptions& options,
                                  const ProgressFn& progress = {});

/// Group `index` of the setup up to the robot: the identified model of its method (BC: none;
/// TRUTH: the true geometry), identified with seed scenario_seed + index, and the execution of
/// the path through the true robot (compensated with that model or not). The one wiring of a
/// group: `experiment run`, `toolpath`, the fit and the sweep all call it.
/// Then puts the group under the config's height reference (referencedGroup).
/// Fills config, calibration_*, identify_time_s, identified, path, execution, height_reference,
/// touch_off, path_errors, errors.
GroupResult executeGroup(const ExperimentSetup& setup, std::size_t index,
                         const ProgressFn& progress = {});

/// `nominal` (a group executed under the nominal reference) under `reference`. touch_off: the
/// tool is brought onto the part at setup.config.touch_off_xy_m through the same controller and
/// robot as the path (a compensated group with its own model: toolpath::touchOff()), and the
/// normal error found there is taken off every dwell point's e_n (lateral and tilt unchanged);
/// path_errors and errors follow. nominal: the group as it is.
GroupResult referencedGroup(const ExperimentSetup& setup, const GroupResult& nominal,
                            toolpath::HeightReference reference);

/// The error of every dwell point of `execution` (zero where the IK failed): GroupResult::errors.
std::vector<toolpath::PathError> pathErrors(const toolpath::Execution& execution);

/// The smoothing of an executed group: its own initial surface, removal with `options` along
/// the path and its errors, metrology of the initial and final surface (+ cross-sections).
/// Fills initial, final_surface, *_eval, *_cross, removal, pressure.
void smoothGroup(const ExperimentSetup& setup, const removal::SimulationOptions& options,
                 GroupResult* group, const ProgressFn& progress = {});

/// Runs every group of `config` (after effectiveConfig).
ExperimentResult runExperiment(const ExperimentConfig& config, const RunOptions& options,
                               const ProgressFn& progress = {});

/// The same under each of `references` (options.height_reference is ignored), one result per
/// reference in that order, each with config.height_reference set: the calibration,
/// identification and execution are shared, only the touch-off and the removal are per
/// reference. runExperiments on one thread.
std::vector<ExperimentResult> runExperimentUnder(
    const ExperimentConfig& config, const RunOptions& options,
    const std::vector<toolpath::HeightReference>& references, const ProgressFn& progress = {});

/// runExperimentUnder for every config (each under `references`; empty: under its own
/// effectiveConfig height reference), results config-major, reference-minor, on `threads`
/// threads (>= 1; `experiment run --threads`): the setups, then every group's execution, then
/// every (group, reference) smoothing and budget variant are independent tasks
/// (experiments/lib/run_experiments.cpp). The results are those of one thread bit for bit; only
/// the times differ. A group's time_s is its work (execution + smoothing + budget variants, on
/// whichever thread), a result's time_s its setup's plus its groups'. `progress` may then be
/// called from several threads, one call at a time. A failure rethrows what one thread would.
std::vector<ExperimentResult> runExperiments(
    const std::vector<ExperimentConfig>& configs, const RunOptions& options,
    const std::vector<toolpath::HeightReference>& references, int threads,
    const ProgressFn& progress = {});

/// How outputs name an experiment run under its reference: the id ("I") under nominal,
/// id + "_touch_off" under touch_off (HDF5 groups /exp_<label>, report image names).
std::string experimentLabel(const ExperimentConfig& config);

}  // namespace smoothsim::experiments

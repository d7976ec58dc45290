#include "experiments/lib/pipeline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "calibration/identifier.hpp"
#include "calibration/problem.hpp"
#include "calibration/scenario.hpp"
#include "experiments/lib/config_keys.hpp"
#include "experiments/lib/groups.hpp"
#include "experiments/lib/paper_metrology.hpp"
#include "experiments/lib/path_file.hpp"
#include "removal/initial_surface.hpp"
#include "toolpath/placement.hpp"
#include "toolpath/reachability.hpp"
#include "toolpath/smoothing_path.hpp"

namespace smoothsim::experiments {
namespace {

/// `config` with the keys of a stored fit ([fit.<reference>] parameters = ["section.key", ...],
/// fitted_values = [...]) set to their fitted values, each checked against its key's range. Set
/// on the parsed config, not by re-parsing a copied table: a copy of a TOML node loses its
/// source, which a relative file key needs.
ExperimentConfig withFittedValues(const ExperimentConfig& config, const toml::table& fit,
                                  const std::string& where) {
  const toml::array* keys = fit.get_as<toml::array>("parameters");
  const toml::array* values = fit.get_as<toml::array>("fitted_values");
  if (!keys || !values || keys->size() != values->size()) {
    throw std::invalid_argument(
        where + ": needs parameters and fitted_values of the same length");
  }
  ExperimentConfig out = config;
  for (std::size_t i = 0; i < keys->size(); ++i) {
    const auto name = (*keys)[i].value<std::string>();
    const toml::node* value = values->get(i);
    const ConfigKey* key = name ? findConfigKey(*name) : nullptr;
    if (!key || !key->fit || !value || !value->is_number()) {
      throw std::invalid_argument(fmt::format(
          "{}: entry {}: expected a fit parameter \"section.key\" (experiment fit --help) and a "
          "number", where, i));
    }
    setKeyValue(*key, out, checkedKeyValue(*key, *value, fmt::format("{}: {}", where, *name)));
  }
  return out;
}

/// The directory a relative file name in `node` resolves against: that of the file the node was
/// read from (a sweep's override: the sweep file), else of `config_path`.
std::string directoryOf(const toml::node* node, const std::string& config_path) {
  const std::string file =
      node && node->source().path ? *node->source().path : config_path;
  return std::filesystem::path(file).parent_path().string();
}

/// [robot] and the groups' model files (robot_setup.hpp): reads and checks every file.
template <class At>
void checkRobotKeys(const toml::table& root, const std::string& path, const At& at,
                    ExperimentConfig& c) {
  const std::map<std::string, int>& lines = c.removal.key_lines;
  if (c.true_model.empty() && c.robot_preset != "tx200") {
    throw std::invalid_argument(fmt::format(
        "{}: robot.preset = \"{}\" needs robot.true_model = \"<model file>.json\" (the simulated "
        "calibration scenarios are of the TX200)",
        at("robot.preset"), c.robot_preset));
  }
  if (!c.true_model.empty()) {
    c.true_model_file = loadRobotModelFile(
        c.true_model, directoryOf(root.at_path("robot.true_model").node(), path), c.robot_preset,
        at("robot.true_model"));
  }
  const toml::array* tables = root.get_as<toml::array>("group");
  for (std::size_t i = 0; i < c.groups.size(); ++i) {
    GroupConfig& g = c.groups[i];
    const std::string label = fmt::format("group[{}]", i);
    if (!g.model.empty()) {
      if (lines.count(label + ".method")) {
        const auto model_line = lines.find(label + ".model");
        throw std::invalid_argument(fmt::format(
            "{}: give either method or model{}, not both", at(label + ".method"),
            model_line == lines.end() ? "" : fmt::format(" (line {})", model_line->second)));
      }
      const toml::table* t = tables && i < tables->size() ? tables->get(i)->as_table() : nullptr;
      g.model_file = loadRobotModelFile(g.model, directoryOf(t ? t->get("model") : nullptr, path),
                                        c.robot_preset, at(label + ".model"));
    } else if (c.true_model_file && g.method != kMethodNone && g.method != kMethodTrueGeometry) {
      throw std::invalid_argument(fmt::format(
          "{}: method '{}' identifies from simulated tracker data, which robot.true_model does "
          "not have: give model = \"<model file>.json\" instead",
          at(label + ".method"), g.method));
    }
  }
}

}  // namespace

std::uint64_t derivedSeed(std::uint64_t base, std::uint64_t offset, const std::string& what) {
  if (offset > std::numeric_limits<std::uint64_t>::max() - base) {
    throw std::invalid_argument(fmt::format("{} = seed {} + {} exceeds the largest seed {}", what,
                                            base, offset,
                                            std::numeric_limits<std::uint64_t>::max()));
  }
  return base + offset;
}

ExperimentConfig loadExperimentConfig(const std::string& path, std::uint64_t max_grid_pixels) {
  return loadExperimentConfig(readTomlFile(path), path, max_grid_pixels);
}

ExperimentConfig loadExperimentConfig(const toml::table& root, const std::string& path,
                                      std::uint64_t max_grid_pixels) {
  ExperimentConfig c;
  c.path = path;
  parseConfigKeys(root, path, c);
  const std::map<std::string, int>& lines = c.removal.key_lines;
  auto at = [&](const std::string& key) {
    const auto line = lines.find(key);
    return fmt::format("{}: key '{}'{}", path, key,
                       line == lines.end() ? "" : fmt::format(" (line {})", line->second));
  };
  // Constraints between keys.
  if (c.band_max_mm < c.band_min_mm) {
    throw std::invalid_argument(fmt::format("{}: {} below metrology.band_min_mm = {}",
                                            at("metrology.band_max_mm"), c.band_max_mm,
                                            c.band_min_mm));
  }
  if (c.groups.empty()) {
    throw std::invalid_argument(path + ": no [[group]] entries (need at least BC)");
  }
  for (std::size_t i = 0; i < c.groups.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (c.groups[j].name == c.groups[i].name) {
        throw std::invalid_argument(
            fmt::format("{}: group '{}' appears twice (each [[group]] name once)",
                        at(fmt::format("group[{}].name", i)), c.groups[i].name));
      }
    }
  }
  if (!c.groups.front().baseline()) {
    throw std::invalid_argument(path + ": the first [[group]] must be BC (method = \"none\")");
  }
  checkRobotKeys(root, path, at, c);
  c.removal.surface.max_grid_pixels = max_grid_pixels;
  applyPathFilePasses(c.removal, path);
  checkSimulateConfig(c.removal, path);
  const double part_d = c.removal.surface.part_diameter_m;
  if (std::abs(part_d - c.asphere.aperture_diameter_m) > 1e-9) {
    throw std::invalid_argument(fmt::format(
        "{}: surface.part_diameter_mm = {} differs from the asphere's aperture {} mm", path,
        part_d * 1e3, c.asphere.aperture_diameter_m * 1e3));
  }
  if (!c.removal.path_file.empty()) {  // every row checked now, not after the calibration
    (void)runPath(c.removal.path_file, c.removal.path, &c.asphere, part_d);
  }
  // The touch-off point lies on the part.
  const double radius_m = 0.5 * c.asphere.aperture_diameter_m;
  if (!(c.touch_off_xy_m.norm() <= radius_m)) {
    const std::string key =
        lines.count("process.touch_off_x_mm") ? "process.touch_off_x_mm" : "process.touch_off_y_mm";
    throw std::invalid_argument(fmt::format(
        "{}: touch-off point ({}, {}) mm lies {:.4g} mm from the part centre, outside the part "
        "(radius {} mm)",
        at(key), c.touch_off_xy_m.x() * 1e3, c.touch_off_xy_m.y() * 1e3,
        c.touch_off_xy_m.norm() * 1e3, radius_m * 1e3));
  }
  // [fit.nominal], [fit.touch_off] (a legacy [fit] table: its keys at the top).
  auto flatten = [&](const toml::table& t, const std::string& prefix) {
    for (auto&& [k, node] : t) {
      std::ostringstream v;
      if (const auto* text = node.as_string()) v << text->get();
      else node.visit([&](const auto& x) { v << x; });
      c.fit[prefix + std::string(k.str())] = v.str();
    }
  };
  if (const toml::table* fit = root.get_as<toml::table>("fit")) {
    toml::table flat = *fit;
    for (auto&& [k, node] : *fit) {
      const toml::table* sub = node.as_table();
      if (!sub) continue;
      const std::string where =
          fmt::format("{}: [fit.{}] (line {})", path, k.str(), node.source().begin.line);
      const toolpath::HeightReference reference = toolpath::parseHeightReference(k.str(), where);
      flatten(*sub, std::string(k.str()) + ".");
      flat.erase(k.str());
      if (reference != c.height_reference) {
        const ExperimentConfig fitted = withFittedValues(c, *sub, where);
        checkSimulateConfig(fitted.removal, path);
        c.removal_fitted[reference] = fitted.removal.options;
      }
    }
    flatten(flat, "");
  }
  return c;
}

ExperimentConfig effectiveConfig(const ExperimentConfig& config, const RunOptions& options) {
  ExperimentConfig c = config;
  if (options.height_reference && *options.height_reference != c.height_reference) {
    c.height_reference = *options.height_reference;
    const auto fitted = c.removal_fitted.find(c.height_reference);
    if (fitted != c.removal_fitted.end()) c.removal.options = fitted->second;
  }
  if (options.quick) applyQuickKeys(c);
  if (options.seed) {
    c.scenario_seed = *options.seed;
    for (std::size_t i = 0; i < c.groups.size(); ++i) {
      c.groups[i].surface_seed = derivedSeed(*options.seed, 1 + i, "surface seed of group " + c.groups[i].name);
    }
  }
  return c;
}

namespace {

calibration::PaperScenario buildScenario(const ExperimentConfig& c,
                                         const toolpath::Placement& placement) {
  calibration::ScenarioOptions so;
  so.name = c.scenario;
  so.seed = c.scenario_seed;
  so.num_poses = c.calibration_poses;
  // Paper §2: "the SMR replaces the smoothing tool" — measured where the path is run.
  if (c.smr_at_tool_point) so.flange_p_smr_m = placement.flange_T_tool.translation();
  if (c.second_smr_mm > 0.0) {
    const Eigen::Vector3d second = so.flange_p_smr_m - Eigen::Vector3d(0, 0, c.second_smr_mm * 1e-3);
    if (!(second.z() > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "{}: key 'calibration.second_smr_mm' = {}: expected < {} mm (the first reflector's "
          "distance from the flange)",
          c.path, c.second_smr_mm, so.flange_p_smr_m.z() * 1e3));
    }
    so.extra_flange_p_smr_m = {second};
  }
  return calibration::makeScenario(so);
}

std::shared_ptr<const calibration::IdentificationProblem> buildProblem(
    const ExperimentConfig& c, const calibration::PaperScenario& scenario) {
  const auto n_train =
      static_cast<std::ptrdiff_t>(std::lround(c.train_fraction * c.calibration_poses));
  calibration::MeasurementSet train(scenario.measurements.begin(),
                                    scenario.measurements.begin() + n_train);
  const calibration::MeasurementSet test(scenario.measurements.begin() + n_train,
                                         scenario.measurements.end());
  if (scenario.extra_measurements.empty()) {
    return std::make_shared<const calibration::CalibrationProblem>(scenario.trackerNominal(),
                                                                   train, test);
  }
  for (const calibration::MeasurementSet& extra : scenario.extra_measurements) {
    train.insert(train.end(), extra.begin(), extra.begin() + n_train);
  }
  return std::make_shared<const calibration::IdentificationProblem>(
      scenario.trackerStart(), std::move(train), test, calibration::ParameterMask::Paper());
}

/// The path over the asphere: [path]'s pattern, or [path] file's dwell points.
toolpath::Path buildPath(const ExperimentConfig& c) {
  return runPath(c.removal.path_file, c.removal.path, &c.asphere, c.removal.surface.part_diameter_m);
}

}  // namespace

std::vector<toolpath::PathError> pathErrors(const toolpath::Execution& execution) {
  std::vector<toolpath::PathError> errors(execution.points.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (execution.points[i].ok()) errors[i] = execution.points[i].error;
  }
  return errors;
}

namespace {

std::string groupTag(const ExperimentSetup& s, std::size_t index) {
  return fmt::format("Experiment {} group {} ({}/{})", s.config.id, s.config.groups[index].name,
                     index + 1, s.config.groups.size());
}

}  // namespace

ExperimentSetup prepareExperiment(const ExperimentConfig& input, const RunOptions& run,
                                  const ProgressFn& progress) {
  ExperimentConfig c = effectiveConfig(input, run);
  // [part] over the robot preset's default placement.
  const toolpath::Placement placement = partPlacement(c.part, defaultPlacement(c.robot_preset));
  calibration::PaperScenario scenario;
  std::shared_ptr<const calibration::IdentificationProblem> problem;
  std::optional<double> bc_rmse;
  kinematics::RobotModel controller;
  kinematics::PerturbedRobot truth;
  if (c.true_model_file) {
    // The real robot from a model file (robot_setup.hpp: world = its identified base).
    const RobotModelFile& file = *c.true_model_file;
    if (progress) {
      progress(fmt::format("Experiment {}: true robot {} ({}, {})", c.id, file.path, file.robot,
                           file.term_set));
    }
    controller = kinematics::robotByName(c.robot_preset);
    controller.flange_T_tool = placement.flange_T_tool;
    truth = robotFromModelFile(file, worldTTracker(file), calibrationTarget(file), placement);
  } else {
    if (progress) {
      progress(fmt::format("Experiment {}: calibration scenario {} ({} poses)", c.id, c.scenario,
                           c.calibration_poses));
    }
    // The true robot and one protocol case of tracker measurements.
    scenario = buildScenario(c, placement);
    problem = buildProblem(c, scenario);
    bc_rmse = problem->testRmse(Eigen::VectorXd::Zero(problem->numParameters()));
    // Robot and tool: the controller (nominal) and the true robot both carry the smoothing tool.
    controller =
        toolpath::mountTool(scenario.nominal, scenario.flange_T_smr, placement.flange_T_tool);
    truth = scenario.truth;
    truth.geometric = toolpath::mountTool(scenario.truth.geometric, scenario.flange_T_smr,
                                          placement.flange_T_tool);
  }
  toolpath::Path path = buildPath(c);
  toolpath::ExecutionOptions execution = defaultExecutionOptions(c.robot_preset);
  // Every dwell point within reach before anything is identified or removed.
  if (const auto u = toolpath::firstUnreachable(path, placement, controller, execution)) {
    throw std::invalid_argument(fmt::format("{}: the part at [part] {} is out of reach: {}", c.path,
                                            describePlacement(placement),
                                            toolpath::describeUnreachable(*u)));
  }
  // The measured start surface, once for every group.
  std::optional<StartSurface> start_surface;
  if (c.removal.surface_file.measured()) {
    start_surface = readStartSurface(c.removal.surface_file, c.removal.surface,
                                     c.aperture_fraction * c.removal.surface.part_diameter_m);
    if (progress) {
      const removal::MeasuredSurfaceSummary& m = start_surface->measured.summary;
      progress(fmt::format(
          "Experiment {}: start surface {} ({}, {} x {} px, {} invalid), resampled {} (ratio "
          "{:.2f}), {} part pixels filled ({} in the clear aperture)",
          c.id, start_surface->file, start_surface->format, m.map_nx, m.map_ny, m.map_invalid,
          metrology::resampleMethodName(m.method), m.spacing_ratio, m.filled_pixels,
          m.filled_in_aperture));
    }
  }
  // The paper's metrology; the PSD of the band-passed surface, no window (the report's Figs 13/16/19).
  metrology::EvaluateOptions evaluation =
      paperMetrology(std::array<double, 2>{c.band_min_mm, c.band_max_mm},
                     metrology::ApertureSpec::fraction(c.aperture_fraction),
                     metrology::PsdSource::kEvaluated, metrology::PsdOptions{});
  return ExperimentSetup{std::move(c),          std::move(scenario),   std::move(problem),
                         bc_rmse,               placement,             std::move(controller),
                         std::move(truth),      std::move(path),       std::move(evaluation),
                         std::move(start_surface), std::move(execution)};
}

GroupResult executeGroup(const ExperimentSetup& s, std::size_t index, const ProgressFn& progress) {
  const ExperimentConfig& c = s.config;
  GroupResult g;
  g.config = c.groups.at(index);
  const std::string tag = groupTag(s, index);
  auto say = [&](const std::string& text) {
    if (progress) progress(tag + ": " + text);
  };
  // Identified model of the group's method, expressed in the world frame.
  std::optional<kinematics::PerturbedRobot> identified;
  if (g.config.model_file) {
    // A model file (robot_setup.hpp): in the true model's world frame and against its
    // reflector, or without a true model its own. No test RMSE: nothing simulated to test on.
    const RobotModelFile& file = *g.config.model_file;
    const RobotModelFile& frame = c.true_model_file ? *c.true_model_file : file;
    say(fmt::format("compensating with {} ({})", file.path, file.term_set));
    identified = robotFromModelFile(file, worldTTracker(frame), calibrationTarget(frame), s.placement);
  } else if (g.config.method == kMethodNone) {
    g.calibration_test_rmse_m = s.calibration_bc_rmse_m;
  } else if (g.config.method == kMethodTrueGeometry) {
    g.calibration_test_rmse_m = 0.0;  // no identification: the model is the truth
    identified = kinematics::exactRobot(s.truth.geometric);
  } else {
    if (!s.problem) {
      throw std::invalid_argument(fmt::format(
          "group {}: method '{}' needs simulated tracker data; under robot.true_model there is "
          "none: give model = \"<model file>.json\" instead",
          g.config.name, g.config.method));
    }
    say("identifying with " + g.config.method);
    calibration::IdentifierOptions io = calibration::defaultOptions(g.config.method);
    const std::uint64_t seed = derivedSeed(c.scenario_seed, index, "identifier seed of group " + g.config.name);
    std::visit([&](auto& o) { o.common.seed = seed; }, io);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(s.problem->numParameters());
    const calibration::Summary summary = calibration::solve(io, *s.problem, &x);
    g.calibration_test_rmse_m = summary.final_test_rmse_m;
    g.calibration_summary = summary.BriefReport();
    g.identify_time_s = summary.time_s;
    kinematics::RobotModel m = s.problem->model(x).identified;
    m.world_T_base = s.scenario.world_T_tracker * m.world_T_base;  // tracker frame → world
    identified = kinematics::exactRobot(
        toolpath::mountTool(m, s.scenario.flange_T_smr, s.placement.flange_T_tool));
  }
  say(fmt::format("executing {} dwell points{}", s.path.points.size(),
                  identified ? " (compensated)" : " (before compensation)"));
  g.execution = identified ? toolpath::executeCompensatedPath(s.path, s.placement, s.controller,
                                                               *identified, s.truth, s.execution)
                            : toolpath::executePath(s.path, s.placement, s.controller, s.truth,
                                                    s.execution);
  g.identified = std::move(identified);
  g.path = s.path;
  g.path_errors = toolpath::pathErrorStatistics(s.path, g.execution);
  g.errors = pathErrors(g.execution);
  if (c.height_reference == toolpath::HeightReference::kNominal) return g;
  return referencedGroup(s, g, c.height_reference);
}

GroupResult referencedGroup(const ExperimentSetup& s, const GroupResult& nominal,
                            toolpath::HeightReference reference) {
  GroupResult g = nominal;
  g.height_reference = reference;
  if (reference == toolpath::HeightReference::kNominal) return g;
  const kinematics::PerturbedRobot* model = g.identified ? &*g.identified : nullptr;
  g.touch_off = toolpath::touchOff(s.config.asphere, s.config.touch_off_xy_m, s.path, g.execution,
                                   s.placement, s.controller, model, s.truth, s.execution,
                                   s.config.path + ": process.touch_off_x_mm, touch_off_y_mm");
  toolpath::applyTouchOff(g.touch_off->normal_error_m, &g.execution);
  g.path_errors = toolpath::pathErrorStatistics(s.path, g.execution);
  g.errors = pathErrors(g.execution);
  return g;
}

void smoothGroup(const ExperimentSetup& s, const removal::SimulationOptions& options,
                 GroupResult* g, const ProgressFn& progress) {
  const ExperimentConfig& c = s.config;
  const std::string tag = fmt::format("Experiment {} group {}", c.id, g->config.name);
  g->initial = startSurface(c.removal.surface, g->config.surface_seed,
                            s.start_surface ? &*s.start_surface : nullptr);
  const int passes = c.removal.path.passes;
  const removal::SimulationResult r = removal::simulate(
      options, g->initial, s.path, g->errors,
      [&](const removal::PassRecord& rec) {
        if (progress) {
          progress(tag + fmt::format(": removal pass {}/{} (rms {:.1f} nm)", rec.pass + 1, passes,
                                     rec.surface_rms_m * 1e9));
        }
        return true;
      });
  g->final_surface = r.final_surface;
  g->removal = r.summary;
  g->pressure = r.pressure;

  if (progress) progress(tag + ": metrology");
  const double angle = c.cross_section_angle_deg * std::numbers::pi / 180.0;
  auto cross = [&](const metrology::Evaluation& e) {
    const auto [a, b] =
        metrology::lineThrough(e.aperture.centre_m, angle, e.aperture.outer_diameter_m);
    return metrology::profile(e.evaluated, e.aperture.mask, a, b);
  };
  g->initial_eval = metrology::evaluate(g->initial, s.evaluation);
  g->final_eval = metrology::evaluate(g->final_surface, s.evaluation);
  g->initial_cross = cross(g->initial_eval);
  g->final_cross = cross(g->final_eval);
}

std::string experimentLabel(const ExperimentConfig& config) {
  return config.height_reference == toolpath::HeightReference::kNominal
             ? config.id
             : config.id + "_" + std::string(toolpath::heightReferenceName(config.height_reference));
}

}  // namespace smoothsim::experiments

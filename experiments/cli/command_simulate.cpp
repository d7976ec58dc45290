// `smoothsim simulate --config FILE.toml [--out DIR] [--json]`: one removal simulation
// (DESIGN.md §4.4). Thin: parse the TOML config → initial surface + planar raster + constant path
// errors → removal::simulate → summary (table or --json) and, with --out, the surfaces (HDF5) and
// summary.json.

#include <fmt/format.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/lib/path_file.hpp"
#include "experiments/lib/simulate_config.hpp"
#include "experiments/lib/start_surface.hpp"
#include "experiments/lib/utc_now.hpp"
#include "common/io/atomic_file.hpp"
#include "metrology/io/surface_io.hpp"
#include "metrology/statistics.hpp"
#include "removal/simulate.hpp"
#include "smoothsim/git_revision.hpp"
#include "toolpath/path.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Amplitude (half PV) of the configured ripple pattern in `s`: least-squares fit of the pattern
/// at phase 0 and π/2 plus a constant over the valid pixels.
double rippleAmplitude(const metrology::Surface& s, removal::RippleSpec ripple) {
  if (ripple.pattern == removal::RipplePattern::kNone) return 0.0;
  ripple.pv_m = 2.0;
  ripple.carrier_pv_m = 0.0;
  removal::RippleSpec quadrature = ripple;
  quadrature.phase_rad += 0.5 * std::numbers::pi;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      if (!s.valid(iy, ix)) continue;
      const Eigen::Vector3d row(removal::rippleHeight(ripple, s.x(ix), s.y(iy)),
                                removal::rippleHeight(quadrature, s.x(ix), s.y(iy)), 1.0);
      ata += row * row.transpose();
      atb += row * s.height_m(iy, ix);
    }
  }
  const Eigen::Vector3d c = ata.ldlt().solve(atb);
  return std::hypot(c(0), c(1));
}

json surfaceJson(const metrology::Surface& s, const removal::RippleSpec& ripple) {
  const metrology::Statistics st = metrology::statistics(s);
  return {{"pv_nm", st.pv_m * 1e9},
          {"rms_nm", st.rms_m * 1e9},
          {"ripple_amplitude_nm", rippleAmplitude(s, ripple) * 1e9}};
}

json summaryJson(const SimulateConfig& c, const std::string& config_path,
                 const metrology::Surface& initial, const removal::SimulationResult& r) {
  const metrology::Surface& final_surface = r.final_surface;
  const double n = static_cast<double>(initial.validCount());
  const double mean = initial.valid.select(r.removal_m, 0.0).sum() / n;
  const double rms =
      std::sqrt(initial.valid.select((r.removal_m - mean).square(), 0.0).sum() / n);
  const double a0 = rippleAmplitude(initial, c.surface.ripple);
  const double a1 = rippleAmplitude(final_surface, c.surface.ripple);
  json passes = json::array();
  for (const auto& p : r.summary.passes) {
    passes.push_back({{"pass", p.pass},
                      {"process_time_s", p.process_time_s},
                      {"surface_rms_nm", p.surface_rms_m * 1e9},
                      {"surface_pv_nm", p.surface_pv_m * 1e9},
                      {"removal_mean_nm", p.removal_mean_m * 1e9},
                      {"removal_rms_nm", p.removal_rms_m * 1e9},
                      {"volume_mm3", p.removed_volume_m3 * 1e9}});
  }
  const auto& ps = r.pressure;
  const auto& sm = r.summary;
  return {
      {"command", "simulate"},
      {"config", config_path},
      {"preset", c.preset},
      {"seed", c.surface.background.seed},
      {"git_revision", smoothsim::kGitRevision},
      {"engine", sm.engine == removal::EngineType::kFft ? "fft" : "exact"},
      {"termination", sm.termination == removal::Termination::kCompleted ? "completed"
                                                                          : "stopped"},
      {"message", sm.message},
      {"grid", {{"nx", initial.nx()}, {"ny", initial.ny()}, {"spacing_mm", initial.dx_m * 1e3},
                {"valid_pixels", initial.validCount()}}},
      {"tool", {{"pad_diameter_mm", c.options.tool.pad_diameter_m * 1e3},
                {"winkler_stiffness_Pa_per_m", c.options.tool.winklerStiffness()},
                {"critical_wavelength_mm", c.options.tool.criticalWavelength() * 1e3},
                {"plate_transfer_at_ripple", removal::plateTransfer(c.options.tool,
                                                                    c.surface.ripple.period_m)},
                {"nominal_force_N", removal::headForce(c.options.tool, 0.0)},
                {"nominal_pressure_kPa",
                 removal::headForce(c.options.tool, 0.0) / c.options.tool.padArea() * 1e-3}}},
      {"initial_surface", surfaceJson(initial, c.surface.ripple)},
      {"final_surface", surfaceJson(final_surface, c.surface.ripple)},
      {"ripple_decay_ratio", a0 > 0 ? a1 / a0 : 0.0},
      {"removal_mean_nm", mean * 1e9},
      {"removal_rms_nm", rms * 1e9},
      {"volume_mm3", r.removal_m.sum() * initial.dx_m * initial.dy_m * 1e9},
      {"process_time_s", sm.passes.empty() ? 0.0 : sm.passes.back().process_time_s},
      {"pressure", {{"mean_kPa", ps.mean_pressure_Pa * 1e-3},
                    {"min_nominal_kPa", ps.min_nominal_pressure_Pa * 1e-3},
                    {"max_nominal_kPa", ps.max_nominal_pressure_Pa * 1e-3},
                    {"min_force_N", ps.min_force_N},
                    {"max_force_N", ps.max_force_N},
                    {"contact_points", ps.contact_points},
                    {"lift_off_points", ps.lift_off_points},
                    {"partial_contact_points", ps.partial_contact_points},
                    {"off_part_points", ps.off_part_points}}},
      {"passes", passes},
      {"dwell_points", sm.dwell_points},
      {"slices", sm.slices},
      {"fft_executions", sm.fft_executions},
      {"exact_points", sm.exact_points},
      {"time_s", sm.time_s},
  };
}

struct SimulateSettings {
  std::string config;
  std::string out;
  bool json = false;
  bool force = false;
  std::uint64_t max_grid_pixels = removal::kDefaultMaxGridPixels;
};

void runSimulate(const SimulateSettings& s) {
  const SimulateConfig c = parseSimulateConfig(s.config, s.max_grid_pixels);
  std::optional<OutputDirectory> output;  // locked for the run
  if (!s.out.empty()) output.emplace(s.out, s.force);
  // [surface] file: the measured map over the whole part; else the synthetic surface.
  std::optional<StartSurface> measured;
  if (c.surface_file.measured()) {
    measured = readStartSurface(c.surface_file, c.surface, c.surface.part_diameter_m);
  }
  const metrology::Surface initial =
      startSurface(c.surface, c.surface.background.seed, measured ? &*measured : nullptr);
  const toolpath::Path path = runPath(c.path_file, c.path, nullptr, c.surface.part_diameter_m);
  std::vector<toolpath::PathError> errors(path.points.size(), c.errors);
  for (std::size_t i = 0; i < errors.size(); ++i) {
    errors[i].normal_m += c.normal_error_gradient * path.points[i].position_m.x();
  }
  const removal::SimulationResult r = removal::simulate(c.options, initial, path, errors);
  const json j = summaryJson(c, s.config, initial, r);
  if (!s.out.empty()) {
    const std::string date = utcNow();
    namespace mio = metrology::io;
    mio::writeSurfaceH5(initial, fs::path(s.out) / "initial_surface.h5",
                        {"smoothsim simulate initial surface from " + s.config,
                         smoothsim::kGitRevision, date});
    mio::writeSurfaceH5(r.final_surface, fs::path(s.out) / "final_surface.h5",
                        {"smoothsim simulate final surface from " + s.config,
                         smoothsim::kGitRevision, date});
    metrology::Surface removal_map = initial;
    removal_map.height_m = r.removal_m;
    mio::writeSurfaceH5(removal_map, fs::path(s.out) / "removal.h5",
                        {"smoothsim simulate removal depth from " + s.config,
                         smoothsim::kGitRevision, date});
    for (const auto& snap : r.snapshots) {
      mio::writeSurfaceH5(snap.surface, fs::path(s.out) / fmt::format("surface_pass{:03d}.h5",
                                                                      snap.pass),
                          {fmt::format("smoothsim simulate surface after pass {} from {}",
                                       snap.pass, s.config),
                           smoothsim::kGitRevision, date});
    }
    smoothsim::io::writeTextAtomically(fs::path(s.out) / "summary.json", j.dump(2) + "\n");
  }
  if (s.json) {
    printJson(j);
    return;
  }
  std::puts(r.summary.BriefReport().c_str());
  std::printf("surface rms %.3f -> %.3f nm, PV %.3f -> %.3f nm; ripple amplitude %.3f -> %.3f nm "
              "(ratio %.4f)\n",
              j["initial_surface"]["rms_nm"].get<double>(), j["final_surface"]["rms_nm"].get<double>(),
              j["initial_surface"]["pv_nm"].get<double>(), j["final_surface"]["pv_nm"].get<double>(),
              j["initial_surface"]["ripple_amplitude_nm"].get<double>(),
              j["final_surface"]["ripple_amplitude_nm"].get<double>(),
              j["ripple_decay_ratio"].get<double>());
  std::printf("removal mean %.3f nm, rms %.3f nm, volume %.6f mm^3; pressure mean %.3f kPa, "
              "%ld partial-contact and %ld lift-off points\n",
              j["removal_mean_nm"].get<double>(), j["removal_rms_nm"].get<double>(),
              j["volume_mm3"].get<double>(), j["pressure"]["mean_kPa"].get<double>(),
              r.pressure.partial_contact_points, r.pressure.lift_off_points);
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  const auto [cmd, settings] = addCommand<SimulateSettings>(
      app, "simulate",
      "Simulate smoothing removal (Preston law, Winkler pad under a semi-rigid plate, spring or "
      "pneumatic head) on a synthetic initial surface ([surface] file: a measured map) along a "
      "planar path ([path] pattern, or [path] file: a CSV of dwell points), with constant path "
      "errors. Config sections: [surface] (preset I/II/III + overrides), [tool], [process], "
      "[errors], [engine]; see experiments/configs/simulate_example.toml. Prints a summary "
      "(--json: one JSON object, units in the keys); --out DIR writes initial_surface.h5, "
      "final_surface.h5, removal.h5, surface_passNNN.h5 snapshots and summary.json.",
      runSimulate);
  cmd->add_option("--config", settings->config, "TOML configuration file")->required();
  cmd->add_option("--out", settings->out,
                  "Output directory (created if missing; must be empty, or --force)");
  addForceFlag(cmd, settings->force);
  addMaxGridPixelsOption(cmd, settings->max_grid_pixels);
  addJsonFlag(cmd, settings->json);
}

}  // namespace smoothsim::cli

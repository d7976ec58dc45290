#pragma once
// Outputs of `smoothsim experiment run` besides summary.json:
//   DIR/experiments.h5       every surface (initial, final), PSDs, paths and path errors, the
//                            settings given (config text) and used, seeds, git revision;
//   DIR/report/index.html    one self-contained page (PNG figures base64-embedded, no network):
//                            tables beside the paper, maps, PSD curves, bars, path errors,
//                            calibration comparison. The PNGs also stay in DIR/report/img/,
//                            each plot beside them as <stem>.svg and <stem>.csv (plotted values),
//                            linked under the figure; each map links ../experiments.h5.

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/lib/pipeline.hpp"

namespace smoothsim::experiments {

/// HDF5 layout: root attributes git_revision, fidelity, summary_json; per experiment a group
/// /exp_<id> (attributes config_toml = the file as given, settings_used_json, scenario_seed) with
/// per group /exp_<id>/<group>/{initial,final}/{height_m, valid} (+ dx_m, dy_m, x0_m, y0_m),
/// /exp_<id>/<group>/psd_{initial,final}/{frequency_cpm, psd_m2m} (band-passed surface in the
/// aperture), /exp_<id>/<group>/path/{position_m (N×3), dwell_s, pass, in_aperture,
/// error (N×5: normal_m, along_m, across_m, tilt_along_rad, tilt_across_rad)}.
/// Throws std::runtime_error naming the path on an HDF5 failure.
void writeExperimentsH5(const std::vector<ExperimentResult>& results, const nlohmann::json& summary,
                        const std::filesystem::path& path);

/// Writes DIR/report/index.html and its images; returns the page's path.
std::filesystem::path writeReport(const std::vector<ExperimentResult>& results,
                                  const nlohmann::json& summary, const std::filesystem::path& dir);

}  // namespace smoothsim::experiments

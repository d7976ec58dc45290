#pragma once
// What `smoothsim measure` writes: with --out DIR the map PNG, the PSD PNG and CSV and an HDF5
// copy of the surface; with --json one object of the evaluation (SI units, conventions stated).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrology/evaluate.hpp"

namespace smoothsim::experiments {

/// DIR/<stem>_map.png, _psd.csv, _psd.png, _psd.svg, _surface.h5 of the surface file `file`.
std::vector<std::filesystem::path> measureOutputFiles(const std::string& file,
                                                      const std::filesystem::path& dir);

/// Writes those files (the PSD ones only if the evaluation has a PSD; `psd_label` names its
/// source in the plot legend) and returns {"map_png": path, ...}. Throws std::runtime_error
/// with the path on an I/O error.
nlohmann::json writeMeasureOutputs(const std::string& file, const std::string& psd_label,
                                   const metrology::EvaluateOptions& options,
                                   const metrology::Surface& input,
                                   const metrology::Evaluation& e,
                                   const std::filesystem::path& dir);

/// The --json object: grid, statistics [m], removed terms, band, aperture, conventions and the
/// files written (`outputs`).
nlohmann::json measureJson(const std::string& file, const std::string& format_name,
                           const metrology::EvaluateOptions& options,
                           const metrology::Surface& input, const metrology::Evaluation& e,
                           const nlohmann::json& outputs);

}  // namespace smoothsim::experiments

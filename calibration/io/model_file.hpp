#pragma once
// Identified-model files (JSON): what `smoothsim calibrate` writes and every command reads back.
// Units are in the key names; values round-trip exactly (shortest round-trip doubles; rotations
// as matrices). Layout (format "smoothsim-identified-model", format_version 1):
//   robot                     preset name of the nominal model
//   nominal.joints[6]         {a_mm, alpha_deg, d_mm, theta0_deg, beta_deg, hayati, q_min_deg, q_max_deg}
//   identified.joints[6]      same keys, the identified values
//   deviation                 {"dalpha1_rad": …, "da1_m": …}: identified − nominal per DH entry
//   frames.tracker_T_base     {translation_mm[3], rotation_matrix[3][3] (rows), rotation_xyz_euler_deg[3]}
//   frames.flange_p_smr_mm    [[x, y, z], …] one per reflector (index = --data order / smr − 1)
//   terms                     {"set": "geometric"|…, "compliance": null | {model, c2_elbow_rad_per_m, …},
//                              "joint_gain": null | {model, gain1, …, gain6}}
//   fit                       free-form summary written by the command (metrics, method, CV…)
//   provenance                {data: [{path, sha256, measurements}], method, options, date_utc,
//                              git_revision, smoothsim_version}

#include "calibration/tracker_model.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace smoothsim::calibration::io {

/// Everything a model file holds.
struct ModelFile {
  TrackerModel model;
  std::string robot;            ///< nominal preset name
  std::string term_set;         ///< "frames", "geometric", "geometric+compliance", …
  nlohmann::json fit;           ///< object written by the producing command (may be empty)
  nlohmann::json provenance;    ///< object (data hashes, method, options, date, git revision)
};

nlohmann::json toJson(const ModelFile& file);
/// Throws std::invalid_argument naming the missing/invalid key and `source` (the path).
ModelFile modelFromJson(const nlohmann::json& j, const std::string& source);

/// Writes pretty JSON (2 spaces); throws std::runtime_error with the path on I/O failure.
void writeModelFile(const ModelFile& file, const std::string& path);
/// Reads and validates a model file; throws std::runtime_error (I/O) or std::invalid_argument.
ModelFile readModelFile(const std::string& path);

}  // namespace smoothsim::calibration::io

#pragma once
// Where a sweep keeps its results (experiments/lib/sweep.hpp): one JSON file per case,
// DIR/cases/<case-id>.json, written atomically (temporary name in the same folder, fsync, rename),
// so a killed run leaves each case either complete or absent; and the table assembled from them,
// DIR/results.csv and DIR/results.h5 (one row per case and group).

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/lib/sweep.hpp"

namespace smoothsim::experiments {

/// The per-group result columns of the table, in order (units in the names; "time_s" is the
/// only timing column). A case file's "groups" entries carry these keys.
const std::vector<std::string>& sweepGroupColumns();

/// DIR/cases/<case id>.json.
std::filesystem::path sweepCasePath(const std::filesystem::path& dir, const SweepCase& c);

enum class SweepCaseState {
  kMissing,  ///< no result file
  kDone,     ///< a result with the case's inputs hash
  kStale,    ///< a result of other inputs (the sweep file or the base config changed)
};

/// The state of a case's result file. Throws std::runtime_error naming the file if it is not a
/// case result (unreadable, not JSON, another case id).
SweepCaseState sweepCaseState(const std::filesystem::path& dir, const SweepCase& c);

/// Writes a case result (the record of runSweepCase) to sweepCasePath, atomically.
void writeSweepCase(const std::filesystem::path& dir, const SweepCase& c,
                    const nlohmann::json& record);

/// The table: columns case_id, case_index, the swept keys, then sweepGroupColumns(); one row per
/// case (in index order) and group.
struct SweepTable {
  std::vector<std::string> columns;
  std::vector<std::vector<nlohmann::json>> rows;
  /// The git revisions the case records were computed at, with their number of cases ("" for
  /// a record without one); a resumed sweep may mix revisions.
  std::map<std::string, std::size_t> case_revisions;
};

/// Reads every case file of the sweep. Throws std::runtime_error listing the cases that are
/// missing or stale (up to five ids and the count).
SweepTable assembleSweepTable(const SweepSpec& spec, const std::filesystem::path& dir);

/// Writes DIR/results.csv and DIR/results.h5 (HDF5: group /results, one dataset per column,
/// numbers as float64 (NaN where empty), text as UTF-8 strings; attributes: the sweep file, its
/// text, the base config, the git revision, --quick). Both atomically. Returns their paths.
std::vector<std::filesystem::path> writeSweepTable(const SweepSpec& spec, const SweepTable& table,
                                                   const std::filesystem::path& dir);

/// The CSV text of the table (header + rows; numbers in shortest round-trip form).
std::string sweepCsv(const SweepTable& table);

}  // namespace smoothsim::experiments

#pragma once
// Laser-tracker data sets as CSV (DESIGN.md §6): one header line naming the columns, then one pose
// per line. Required columns (found by name, any order, extra columns ignored):
//   q1_deg, q2_deg, q3_deg, q4_deg, q5_deg, q6_deg   commanded joint angles [deg]
//   x_mm, y_mm, z_mm                                  measured reflector centre, tracker frame [mm]
// Optional: smr — the reflector number (1, 2, …) of the line, for files holding several SMRs.
// Without an smr column every line of the file belongs to the reflector given by the caller
// (the order of the --data files). Empty lines and lines starting with '#' are skipped.
//
// Every error is a std::invalid_argument with one line "<file>: line <n>: <what>" naming the
// column where one is involved: missing header or column, wrong cell count, non-numeric cell,
// NaN/inf, a repeated pose (same joints and reflector as an earlier line), no data lines.

#include "calibration/measurement.hpp"

#include <string>
#include <vector>

namespace smoothsim::calibration::io {

/// One data file as read: its measurements (SI units) and where each came from.
struct DataFile {
  std::string path;
  MeasurementSet measurements;
  std::vector<int> line_numbers;  ///< 1-based line of each measurement in the file
  std::string sha256;             ///< of the file bytes, lower-case hex
};

/// Reads one CSV data set. `default_reflector` (≥ 0) is used when the file has no smr column.
/// Throws std::runtime_error when the file cannot be opened, std::invalid_argument on bad content.
DataFile readDataCsv(const std::string& path, int default_reflector = 0);

/// Parses CSV text (what readDataCsv does after reading the file; `path` names it in errors).
DataFile parseDataCsv(const std::string& text, const std::string& path, int default_reflector = 0);

/// Reads several files: file k without an smr column is reflector k. Repeated poses are checked
/// within each file.
std::vector<DataFile> readDataCsvs(const std::vector<std::string>& paths);

/// All measurements of several files, in file order.
MeasurementSet concatenate(const std::vector<DataFile>& files);

/// Writes measurements as CSV with the columns above (plus smr when `with_smr`), full precision.
std::string formatDataCsv(const MeasurementSet& measurements, bool with_smr);

}  // namespace smoothsim::calibration::io

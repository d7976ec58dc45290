#pragma once
// [path] file (issue 17 item 4): a path given point by point, as CSV in the part frame, so a CAM
// program or a dwell-time optimiser's output runs through the robot and the removal model.
//
// Format: one header line naming the columns, then one row per dwell point in execution order.
// Cells separated by commas (blanks around them ignored); '#' starts a comment; blank lines are
// skipped. Columns, in any order (units in the names):
//   x_mm, y_mm        required: the contact point on the part [mm]
//   z_mm              optional: the surface height there [mm], checked against the part's
//                     surface (within 0.01 mm)
//   dwell_s           optional: time at the point [s], ≥ 0
//   feed_mm_per_s     optional (not with dwell_s): feed at the point [mm/s], > 0; without
//                     either, [path] feed_mm_per_s
//   pass              optional: pass index (integer ≥ 0, non-decreasing). Without it the file
//                     is one pass, run [path] passes times; with it [path] passes must not be
//                     given (the file's passes are the run's)
//   line              optional: line index (integer ≥ 0) for the engine's slices; without it
//                     lines are counted by path length (toolpath/imported_path.hpp)
// Every bad row is one error "<file>:<line>: <what>" (an unknown or missing column, a cell that
// is not a finite number, a wrong cell count, a z off the surface, a decreasing pass).

#include <cstddef>
#include <string>
#include <vector>

#include "toolpath/asphere.hpp"
#include "toolpath/imported_path.hpp"
#include "toolpath/path.hpp"
#include "toolpath/path_options.hpp"

namespace smoothsim::experiments {

/// Largest number of rows a path file may have (10 million dwell points: ~1 GB of path).
inline constexpr std::size_t kMaxPathFileRows = 10'000'000;

struct PathFile {
  std::string file;
  std::vector<toolpath::PathSample> samples;
  std::vector<std::size_t> rows;  ///< the file line of each sample (1-based)
  bool has_pass = false;          ///< the file numbers its passes
  int passes = 1;                 ///< distinct passes in the file (1 without a pass column)
};

/// Reads and checks the file (std::runtime_error "<file>: ..." if unreadable, std::invalid_argument
/// "<file>:<line>: ..." for bad content).
PathFile readPathFile(const std::string& file);

/// "<file>:<line>: <what>" for a sample error of toolpath::importedPath.
std::string describeSampleError(const PathFile& file, const toolpath::PathSampleError& e);

/// The path of a run: the file's when `file` is set (its samples over the part, feed, passes
/// and line length from `options`: toolpath/imported_path.hpp), else the pattern of `options`.
/// Over `asphere`, or over a flat part of diameter `part_diameter_m` when it is null. Throws
/// std::invalid_argument "<file>:<line>: ..." for a bad sample.
toolpath::Path runPath(const std::string& file, const toolpath::PathOptions& options,
                       const toolpath::Asphere* asphere, double part_diameter_m);

}  // namespace smoothsim::experiments

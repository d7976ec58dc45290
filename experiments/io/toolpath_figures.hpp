#pragma once
// The figures of `smoothsim toolpath` (paper §4.1, Fig 7–9) from the executed groups of one
// experiment: Fig 7 the path from above and the central line's profile with the deviations
// exaggerated, Fig 8 the dwell points near the vertex at true scale, Fig 9 maps of e_n, |e_t| and
// the tool-axis tilt per group (one colour range per quantity, shared by the groups). Fig 7/8 as
// PNG, SVG and CSV (metrology/io/plot.hpp), the Fig 9 maps as PNG and CSV of the mapped values;
// each file written atomically.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/lib/pipeline.hpp"

namespace smoothsim::experiments {

/// Writes the figures into `dir`; group labels and file names use GroupConfig::name. Returns the
/// file names (fig7_path_top, fig7_path_profile, fig8_dwell_points as .png/.svg/.csv,
/// fig9_<en|et|tilt>_<group> as .png/.csv).
std::vector<std::string> writeToolpathFigures(const std::filesystem::path& dir,
                                              const toolpath::Path& path,
                                              const std::vector<GroupResult>& groups,
                                              const kinematics::Pose& world_T_part,
                                              double exaggeration, const std::string& experiment);

}  // namespace smoothsim::experiments

#pragma once
// The smoothing path value types shared by toolpath, removal and experiments (STYLE.md §3).
// All quantities in the part frame: origin at the vertex of the optical surface, z along the
// optical axis (out of the material), x/y the lateral coordinates of the metrology grid.

#include <Eigen/Core>

#include <vector>

namespace smoothsim::toolpath {

/// One dwell point of the raster: where the tool tip should touch the surface and for how long.
struct DwellPoint {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< contact point on the surface [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     ///< unit outward surface normal
  Eigen::Vector3d feed_direction = Eigen::Vector3d::UnitX();  ///< unit tangent along the line
  double dwell_s = 0.0;  ///< time the tool spends around this point [s] (step / feed)
  int line = 0;          ///< raster line index within its pass (0-based)
  int pass = 0;          ///< pass index (0-based)
  /// True when the contact point lies inside the part's clear aperture (r ≤ Φ/2). False for the
  /// overrun: the tool really runs there (keep those points for timing and for the pad that still
  /// overlaps the edge), but statistics over "the part" and maps filter them out.
  bool in_aperture = true;
};

/// A raster smoothing path: dwell points in execution order plus the process values that made it.
struct Path {
  std::vector<DwellPoint> points;
  double pitch_m = 0.0;        ///< spacing between raster lines [m]
  double step_m = 0.0;         ///< spacing between dwell points along a line [m]
  double feed_m_per_s = 0.0;   ///< feed speed along the line [m/s]
};

/// Where the tool really was relative to where it should be, at one dwell point, in the local
/// surface frame (n = normal, t_along = feed direction, t_across = n × t_along).
/// Sign of normal_m: positive = tool displaced along +n (away from the material, less squeeze).
struct PathError {
  double normal_m = 0.0;          ///< e_n [m]
  double along_m = 0.0;           ///< in-plane error along the line [m]
  double across_m = 0.0;          ///< in-plane error across the line [m]
  double tilt_along_rad = 0.0;    ///< tool-axis tilt about t_across (tips the pad along the line)
  double tilt_across_rad = 0.0;   ///< tool-axis tilt about t_along (tips the pad across the line)
  // Tilt signs (toolpath/execution.hpp): right-hand rotation, about t_across resp. t_along, that
  // takes the target tool axis (−n) to the actual tool axis. Rotation about the tool axis itself
  // (spin) is not a tilt and is not reported.
};

}  // namespace smoothsim::toolpath

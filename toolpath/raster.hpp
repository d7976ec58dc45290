#pragma once
// Raster smoothing path over an asphere (DESIGN.md §4.3): parallel lines across the full aperture
// plus an overrun, dwell points every step along each line, serpentine order, one or more passes
// (optionally rotated per pass), dwell time per point from the feed speed.

#include "toolpath/asphere.hpp"
#include "toolpath/path.hpp"

#include <string>

namespace smoothsim::toolpath {

/// Raster geometry and feed. Defaults sit inside the literature ranges of DESIGN.md §4.4 for a
/// Φ40 mm smoothing pad (the removal module's default tool).
struct RasterOptions {
  /// Line spacing [m], > 0. Literature 0.1–0.5 × pad Φ; 5 mm = 0.125 × Φ40 mm.
  double pitch_m = 5e-3;
  /// Spacing of dwell points along a line [m], (0, pitch_m]. 1 mm resolves the paper's 4 mm
  /// ripple period four times.
  double step_m = 1e-3;
  /// Feed speed along the line [m/s], > 0. 20 mm/s: our choice inside the 5–50 mm/s used for
  /// robotic smoothing rasters (DESIGN.md gives 0.1–1 m/s for the pad's relative speed, not feed).
  double feed_m_per_s = 20e-3;
  /// How far the raster extends beyond the aperture edge [m], ≥ 0, in both directions (along and
  /// across the lines). 20 mm = the pad radius, so the pad leaves the part at every line end.
  double overrun_m = 20e-3;
  /// Direction of the lines in the part x–y plane, measured from +x toward +y [rad], finite.
  double scan_angle_rad = 0.0;
  /// Number of passes, [1, 1000] (literature 5–100 passes for a whole smoothing run; the removal
  /// config decides how many it simulates).
  int passes = 1;
  /// Extra rotation of the scan direction per pass [rad], finite: pass p runs at
  /// scan_angle_rad + p · pass_rotation_rad (e.g. π/2 for alternating x/y rasters).
  double pass_rotation_rad = 0.0;
  /// Dwell per point [s], ≥ 0. 0 (default): from the feed, trapezoidal along each line
  /// (step/feed inside, step/(2 feed) at both line ends, so a line's dwell sum is its length/feed).
  /// > 0: this value at every point (a dwell-time map can then rescale it).
  double dwell_s = 0.0;

  bool IsValid(std::string* error) const;
};

/// The raster over `part` (validated for its aperture radius + overrun, corners included).
///
/// Geometry, in the scan frame of a pass (u along the lines at angle θ = scan_angle + pass·rotation,
/// v = ẑ × u): with R_o = Φ/2 + overrun, lines sit at v_j = (j − (N−1)/2)·pitch, N = ⌈2 R_o/pitch⌉
/// (so every point with |v| ≤ R_o lies within pitch/2 of a line), and dwell points at
/// u_i = i·step for |u_i| ≤ U, U = R_o rounded up to whole steps (a square raster: every line
/// crosses the full aperture plus the overrun). Lines run serpentine: even lines toward +u, odd
/// lines toward −u. Each point: position on the surface (x, y, z(x, y)), outward normal, feed
/// direction = the surface tangent above ±u (±u projected vertically on the tangent plane), dwell, line, pass, and in_aperture (r ≤ Φ/2).
/// Throws std::invalid_argument on invalid options or an asphere that does not exist out to the
/// raster's corners.
Path rasterPath(const Asphere& part, const RasterOptions& options = {});

/// Σ dwell_s over the path [s]: the contact time of the whole run.
double processTime(const Path& path);

}  // namespace smoothsim::toolpath

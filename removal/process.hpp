#pragma once
// Process parameters of a smoothing run (DESIGN.md §4.4): Preston coefficient and the raster
// values (feed, pitch, step, passes) the planar test raster and the CLI build paths from.

#include <string>

namespace smoothsim::removal {

struct Tool;

/// Defaults inside the literature ranges of DESIGN.md §4.4 for the default Φ40 mm tool.
struct Process {
  /// Preston coefficient k_p [m²/N], [1e-15, 1e-10]. Literature 1e-13–1.6e-12 m²/N for glass
  /// under polyurethane/pitch with ceria slurry; 1e-12 is inside.
  double preston_m2_per_N = 1e-12;
  /// Feed speed along the raster lines [m/s], [0, 1]. 20 mm/s, typical robotic smoothing feed
  /// (the 0.1–1 m/s of the literature is the pad's relative speed, from the spindle).
  double feed_m_per_s = 20e-3;
  /// Raster line pitch [m], (0, pad diameter]. Literature 0.1–0.5 D; 8 mm = 0.2 × Φ40.
  double pitch_m = 8e-3;
  /// Dwell-point spacing along a line [m], (0, pitch]. 0.5 mm ≪ the 4 mm ripple period.
  double step_m = 0.5e-3;
  /// Number of raster passes, [1, 1000]. Literature 5–100; 10 by default.
  int passes = 10;
  /// Raster overrun beyond the part edge [m], [0, 2 D]. Default 20 mm = the pad radius.
  double overrun_m = 20e-3;

  /// Checks the ranges (pitch against tool.pad_diameter_m); names the field in *error.
  bool IsValid(const Tool& tool, std::string* error) const;
};

}  // namespace smoothsim::removal

#pragma once
// A smoothing path given point by point (issue 17 item 4): the dwell points of a CAM program or a
// dwell-time optimiser, in the part frame, run through the robot and the removal model like a
// generated pattern (smoothing_path.hpp). From each sample's (x, y):
//  - position and normal on the part's surface (asphere or plane); a given z must agree with the
//    surface height within z_tolerance_m (a path for another part is an error, not a silent
//    depth offset);
//  - feed direction: the surface tangent above the x–y direction from the previous to the next
//    sample of the same line (one-sided at the ends; a repeated point keeps the last direction);
//  - dwell: the sample's own dwell_s, else its spacing along the path / feed (half the distances
//    to its neighbours in the pass, over the sample's feed or the default feed), so a pass's
//    dwell sum is its length / feed as for the generated patterns;
//  - line: the sample's own, else path length within the pass in units of the pattern length
//    `line_length_m` (as the spiral and pseudo-random patterns count lines: lines_per_slice then
//    holds the surface over the same distance);
//  - in_aperture: r ≤ Φ/2; points outside are kept as overrun.
// Samples run in file order; passes must not decrease. The whole list may be repeated (repeat:
// the file is one pass, run `repeat` times).

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "toolpath/asphere.hpp"
#include "toolpath/path.hpp"

namespace smoothsim::toolpath {

struct PathSample {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  ///< on the part [m]
  std::optional<double> z_m;             ///< the surface height there, if the file gives it [m]
  std::optional<double> dwell_s;         ///< > 0 [s]; else from the feed
  std::optional<double> feed_m_per_s;    ///< > 0 [m/s]; else ImportedPathOptions::feed_m_per_s
  int pass = 0;                          ///< ≥ 0, non-decreasing along the samples
  std::optional<int> line;               ///< ≥ 0; else counted from the path length
};

struct ImportedPathOptions {
  double feed_m_per_s = 20e-3;   ///< feed of samples without dwell or feed [m/s], > 0
  int repeat = 1;                ///< the samples run this many times as passes 0..repeat−1 (the
                                 ///< samples must then all be pass 0), [1, 1000]
  double z_tolerance_m = 10e-6;  ///< largest |z − surface height| accepted [m], ≥ 0
  double line_length_m = 0.0;    ///< path length of one counted line [m], > 0 (2 R_o)
  double pitch_m = 0.0;          ///< Path::pitch_m (the figures' scale; not used to build)
};

/// A sample that cannot be used: its index in the list and why (the caller names its row).
class PathSampleError : public std::invalid_argument {
 public:
  PathSampleError(std::size_t index, const std::string& what)
      : std::invalid_argument(what), index_(index) {}
  [[nodiscard]] std::size_t index() const { return index_; }

 private:
  std::size_t index_;
};

/// The path over `part` (validated out to the farthest sample). Throws PathSampleError for a bad
/// sample, std::invalid_argument for an empty list, bad options or an asphere that does not
/// exist out to the samples.
Path importedPath(const Asphere& part, const std::vector<PathSample>& samples,
                  const ImportedPathOptions& options);

/// The same over a flat part (z = 0) of that diameter [m].
Path importedPlanarPath(double part_diameter_m, const std::vector<PathSample>& samples,
                        const ImportedPathOptions& options);

}  // namespace smoothsim::toolpath

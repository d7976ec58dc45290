#pragma once
// Circular and annular aperture masks (DESIGN.md §4.5: "80 % of full aperture" is a diameter
// fraction of the full aperture; Exp I evaluates Φ120 of Φ150).

#include "metrology/surface.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace smoothsim::metrology {

/// Geometric mask of the pixels whose centre lies within the annulus
/// inner_diameter_m/2 ≤ |p − centre| ≤ outer_diameter_m/2 (a disk when inner_diameter_m = 0).
/// Purely geometric: it is NOT combined with surface.valid. Only the grid geometry of `surface`
/// (shape, dx, dy, x0, y0) is used. Throws std::invalid_argument unless
/// 0 ≤ inner_diameter_m < outer_diameter_m (finite).
Mask annularMask(const Surface& surface, const Eigen::Vector2d& centre_m, double inner_diameter_m,
                 double outer_diameter_m);

/// annularMask with inner diameter 0: pixel centres with |p − centre| ≤ diameter_m/2.
Mask circularMask(const Surface& surface, const Eigen::Vector2d& centre_m, double diameter_m);

/// Centroid [m] of the valid pixel centres (unweighted). Throws std::invalid_argument if no pixel
/// is valid.
Eigen::Vector2d validCentroid(const Surface& surface);

/// Diameter [m] of the full aperture about `centre_m`: 2·max |p − centre| over valid pixel centres
/// plus one pixel pitch (dx+dy)/2, so that a disk of diameter D sampled on the grid reports ≈ D
/// (the outermost pixel centres lie half a pixel inside the edge). Throws if no pixel is valid.
double fullApertureDiameter(const Surface& surface, const Eigen::Vector2d& centre_m);

/// How to choose an aperture: size as an absolute diameter [m] or as a fraction of the full
/// aperture diameter (fullApertureDiameter about the chosen centre); centre at a given point or
/// at the centroid of the valid pixels. Use the named constructors.
struct ApertureSpec {
  enum class SizeKind {
    kDiameter,            ///< outer/inner are diameters [m]
    kFractionOfFull,      ///< outer/inner are fractions (0, 1] of the full-aperture diameter
  };
  SizeKind size_kind = SizeKind::kFractionOfFull;
  double outer = 1.0;   ///< outer diameter [m] or fraction, > 0
  double inner = 0.0;   ///< inner diameter [m] or fraction, 0 ≤ inner < outer (0 = disk)
  std::optional<Eigen::Vector2d> centre_m;  ///< centre [m]; nullopt = centroid of valid pixels

  static ApertureSpec diameter(double outer_diameter_m, double inner_diameter_m = 0.0);
  static ApertureSpec fraction(double outer_fraction, double inner_fraction = 0.0);

  /// True if sizes are finite and in range; else writes the reason to *error (if non-null).
  bool IsValid(std::string* error) const;
  /// One-line description, e.g. "circular, 80 % of full aperture, centred at valid centroid".
  [[nodiscard]] std::string describe() const;
};

/// An aperture resolved on one surface.
struct Aperture {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  ///< centre [m]
  double outer_diameter_m = 0.0;  ///< outer diameter [m]
  double inner_diameter_m = 0.0;  ///< inner diameter [m] (0 = disk)
  double full_diameter_m = 0.0;   ///< full-aperture diameter about centre_m [m]
  Mask mask;  ///< annularMask(...) AND surface.valid: the pixels statistics are taken over
};

/// Resolves `spec` on `surface` (centre, diameters, mask). Throws std::invalid_argument if the
/// spec is invalid or the surface has no valid pixel.
Aperture resolveAperture(const Surface& surface, const ApertureSpec& spec);

}  // namespace smoothsim::metrology

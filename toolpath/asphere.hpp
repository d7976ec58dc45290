#pragma once
// Rotationally symmetric even asphere (paper §4.2.1, DESIGN.md §4.3):
//   sag(r) = c r² / (1 + √(1 − (k+1) c² r²)) + Σ_{n≥2} A_2n r^2n,   c = 1/R.
// The paper's "c = 306.203" (Exp I, II) and "c = 152.26682266" (Exp III) are read as vertex radii
// of curvature R in mm. Part frame as in toolpath/path.hpp: origin at the vertex, z along the
// optical axis out of the material.

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace smoothsim::toolpath {

/// Which way the surface bends relative to the part frame's +z (out of the material). The paper
/// does not say; we default to concave (Exp II is a mirror blank) and keep it configurable.
enum class SurfaceSense {
  kConcave,  ///< z(r) = +sag(r): the surface rises toward the edge (mirror); default
  kConvex,   ///< z(r) = −sag(r): the surface falls toward the edge (lens top)
};

/// An even asphere with its clear aperture. Plain value; check it with validateAsphere().
struct Asphere {
  std::string name;                 ///< e.g. "exp_I"
  double vertex_radius_m = 0.0;     ///< vertex radius of curvature R > 0 [m]; c = 1/R
  double conic = 0.0;               ///< conic constant k (0 sphere, −1 paraboloid, < −1 hyperboloid)
  /// A_4, A_6, …: entry i multiplies r^(2i+4) [m^(−2i−3)] (the paper's sum starts at n = 2).
  std::vector<double> even_coefficients;
  double aperture_diameter_m = 0.0;  ///< clear aperture diameter of the part [m], > 0
  SurfaceSense sense = SurfaceSense::kConcave;
};

/// +1 for kConcave, −1 for kConvex: height(x, y) = sign · sag(r).
double senseSign(SurfaceSense sense);

/// Radius [m] at which 1 − (k+1) c² r² reaches 0 (the conic's edge, infinite slope);
/// +infinity when k ≤ −1 (paraboloid, hyperboloid: defined everywhere).
double maxConicRadius(const Asphere& asphere);

/// Throws std::invalid_argument unless R is finite and > 0, k and every A_2n finite, the aperture
/// finite and > 0, and 1 − (k+1) c² r² > 0 for every r ≤ required_radius_m (the message names the
/// radius where the root goes negative, the required radius, and `where`, e.g. the config key).
/// required_radius_m < 0 means the aperture radius.
void validateAsphere(const Asphere& asphere, double required_radius_m = -1.0,
                     std::string_view where = "asphere");

/// sag(r) [m] of the equation above (before the sense sign). Throws std::invalid_argument, naming
/// r, when 1 − (k+1) c² r² < 0.
double sag(const Asphere& asphere, double r_m);

/// d sag / dr [m/m] = c r / √(1 − (k+1) c² r²) + Σ 2n A_2n r^(2n−1). Throws like sag() (and at the
/// conic edge itself, where the slope is infinite).
double sagSlope(const Asphere& asphere, double r_m);

/// Surface height z(x, y) = sign · sag(√(x²+y²)) in the part frame [m].
double height(const Asphere& asphere, double x_m, double y_m);

/// The surface point (x, y, z(x, y)) in the part frame [m].
Eigen::Vector3d surfacePoint(const Asphere& asphere, double x_m, double y_m);

/// Unit outward normal (out of the material, n_z > 0) at (x, y): (−∂z/∂x, −∂z/∂y, 1)/‖·‖.
Eigen::Vector3d surfaceNormal(const Asphere& asphere, double x_m, double y_m);

/// Presets of the paper's three experiments, read as radii of curvature (DESIGN.md §4.3):
///   "I":   R = 306.203 mm,      k = 0, Φ150 mm
///   "II":  R = 306.203 mm,      k = 0, Φ140 mm (paper: "consistent with Experiment I")
///   "III": R = 152.26682266 mm, k = 0, Φ80 mm
/// No A_2n are given in our copy of the paper (zero). Sense: kConcave. Accepts "I"/"1", "II"/"2",
/// "III"/"3"; anything else throws std::invalid_argument listing the known names.
Asphere experimentAsphere(std::string_view experiment);

}  // namespace smoothsim::toolpath

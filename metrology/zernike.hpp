#pragma once
// Fringe (University of Arizona) Zernike polynomials Z1..Z37 on a unit disk and their
// least-squares fit over masked pixels.
//
// Fringe ordering: groups g = (n + |m|)/2 = 0..6, inside a group |m| descending, cosine term
// before sine term; Z37 is the n = 12 spherical term. Examples: Z1 = 1, Z2 = ρ cos θ, Z3 = ρ sin θ,
// Z4 = 2ρ² − 1, Z5 = ρ² cos 2θ, Z6 = ρ² sin 2θ, Z7 = (3ρ³ − 2ρ) cos θ, Z8 = (3ρ³ − 2ρ) sin θ,
// Z9 = 6ρ⁴ − 6ρ² + 1, …, Z37 = R_12^0(ρ). Not normalised: every term reaches ±1 on the rim, so a
// coefficient is the term's edge amplitude in metres.
// Angles: ρ = |p − c|/R, θ = atan2(y − yc, x − xc) with x along columns and y along rows
// (increasing index) of the Surface.

#include "metrology/surface.hpp"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace smoothsim::metrology {

inline constexpr int kFringeTermCount = 37;

/// Radial order n ≥ 0 and signed azimuthal order m (m > 0: cos mθ, m < 0: sin |m|θ, m = 0).
struct ZernikeOrder {
  int n = 0;
  int m = 0;
};

/// (n, m) of Fringe index j ∈ [1, 37]; throws std::invalid_argument outside.
ZernikeOrder fringeOrder(int j);

/// Z_j(ρ, θ) for Fringe index j ∈ [1, 37]. Defined for any ρ ≥ 0 (a polynomial).
double fringeZernike(int j, double rho, double theta_rad);

/// The disk the polynomials are defined on: centre [m] and radius [m] (ρ = 1 on the rim).
struct UnitDisk {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 1.0;
};

/// All 37 Fringe terms for `count` points: values(i, j−1) = Z_j at point i. x_m, y_m have `count`
/// entries.
Eigen::MatrixXd fringeZernikeBasis(const UnitDisk& disk, std::span<const double> x_m,
                                   std::span<const double> y_m, int max_term = kFringeTermCount);

/// Result of a least-squares Zernike fit.
struct ZernikeFit {
  std::vector<int> terms;          ///< Fringe indices fitted, in the order given
  Eigen::VectorXd coefficients_m;  ///< coefficient of each term [m], same order as terms
  UnitDisk disk;                   ///< the unit disk used
  Eigen::Index n_used = 0;         ///< pixels in the fit
  Eigen::Index rank = 0;           ///< numerical rank of the normal matrix (< terms.size(): ill-posed)
  double residual_rms_m = 0.0;     ///< std about the mean of (z − fit) over the fitted pixels [m]
  double fit_pv_m = 0.0;           ///< max − min of the fitted polynomial over the fitted pixels [m]
};

/// Least-squares fit of the Fringe terms `terms` (each in [1, 37], no duplicates) to
/// surface.height_m over the pixels where mask AND surface.valid. Normal equations accumulated
/// over the pixels (no n_pixels × n_terms matrix), solved by a complete orthogonal decomposition;
/// a rank-deficient set gives the minimum-norm solution and rank < terms.size().
/// Pixels outside the disk (ρ > 1) are used as they are (the polynomials extend smoothly).
/// Throws std::invalid_argument on bad terms, mask shape mismatch, radius ≤ 0, or fewer used pixels
/// than terms.
ZernikeFit fitZernike(const Surface& surface, const Mask& mask, const UnitDisk& disk,
                      std::span<const int> terms);

/// Σ_k c_k Z_{terms[k]} evaluated at every pixel centre of `geometry`'s grid (heights ignored) [m].
Grid evaluateZernike(const Surface& geometry, const UnitDisk& disk, std::span<const int> terms,
                     const Eigen::Ref<const Eigen::VectorXd>& coefficients_m);

/// evaluateZernike of a fit's own terms and coefficients.
Grid evaluateZernike(const Surface& geometry, const ZernikeFit& fit);

/// The Fringe indices 1..37.
std::vector<int> allFringeTerms();

}  // namespace smoothsim::metrology

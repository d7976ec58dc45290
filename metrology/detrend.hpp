#pragma once
// Removal of low-order terms (piston, tilt, power, any Fringe Zernike term) by least squares over
// the valid pixels (DESIGN.md §4.5, first step of the evaluation).

#include "metrology/surface.hpp"
#include "metrology/zernike.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smoothsim::metrology {

/// Fringe indices for a comma-separated list of term names: "piston" → 1, "tilt" → 2, 3,
/// "power" (alias "defocus") → 4, "astigmatism" → 5, 6, "coma" → 7, 8, "spherical" → 9, or a
/// number "z<j>"/"<j>" with j ∈ [1, 37]. Whitespace around names is ignored; duplicates are
/// removed; order follows the Fringe index. An empty list (or "none") gives no terms.
/// Throws std::invalid_argument naming an unknown entry and listing the accepted names.
std::vector<int> fringeTermsByName(std::string_view comma_separated_names);

/// Short names of Fringe terms (inverse of fringeTermsByName where a name exists), e.g.
/// {1,2,3,4} → "piston,tilt,power"; other indices as "z<j>".
std::string fringeTermNames(std::span<const int> terms);

/// The default unit disk for detrending a surface: centre = centroid of the valid pixels,
/// radius = max distance from it to a valid pixel centre (so ρ ≤ 1 on every valid pixel).
/// Throws std::invalid_argument if no pixel is valid.
UnitDisk validPixelDisk(const Surface& surface);

/// A surface with fitted terms removed, and the fit.
struct DetrendResult {
  Surface surface;  ///< input minus the fitted terms at valid pixels; invalid pixels set to 0
  ZernikeFit fit;   ///< the removed terms and their coefficients [m]
};

/// Removes the Fringe terms `terms` fitted by least squares over the valid pixels (fitZernike with
/// mask = surface.valid). Piston + tilt + power (Z1..Z4) span {1, x, y, x² + y²}, so they remove an
/// exact plane plus a rotationally symmetric paraboloid. `disk` defaults to validPixelDisk.
/// Idempotent: detrending the result again fits coefficients ~0 and changes nothing (to rounding).
/// An empty `terms` returns the input (invalid pixels zeroed) with an empty fit.
DetrendResult detrend(const Surface& surface, std::span<const int> terms,
                      const std::optional<UnitDisk>& disk = std::nullopt);

}  // namespace smoothsim::metrology

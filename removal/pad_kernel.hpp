#pragma once
// The pad footprint sampled on the metrology grid: contact weight χ and velocity-weighted
// weight K = χ·v_rel (DESIGN.md §4.4). Both engines use the same images, so they share one
// discretisation and differ only in how they order the removal.

#include <Eigen/Core>

#include "metrology/surface.hpp"
#include "removal/tool.hpp"

namespace smoothsim::removal {

/// Images of size (2·half_y+1) × (2·half_x+1), centre pixel (half_y, half_x) = pad centre.
/// ρ = ((ix − half_x)·dx, (iy − half_y)·dy) is the offset from the pad (orbit) centre [m].
///
/// Contact weight χ(ρ): 1 inside the pad radius R, anti-aliased over one pixel at the rim
/// (clamp((R − |ρ|)/h + ½, 0, 1), h = √(dx·dy)); ×exp(−|ρ|²/2σ²) for the Gaussian profile.
/// Relative speed: the pad material at ρ' = ρ − e·u(φ) from the pad centre moves relative to the
/// part with v = v_feed + Ω ẑ×(e·u(φ)) + ω ẑ×ρ' (spin ω, orbit radius e and speed Ω).
/// Time averages (documented choice): |v| is averaged over the direction of the feed relative to
/// the pad (32 directions: over one spindle revolution a material point sees the feed at every
/// angle to the spin velocity), and, with an orbit, χ and χ·|v| over 16 orbit phases (the orbit
/// period is short against the dwell). The kernels are then point-symmetric and the same for
/// every feed direction; the footprint integral ∫K dA, hence the removed volume, is unchanged
/// by the averaging, only the ±v_feed/(ωρ) left/right asymmetry of a single pass is dropped.
struct PadKernel {
  metrology::Grid weight;          ///< χ [-]
  metrology::Grid speed_weight;    ///< K = ⟨χ·|v|⟩ [m/s]
  metrology::Grid speed_weight_x;  ///< ρ_x·K [m²/s] (tilt lever arm)
  metrology::Grid speed_weight_y;  ///< ρ_y·K [m²/s]
  metrology::Grid weight_x;        ///< ρ_x·χ [m] (contact centroid)
  metrology::Grid weight_y;        ///< ρ_y·χ [m]
  Eigen::Index half_x = 0;
  Eigen::Index half_y = 0;
  double dx_m = 0.0;
  double dy_m = 0.0;
  double area_m2 = 0.0;             ///< Σχ·dx·dy: the discrete pad contact area [m²]
  double mean_speed_m_per_s = 0.0;  ///< v̄ = ΣK/Σχ: footprint-mean relative speed [m/s]
  double reach_m = 0.0;             ///< R + e: the largest |ρ| with χ > 0 (plus the rim pixel)
  double feed_speed_m_per_s = 0.0;
};

/// Samples the kernels of `tool` (assumed IsValid) at spacing dx, dy [m] for the feed speed
/// [m/s] (≥ 0). Throws std::invalid_argument if dx or dy is not positive or is coarser than the
/// pad radius / 4, or the feed speed is negative.
PadKernel makePadKernel(const Tool& tool, double feed_speed_m_per_s, double dx_m, double dy_m);

}  // namespace smoothsim::removal

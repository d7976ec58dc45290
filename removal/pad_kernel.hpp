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
/// With an orbit both χ and χ·|v| are averaged over 16 equally spaced orbit phases φ (the orbit
/// period is short against the dwell, so the material sees the phase average); without an orbit
/// v = v_feed + ω ẑ×ρ exactly (no averaging is needed: a material point at fixed ρ sees a fixed
/// pad velocity). The feed makes K asymmetric; the engines keep one kernel per feed direction.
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
  Eigen::Vector2d feed_velocity_m_per_s = Eigen::Vector2d::Zero();
};

/// Samples the kernels of `tool` (assumed IsValid) at spacing dx, dy [m] for the feed velocity
/// (x, y) [m/s]. Throws std::invalid_argument if dx or dy is not positive or is coarser than the
/// pad radius / 4.
PadKernel makePadKernel(const Tool& tool, const Eigen::Vector2d& feed_velocity_m_per_s,
                        double dx_m, double dy_m);

}  // namespace smoothsim::removal

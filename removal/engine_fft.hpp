#pragma once
// Engine B, the fast default: cuts each pass into slices (EngineOptions::lines_per_slice raster
// lines, at most max_points_per_slice points), holds the surface fixed within a slice, and
// evaluates the slice's removal as FFT convolutions (plans reused):
//   R = k_p·valid·[ D_w ⊛ K + D_gx ⊛ (ρ_x K) + D_gy ⊛ (ρ_y K) + k_w·h_u·(D_t ⊛ K) ] + C,
// with D_* the bilinearly splatted dwell distributions of the slice (D_t = dwell time, D_w =
// dwell × (F/A_c − k_w⟨h_u⟩_pad − g·r̄ + c + corner lever), D_g = dwell × tilt gradient), K the
// pad kernel, and A_c, ⟨h_u⟩_pad, r̄ from FFT correlations of the valid map and h_u with χ
// sampled at the pad centres. h_u = T ⊛ h is filtered on the whole canvas; the convolutions
// run on an FFT box around the slice's footprint region only (the removal is local to it).
// Partial contact (simulate.hpp: p = max(0, q + c)) is exact, not linearised: a lower bound of
// q per 8×8-pixel tile (tile minimum of h_u, tilt lever) proves full contact (c = 0) without
// touching the pixels; otherwise the offset c is solved by Newton on the low-pressure tail of
// the footprint (the tiles whose bound is below −c) and C adds back −k_p·dt·(q + c)·K on the
// lifted pixels. Same inputs and outputs as simulate(); differs from engine A only by holding
// the surface within a slice (and by FFT rounding).

#include "removal/simulate.hpp"

namespace smoothsim::removal {

SimulationResult simulateFft(const SimulationOptions& options,
                             const metrology::Surface& initial_surface,
                             const toolpath::Path& path,
                             std::span<const toolpath::PathError> errors = {},
                             const PassCallback& callback = {});

}  // namespace smoothsim::removal

#pragma once
// Engine B, the fast default: cuts each pass into slices (EngineOptions::lines_per_slice raster
// lines, at most max_points_per_slice points), holds the surface fixed within a slice, and
// evaluates the slice's removal as FFT convolutions on the padded canvas (plans reused):
//   R = k_p·valid·[ D_w ⊛ K + D_gx ⊛ (ρ_x K) + D_gy ⊛ (ρ_y K) + k_w·h_u·(D_t ⊛ K) ],
// with D_* the bilinearly splatted dwell distributions of the slice (D_t = dwell time, D_w =
// dwell × (F/A_c − k_w⟨h_u⟩_pad − g·r̄ + corner lever), D_g = dwell × tilt gradient), one kernel
// K per feed direction, and A_c, ⟨h_u⟩_pad, r̄ from FFT correlations of the valid map and h_u
// with χ sampled at the pad centres. This is the full-contact pressure of simulate.hpp, linear
// in the surface. Points where a conservative bound (minimum of h_u over the pad's box, tilt
// lever) cannot rule out p < 0 are solved by the exact footprint routine of engine A on the
// held surface. Same inputs and outputs as simulate(); differs from engine A only by holding
// the surface within a slice.

#include "removal/simulate.hpp"

namespace smoothsim::removal {

SimulationResult simulateFft(const SimulationOptions& options,
                             const metrology::Surface& initial_surface,
                             const toolpath::Path& path,
                             std::span<const toolpath::PathError> errors = {},
                             const PassCallback& callback = {});

}  // namespace smoothsim::removal

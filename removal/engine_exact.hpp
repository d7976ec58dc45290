#pragma once
// Engine A, the reference: visits the dwell points in path order on the evolving surface; at
// each one it recomputes the part of the current surface the plate does not follow (h_u, one
// FFT pair on the canvas), solves the pad pressure on the footprint (p ≥ 0 with force balance)
// and removes (Preston). Slow (2 canvas FFTs per dwell point) and exact for the model of
// simulate.hpp. Same inputs and outputs as simulate().

#include "removal/simulate.hpp"

namespace smoothsim::removal {

SimulationResult simulateExact(const SimulationOptions& options,
                               const metrology::Surface& initial_surface,
                               const toolpath::Path& path,
                               std::span<const toolpath::PathError> errors = {},
                               const PassCallback& callback = {});

}  // namespace smoothsim::removal

#pragma once
// The paper's metrology (DESIGN.md §4.5, paper §4.2): the one definition of how a surface is
// evaluated, shared by `experiment run` (every group's initial and final surface) and `measure`.

#include <array>
#include <optional>

#include "metrology/evaluate.hpp"

namespace smoothsim::experiments {

/// Piston and tilt removed by least squares over the valid pixels → brick-wall FFT band-pass
/// keeping wavelengths band_mm = {low, high} [mm] (paper: 1–10 mm; nullopt: no filter) →
/// statistics inside `aperture`, no PVr; a 1-D PSD of `psd_source` with `psd` (the window stays
/// the caller's: the experiment report takes the band-passed surface with no window, `measure`
/// the detrended one with a Hann window by default).
metrology::EvaluateOptions paperMetrology(const std::optional<std::array<double, 2>>& band_mm,
                                          const metrology::ApertureSpec& aperture,
                                          metrology::PsdSource psd_source,
                                          const metrology::PsdOptions& psd);

}  // namespace smoothsim::experiments

#include "experiments/lib/paper_metrology.hpp"

namespace smoothsim::experiments {

metrology::EvaluateOptions paperMetrology(const std::optional<std::array<double, 2>>& band_mm,
                                          const metrology::ApertureSpec& aperture,
                                          metrology::PsdSource psd_source,
                                          const metrology::PsdOptions& psd) {
  metrology::EvaluateOptions eo;
  eo.remove_terms = {1, 2, 3};
  eo.bandpass = std::nullopt;
  if (band_mm) {
    metrology::BandpassOptions bp;
    bp.low_wavelength_m = (*band_mm)[0] * 1e-3;
    bp.high_wavelength_m = (*band_mm)[1] * 1e-3;
    eo.bandpass = bp;
  }
  eo.aperture = aperture;
  eo.compute_pvr = false;
  eo.psd_source = psd_source;
  eo.psd = psd;
  return eo;
}

}  // namespace smoothsim::experiments

#pragma once
// The paper's evaluation pipeline in one call (DESIGN.md §4.5), used by `smoothsim measure` and the
// experiments: remove terms over the valid pixels → FFT band-pass → statistics (PV, rms, mean, PVr)
// inside the aperture → optional PSD. The conventions travel with the result so outputs state them.

#include "metrology/aperture.hpp"
#include "metrology/bandpass.hpp"
#include "metrology/detrend.hpp"
#include "metrology/psd.hpp"
#include "metrology/statistics.hpp"
#include "metrology/surface.hpp"
#include "metrology/zernike.hpp"

#include <optional>
#include <string>
#include <vector>

namespace smoothsim::metrology {

/// Which surface the optional PSD is computed from (inside the aperture: pixels outside it are
/// treated as invalid, see psd.hpp).
enum class PsdSource {
  kNone,                 ///< no PSD
  kDetrendedInAperture,  ///< after term removal, before the band-pass
  kEvaluated,            ///< the band-passed surface (only the band survives)
};

struct EvaluateOptions {
  /// Fringe indices removed by least squares over all valid pixels before filtering
  /// (paper: piston and tilt; fringeTermsByName("piston,tilt,power") adds power).
  std::vector<int> remove_terms = {1, 2, 3};
  /// Band-pass applied after the removal; nullopt = no filter (paper: 1–10 mm, the default).
  std::optional<BandpassOptions> bandpass = BandpassOptions{};
  /// Aperture of the statistics (paper Exp I: 0.8 of the full aperture).
  ApertureSpec aperture = ApertureSpec::fraction(1.0);
  bool compute_pvr = true;                       ///< PVr needs a 37-term fit (the slowest step)
  PsdSource psd_source = PsdSource::kNone;       ///< optional 1-D PSD
  PsdOptions psd;                                ///< settings of that PSD

  /// Checks terms in [1, 37], band-pass options, aperture spec; else the reason in *error.
  bool IsValid(std::string* error) const;
};

/// Human-readable statements of every convention used, for outputs (JSON/HTML/CSV headers).
struct Conventions {
  std::string removed;   ///< e.g. "piston,tilt removed by least squares over all valid pixels"
  std::string filter;    ///< BandpassOptions::describe(), or "no filter"
  std::string aperture;  ///< ApertureSpec::describe() and the resolved diameters
  std::string pv;        ///< "PV = max − min over the aperture pixels"
  std::string rms;       ///< "rms = standard deviation about the mean (population) over …"
  std::string pvr;       ///< "PVr = PV of the 37-term Fringe Zernike fit + 3·rms residual …"
  std::string psd;       ///< PsdOptions::describe() and the source, or "no PSD"
  std::string units;     ///< "SI: heights m, lengths m, frequencies cycles/m, PSD m²·m"
};

struct Evaluation {
  DetrendResult detrended;        ///< after term removal (valid = input valid)
  Surface evaluated;              ///< band-passed (or detrended if no filter); valid = input valid
  Aperture aperture;              ///< resolved on the input; mask = statistics pixels
  Statistics statistics;          ///< over aperture.mask of `evaluated`
  std::optional<PvrResult> pvr;   ///< over aperture.mask, unit disk = aperture outer circle
  std::optional<Psd1d> psd;       ///< if requested
  Conventions conventions;
};

/// Runs the pipeline. Throws std::invalid_argument on invalid options (naming the field) or an
/// empty aperture.
Evaluation evaluate(const Surface& surface, const EvaluateOptions& options);

/// The surface restricted to a mask: same heights, valid = surface.valid AND mask, heights at the
/// newly invalid pixels set to 0. Throws std::invalid_argument on shape mismatch.
Surface restrictToMask(const Surface& surface, const Mask& mask);

}  // namespace smoothsim::metrology

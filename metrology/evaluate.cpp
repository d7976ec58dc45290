#include "metrology/evaluate.hpp"

#include <sstream>
#include <stdexcept>

namespace smoothsim::metrology {

bool EvaluateOptions::IsValid(std::string* error) const {
  std::string reason;
  for (int j : remove_terms) {
    if (j < 1 || j > kFringeTermCount) {
      reason = "remove_terms contains " + std::to_string(j) + ", expected Fringe indices 1..37";
      break;
    }
  }
  if (reason.empty() && bandpass && !bandpass->IsValid(&reason)) reason = "bandpass: " + reason;
  if (reason.empty() && !aperture.IsValid(&reason)) reason = "aperture: " + reason;
  if (reason.empty()) return true;
  if (error) *error = reason;
  return false;
}

Surface restrictToMask(const Surface& surface, const Mask& mask) {
  if (mask.rows() != surface.ny() || mask.cols() != surface.nx()) {
    throw std::invalid_argument("restrictToMask: mask is " + std::to_string(mask.rows()) + " x " +
                                std::to_string(mask.cols()) + ", surface is " +
                                std::to_string(surface.ny()) + " x " +
                                std::to_string(surface.nx()));
  }
  Surface out = surface;
  out.valid = surface.valid && mask;
  out.height_m = out.valid.select(surface.height_m, 0.0);
  return out;
}

Evaluation evaluate(const Surface& surface, const EvaluateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("evaluate: " + error);
  Evaluation e;
  e.detrended = detrend(surface, options.remove_terms);
  e.evaluated = options.bandpass ? bandpass(e.detrended.surface, *options.bandpass)
                                 : e.detrended.surface;
  e.aperture = resolveAperture(surface, options.aperture);
  if (e.aperture.mask.count() == 0) {
    throw std::invalid_argument("evaluate: the aperture (" + options.aperture.describe() +
                                ") contains no valid pixel");
  }
  e.statistics = statistics(e.evaluated, e.aperture.mask);
  if (options.compute_pvr) {
    const UnitDisk disk{e.aperture.centre_m, 0.5 * e.aperture.outer_diameter_m};
    e.pvr = pvr(e.evaluated, e.aperture.mask, disk);
  }
  if (options.psd_source != PsdSource::kNone) {
    const Surface& source = options.psd_source == PsdSource::kEvaluated ? e.evaluated
                                                                        : e.detrended.surface;
    e.psd = Psd1dEngine(source.ny(), source.nx(), options.psd).compute(source, e.aperture.mask);
  }

  Conventions& c = e.conventions;
  c.removed = options.remove_terms.empty()
                  ? std::string("nothing removed")
                  : fringeTermNames(options.remove_terms) +
                        " (Fringe Zernike) removed by least squares over all valid pixels, unit "
                        "disk at the valid centroid through the farthest valid pixel";
  c.filter = options.bandpass ? options.bandpass->describe() : std::string("no filter");
  std::ostringstream ap;
  ap << options.aperture.describe() << ": outer diameter " << e.aperture.outer_diameter_m * 1e3
     << " mm";
  if (e.aperture.inner_diameter_m > 0.0) ap << ", inner " << e.aperture.inner_diameter_m * 1e3 << " mm";
  ap << " (full aperture " << e.aperture.full_diameter_m * 1e3 << " mm), centre ("
     << e.aperture.centre_m.x() * 1e3 << ", " << e.aperture.centre_m.y() * 1e3 << ") mm; "
     << "a pixel is inside when its centre is within the circle (annulus)";
  c.aperture = ap.str();
  c.pv = "PV = max - min over the valid pixels inside the aperture";
  c.rms = "rms = standard deviation about the mean (population, 1/N) over the valid pixels "
          "inside the aperture";
  c.pvr = options.compute_pvr
              ? std::string("PVr = PV of the 37-term Fringe Zernike fit + 3 rms of the fit "
                            "residual, over the aperture, unit disk = aperture outer circle")
              : std::string("PVr not computed");
  c.psd = options.psd_source == PsdSource::kNone
              ? std::string("no PSD")
              : options.psd.describe() + "; of the " +
                    (options.psd_source == PsdSource::kEvaluated ? "band-passed"
                                                                 : "detrended (unfiltered)") +
                    " surface inside the aperture";
  c.units = "SI: heights and lengths m, frequencies cycles/m, 1-D PSD m^2 m, 2-D PSD m^2 m^2";
  return e;
}

}  // namespace smoothsim::metrology

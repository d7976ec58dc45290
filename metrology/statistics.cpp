#include "metrology/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace smoothsim::metrology {
namespace {

void checkShape(const Surface& surface, const Mask& mask, const char* where) {
  if (mask.rows() != surface.ny() || mask.cols() != surface.nx() ||
      surface.valid.rows() != surface.ny() || surface.valid.cols() != surface.nx()) {
    throw std::invalid_argument(std::string(where) + ": mask is " + std::to_string(mask.rows()) +
                                " x " + std::to_string(mask.cols()) + ", surface is " +
                                std::to_string(surface.ny()) + " x " +
                                std::to_string(surface.nx()));
  }
}

}  // namespace

Statistics statistics(const Surface& surface, const Mask& mask) {
  checkShape(surface, mask, "statistics");
  // Two passes over the data: sum, min, max; then Σ(z − mean)² (exact for large offsets).
  Statistics s;
  double sum = 0.0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  const Eigen::Index n_pixels = surface.height_m.size();
  const double* z = surface.height_m.data();
  const bool* m = mask.data();
  const bool* v = surface.valid.data();
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < n_pixels; ++i) {
    if (!(m[i] && v[i])) continue;
    sum += z[i];
    lo = std::min(lo, z[i]);
    hi = std::max(hi, z[i]);
    ++n;
  }
  if (n == 0) throw std::invalid_argument("statistics: no pixel is both in the mask and valid");
  const double mean = sum / static_cast<double>(n);
  double ss = 0.0;
  double sd = 0.0;
  for (Eigen::Index i = 0; i < n_pixels; ++i) {
    if (!(m[i] && v[i])) continue;
    const double d = z[i] - mean;
    ss += d * d;
    sd += d;
  }
  s.n_valid = n;
  // Corrected two-pass formula: the Σd term removes the rounding of the mean.
  const double nd = static_cast<double>(n);
  s.mean_m = mean;
  s.rms_m = std::sqrt(std::max(0.0, (ss - sd * sd / nd) / nd));
  s.min_m = lo;
  s.max_m = hi;
  s.pv_m = hi - lo;
  return s;
}

Statistics statistics(const Surface& surface) { return statistics(surface, surface.valid); }

PvrResult pvr(const Surface& surface, const Mask& mask, const UnitDisk& disk) {
  checkShape(surface, mask, "pvr");
  PvrResult result;
  const std::vector<int> terms = allFringeTerms();
  result.fit = fitZernike(surface, mask, disk, terms);
  result.fit_pv_m = result.fit.fit_pv_m;
  result.residual_rms_m = result.fit.residual_rms_m;
  result.pvr_m = result.fit_pv_m + 3.0 * result.residual_rms_m;
  return result;
}

}  // namespace smoothsim::metrology

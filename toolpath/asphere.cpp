#include "toolpath/asphere.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::toolpath {
namespace {

// 1 − (k+1) c² r², the radicand of the conic term.
double radicand(const Asphere& a, double r) {
  const double c = 1.0 / a.vertex_radius_m;
  return 1.0 - (a.conic + 1.0) * c * c * r * r;
}

[[noreturn]] void throwOutside(const Asphere& a, double r, std::string_view where) {
  throw std::invalid_argument(fmt::format(
      "{} '{}': 1 - (k+1) c^2 r^2 < 0 at r = {:.6g} mm (the conic with R = {:.9g} mm, k = {:.6g} "
      "exists only for r < {:.6g} mm)",
      where, a.name, r * 1e3, a.vertex_radius_m * 1e3, a.conic, maxConicRadius(a) * 1e3));
}

}  // namespace

double senseSign(SurfaceSense sense) { return sense == SurfaceSense::kConcave ? 1.0 : -1.0; }

double maxConicRadius(const Asphere& a) {
  if (a.conic <= -1.0) return std::numeric_limits<double>::infinity();
  return a.vertex_radius_m / std::sqrt(a.conic + 1.0);
}

void validateAsphere(const Asphere& a, double required_radius_m, std::string_view where) {
  if (!std::isfinite(a.vertex_radius_m) || a.vertex_radius_m <= 0.0) {
    throw std::invalid_argument(fmt::format(
        "{} '{}': vertex radius R = {} m, expected finite and > 0", where, a.name,
        a.vertex_radius_m));
  }
  if (!std::isfinite(a.conic)) {
    throw std::invalid_argument(
        fmt::format("{} '{}': conic constant k = {}, expected finite", where, a.name, a.conic));
  }
  for (std::size_t i = 0; i < a.even_coefficients.size(); ++i) {
    if (!std::isfinite(a.even_coefficients[i])) {
      throw std::invalid_argument(fmt::format("{} '{}': A_{} = {}, expected finite", where, a.name,
                                              2 * i + 4, a.even_coefficients[i]));
    }
  }
  if (!std::isfinite(a.aperture_diameter_m) || a.aperture_diameter_m <= 0.0) {
    throw std::invalid_argument(fmt::format("{} '{}': aperture diameter = {} m, expected > 0",
                                            where, a.name, a.aperture_diameter_m));
  }
  const double r_required = required_radius_m < 0.0 ? 0.5 * a.aperture_diameter_m
                                                      : required_radius_m;
  const double r_edge = maxConicRadius(a);
  if (r_required >= r_edge) {
    throw std::invalid_argument(fmt::format(
        "{} '{}': 1 - (k+1) c^2 r^2 becomes negative beyond r = {:.6g} mm (R = {:.9g} mm, "
        "k = {:.6g}), but the surface is needed up to r = {:.6g} mm (aperture radius {:.6g} mm "
        "plus any overrun)",
        where, a.name, r_edge * 1e3, a.vertex_radius_m * 1e3, a.conic, r_required * 1e3,
        0.5 * a.aperture_diameter_m * 1e3));
  }
}

double sag(const Asphere& a, double r) {
  const double root2 = radicand(a, r);
  if (root2 < 0.0) throwOutside(a, r, "sag");
  const double c = 1.0 / a.vertex_radius_m;
  double z = c * r * r / (1.0 + std::sqrt(root2));
  // Horner in r²: Σ A_{2i+4} r^{2i+4} = r⁴ (A4 + r² (A6 + …)).
  const double r2 = r * r;
  double poly = 0.0;
  for (auto it = a.even_coefficients.rbegin(); it != a.even_coefficients.rend(); ++it) {
    poly = poly * r2 + *it;
  }
  z += poly * r2 * r2;
  return z;
}

double sagSlope(const Asphere& a, double r) {
  const double root2 = radicand(a, r);
  if (root2 <= 0.0) throwOutside(a, r, "sagSlope");
  const double c = 1.0 / a.vertex_radius_m;
  double dz = c * r / std::sqrt(root2);
  double r_power = r * r * r;  // r^(2n−1) for n = 2
  for (std::size_t i = 0; i < a.even_coefficients.size(); ++i) {
    dz += static_cast<double>(2 * i + 4) * a.even_coefficients[i] * r_power;
    r_power *= r * r;
  }
  return dz;
}

double height(const Asphere& a, double x, double y) {
  return senseSign(a.sense) * sag(a, std::hypot(x, y));
}

Eigen::Vector3d surfacePoint(const Asphere& a, double x, double y) {
  return {x, y, height(a, x, y)};
}

Eigen::Vector3d surfaceNormal(const Asphere& a, double x, double y) {
  const double r = std::hypot(x, y);
  if (r == 0.0) return Eigen::Vector3d::UnitZ();
  // ∂z/∂x = sign · sag'(r) · x/r (and likewise for y).
  const double dz_dr = senseSign(a.sense) * sagSlope(a, r);
  return Eigen::Vector3d(-dz_dr * x / r, -dz_dr * y / r, 1.0).normalized();
}

Asphere experimentAsphere(std::string_view experiment) {
  Asphere a;
  a.conic = 0.0;
  a.sense = SurfaceSense::kConcave;
  if (experiment == "I" || experiment == "1") {
    a.name = "exp_I";
    a.vertex_radius_m = 306.203e-3;
    a.aperture_diameter_m = 150e-3;
  } else if (experiment == "II" || experiment == "2") {
    a.name = "exp_II";
    a.vertex_radius_m = 306.203e-3;
    a.aperture_diameter_m = 140e-3;
  } else if (experiment == "III" || experiment == "3") {
    a.name = "exp_III";
    a.vertex_radius_m = 152.26682266e-3;
    a.aperture_diameter_m = 80e-3;
  } else {
    throw std::invalid_argument(fmt::format(
        "experiment '{}' is unknown; expected one of I, II, III (or 1, 2, 3)", experiment));
  }
  return a;
}

}  // namespace smoothsim::toolpath

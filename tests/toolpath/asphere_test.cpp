#include "toolpath/asphere.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using smoothsim::toolpath::Asphere;
using smoothsim::toolpath::SurfaceSense;
namespace tp = smoothsim::toolpath;

namespace {

Asphere sphere(double radius_m, double aperture_m, SurfaceSense sense) {
  Asphere a;
  a.name = "test_sphere";
  a.vertex_radius_m = radius_m;
  a.aperture_diameter_m = aperture_m;
  a.sense = sense;
  return a;
}

}  // namespace

TEST_CASE("sphere sag and normal match the closed form", "[asphere]") {
  for (const SurfaceSense sense : {SurfaceSense::kConcave, SurfaceSense::kConvex}) {
    const double R = 306.203e-3;
    const Asphere a = sphere(R, 150e-3, sense);
    REQUIRE_NOTHROW(tp::validateAsphere(a));
    const double s = tp::senseSign(sense);
    // Centre of curvature: on the axis, R above the vertex (concave) or below it (convex).
    const Eigen::Vector3d centre(0.0, 0.0, s * R);
    for (double x = -0.075; x <= 0.075; x += 0.0125) {
      for (double y = -0.05; y <= 0.05; y += 0.025) {
        const double r = std::hypot(x, y);
        const double closed = R - std::sqrt(R * R - r * r);
        CHECK(tp::sag(a, r) == Approx(closed).margin(1e-15));
        const Eigen::Vector3d p = tp::surfacePoint(a, x, y);
        CHECK((p - centre).norm() == Approx(R).epsilon(1e-13));
        // Outward normal (out of the material): toward the centre for concave, away for convex.
        const Eigen::Vector3d n_closed = s * (centre - p).normalized();
        const Eigen::Vector3d n = tp::surfaceNormal(a, x, y);
        CHECK((n - n_closed).norm() < 1e-12);
        CHECK(n.z() > 0.0);
      }
    }
  }
}

TEST_CASE("normal equals the normalised finite-difference gradient of the height", "[asphere]") {
  Asphere a = sphere(0.12, 0.08, SurfaceSense::kConvex);
  a.conic = -0.7;
  a.even_coefficients = {2.0e2, -1.5e4};
  const double h = 1e-6;
  for (double x = -0.04; x <= 0.04; x += 0.01) {
    for (double y = -0.03; y <= 0.03; y += 0.015) {
      const double zx = (tp::height(a, x + h, y) - tp::height(a, x - h, y)) / (2 * h);
      const double zy = (tp::height(a, x, y + h) - tp::height(a, x, y - h)) / (2 * h);
      const Eigen::Vector3d n_fd = Eigen::Vector3d(-zx, -zy, 1.0).normalized();
      CHECK((tp::surfaceNormal(a, x, y) - n_fd).norm() < 1e-8);
      const double r = std::hypot(x, y);
      const double slope_fd = (tp::sag(a, r + h) - tp::sag(a, r - h)) / (2 * h);
      CHECK(tp::sagSlope(a, r) == Approx(slope_fd).epsilon(1e-7).margin(1e-10));
    }
  }
}

TEST_CASE("conic and A_2n terms match hand values", "[asphere]") {
  // Hand values (40-digit decimal arithmetic of the equation): R = 0.1 m, r = 0.03 m.
  Asphere a = sphere(0.1, 0.06, SurfaceSense::kConcave);
  a.conic = -0.5;
  CHECK(tp::sag(a, 0.03) == Approx(0.004551797143079364).epsilon(1e-14));
  a.even_coefficients = {1000.0, -2.0e5};  // A4 [m^-3], A6 [m^-5]
  CHECK(tp::sag(a, 0.03) == Approx(0.005215997143079364).epsilon(1e-14));
  CHECK(tp::sagSlope(a, 0.03) == Approx(0.3858267060579905).epsilon(1e-14));
  // Paraboloid k = −1: sag = r²/(2R) exactly, defined at any radius.
  Asphere parabola = sphere(0.1, 0.06, SurfaceSense::kConcave);
  parabola.conic = -1.0;
  CHECK(tp::sag(parabola, 0.5) == Approx(0.25 / 0.2).epsilon(1e-15));
  CHECK(std::isinf(tp::maxConicRadius(parabola)));
  // Hyperboloid k = −3, R = 0.05 m, r = 0.04 m.
  Asphere hyperbola = sphere(0.05, 0.08, SurfaceSense::kConcave);
  hyperbola.conic = -3.0;
  CHECK(tp::sag(hyperbola, 0.04) == Approx(0.01274917217635375).epsilon(1e-14));
  // Convex sense flips the height, not the sag.
  Asphere convex = a;
  convex.sense = SurfaceSense::kConvex;
  CHECK(tp::height(convex, 0.03, 0.0) == Approx(-tp::height(a, 0.0, 0.03)).epsilon(1e-15));
}

TEST_CASE("an asphere that does not exist over its aperture fails with the radius", "[asphere]") {
  // Oblate ellipsoid k = 3, R = 0.1 m: 1 − 4 c² r² < 0 beyond r = R/2 = 50 mm; aperture Φ120 mm.
  Asphere a = sphere(0.1, 0.12, SurfaceSense::kConcave);
  a.conic = 3.0;
  CHECK(tp::maxConicRadius(a) == Approx(0.05).epsilon(1e-15));
  try {
    tp::validateAsphere(a, -1.0, "config key part");
    FAIL("validateAsphere accepted an asphere that stops at r = 50 mm");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    INFO(message);
    CHECK(message.find("r = 50 mm") != std::string::npos);
    CHECK(message.find("r = 60 mm") != std::string::npos);
    CHECK(message.find("config key part") != std::string::npos);
  }
  CHECK_THROWS_WITH(tp::sag(a, 0.055), Catch::Contains("r = 55 mm"));
  CHECK_NOTHROW(tp::sag(a, 0.049));
  Asphere bad_radius = sphere(-0.1, 0.1, SurfaceSense::kConcave);
  CHECK_THROWS_AS(tp::validateAsphere(bad_radius), std::invalid_argument);
}

TEST_CASE("experiment presets are the paper's radii and apertures", "[asphere]") {
  const Asphere e1 = tp::experimentAsphere("I");
  CHECK(e1.vertex_radius_m == 306.203e-3);
  CHECK(e1.aperture_diameter_m == 150e-3);
  CHECK(tp::experimentAsphere("2").aperture_diameter_m == 140e-3);
  const Asphere e3 = tp::experimentAsphere("III");
  CHECK(e3.vertex_radius_m == 152.26682266e-3);
  CHECK(e3.aperture_diameter_m == 80e-3);
  for (const char* name : {"I", "II", "III"}) CHECK_NOTHROW(tp::validateAsphere(tp::experimentAsphere(name)));
  // Edge sag of Exp I: R − √(R² − 75²) = 9.3330... mm.
  CHECK(tp::sag(e1, 0.075) * 1e3 == Approx(306.203 - std::sqrt(306.203 * 306.203 - 75.0 * 75.0)));
  CHECK_THROWS_WITH(tp::experimentAsphere("IV"), Catch::Contains("I, II, III"));
}

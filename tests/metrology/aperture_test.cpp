// Aperture masks (aperture.hpp): areas, full-aperture diameter, fractions, centroids.
#include "metrology/aperture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace smoothsim::metrology;

TEST_CASE("circular and annular masks have the right area", "[aperture]") {
  const double dx = 0.1e-3;
  const Surface s = makeCenteredSurface(600, 500, dx, dx);
  const double pixel = dx * dx;
  for (double d : {10e-3, 33.3e-3, 48e-3}) {
    const Mask m = circularMask(s, {0.7e-3, -1.3e-3}, d);
    const double area = static_cast<double>(m.count()) * pixel;
    // Lattice-point error of a disk is far below its perimeter × pixel.
    CHECK(area == Approx(std::numbers::pi * d * d / 4.0).epsilon(0.002));
  }
  const Mask ring = annularMask(s, {0.0, 0.0}, 20e-3, 40e-3);
  CHECK(static_cast<double>(ring.count()) * pixel ==
        Approx(std::numbers::pi * (40e-3 * 40e-3 - 20e-3 * 20e-3) / 4.0).epsilon(0.002));
  CHECK_FALSE(ring(250, 300));  // the centre pixel is in the hole
  CHECK_THROWS_AS(annularMask(s, {0.0, 0.0}, 5e-3, 5e-3), std::invalid_argument);
  CHECK_THROWS_AS(circularMask(s, {0.0, 0.0}, -1.0), std::invalid_argument);
}

TEST_CASE("full aperture, fraction of it, and the valid centroid", "[aperture]") {
  const double dx = 0.2e-3;
  Surface s = makeCenteredSurface(500, 500, dx, dx);
  const Eigen::Vector2d c(5e-3, -3e-3);
  s.valid = circularMask(s, c, 60e-3);
  const Eigen::Vector2d centroid = validCentroid(s);
  CHECK((centroid - c).norm() < 1e-9);  // symmetric about c up to rounding of the pixel tests
  CHECK(fullApertureDiameter(s, centroid) == Approx(60e-3).margin(dx));

  const Aperture ap = resolveAperture(s, ApertureSpec::fraction(0.8));
  CHECK(ap.outer_diameter_m == Approx(48e-3).margin(dx));
  CHECK(static_cast<double>(ap.mask.count()) * dx * dx ==
        Approx(std::numbers::pi * ap.outer_diameter_m * ap.outer_diameter_m / 4.0).epsilon(0.003));
  CHECK((ap.mask && !s.valid).count() == 0);

  // Absolute diameter at a given centre; the mask is clipped to the valid pixels.
  ApertureSpec spec = ApertureSpec::diameter(30e-3, 10e-3);
  spec.centre_m = Eigen::Vector2d(30e-3, -3e-3);  // half outside the valid disk
  const Aperture clipped = resolveAperture(s, spec);
  CHECK(clipped.outer_diameter_m == 30e-3);
  CHECK(clipped.mask.count() < annularMask(s, *spec.centre_m, 10e-3, 30e-3).count());
  CHECK((clipped.mask && !s.valid).count() == 0);
  CHECK(spec.describe().find("annular") != std::string::npos);

  std::string why;
  CHECK_FALSE(ApertureSpec::fraction(1.2).IsValid(&why));
  CHECK(why.find("(0, 1]") != std::string::npos);
  CHECK_THROWS_AS(resolveAperture(s, ApertureSpec::fraction(0.0)), std::invalid_argument);
  s.valid.setConstant(false);
  CHECK_THROWS_AS(validCentroid(s), std::invalid_argument);
}

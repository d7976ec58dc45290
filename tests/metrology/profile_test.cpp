// Cross-section profiles (profile.hpp).
#include "metrology/aperture.hpp"
#include "metrology/profile.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace smoothsim::metrology;

namespace {

Surface plane(double a, double b) {
  Surface s = makeCenteredSurface(81, 61, 0.5e-3, 0.4e-3);
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) s.height_m(iy, ix) = a * s.x(ix) + b * s.y(iy);
  }
  return s;
}

}  // namespace

TEST_CASE("profile of a plane is exact along any line, with its PV and rms", "[profile]") {
  const double a = 3e-6;
  const double b = -2e-6;
  const Surface s = plane(a, b);
  const auto [start, end] = lineThrough({1e-3, -0.5e-3}, 0.6, 20e-3);
  const Profile p = profile(s, start, end, 0.25e-3);
  REQUIRE(p.z_m.size() == 81);  // 20 mm / 0.25 mm + 1, end point included
  for (std::size_t k = 0; k < p.z_m.size(); ++k) {
    CHECK(p.z_m[k] == Approx(a * p.x_m[k] + b * p.y_m[k]).margin(1e-18));
    CHECK(p.s_m[k] == Approx(0.25e-3 * static_cast<double>(k)).margin(1e-15));
  }
  const double slope = a * std::cos(0.6) + b * std::sin(0.6);
  CHECK(p.pv_m == Approx(std::abs(slope) * 20e-3).epsilon(1e-9));
  // Linear ramp of M samples: rms = |slope|·step·√((M² − 1)/12).
  CHECK(p.rms_m == Approx(std::abs(slope) * 0.25e-3 * std::sqrt((81.0 * 81.0 - 1) / 12.0))
                       .epsilon(1e-9));
}

TEST_CASE("profile along a pixel row returns the pixel values; lines leaving the grid are cut",
          "[profile]") {
  Surface s = plane(1e-6, 5e-6);
  s.height_m(30, 40) += 7e-9;  // a bump on the centre pixel (x = 0, y = 0)
  const Profile row = profile(s, {s.x(0), s.y(30)}, {s.x(80), s.y(30)});
  REQUIRE(row.z_m.size() == 101);  // default step min(dx, dy) = 0.4 mm along a 40 mm row
  CHECK(row.pv_m == Approx(1e-6 * 40e-3).epsilon(1e-9));  // the bump lies between samples
  const Profile exact = profile(s, {s.x(0), s.y(30)}, {s.x(80), s.y(30)}, s.dx_m);
  REQUIRE(exact.z_m.size() == 81);
  for (Eigen::Index ix = 0; ix < 81; ++ix) CHECK(exact.z_m[static_cast<std::size_t>(ix)] == s.height_m(30, ix));
  const Profile beyond = profile(s, {-100e-3, 0.0}, {100e-3, 0.0}, s.dx_m);
  CHECK(beyond.z_m.size() == 81);
  CHECK(beyond.s_m.front() == Approx(100e-3 - 20e-3).margin(1e-12));
}

TEST_CASE("profile keeps only samples interpolated from valid pixels", "[profile]") {
  Surface s = plane(0.0, 0.0);
  s.valid = !circularMask(s, {0.0, 0.0}, 5e-3);  // a hole of Φ5 mm in the middle
  const Profile p = profile(s, {-15e-3, 0.0}, {15e-3, 0.0}, 0.1e-3);
  CHECK(p.z_m.size() < 301);
  for (std::size_t k = 0; k < p.x_m.size(); ++k) CHECK(std::abs(p.x_m[k]) > 2.5e-3 - 0.5e-3);
  // Restricting to an aperture keeps only its inside.
  const Mask ap = circularMask(s, {0.0, 0.0}, 20e-3);
  const Profile q = profile(s, ap, {-15e-3, 0.0}, {15e-3, 0.0}, 0.1e-3);
  for (double x : q.x_m) CHECK(std::abs(x) <= 10e-3 + 1e-12);
  CHECK_THROWS_AS(profile(s, {0.0, 0.0}, {0.0, 0.0}), std::invalid_argument);
}

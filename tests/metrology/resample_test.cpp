// Resampling under a placement (resample.hpp): the same grid gives the source exactly, Keys'
// bicubic reproduces quadratics exactly, the area average of a linear map is the plane at the
// bin centres, the method follows the spacing ratio.
#include "metrology/resample.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace smoothsim::metrology;

namespace {

double quadratic(double x, double y) {
  return 1e-7 + 2e-6 * x - 3e-6 * y + 4e-4 * x * x - 5e-4 * x * y + 6e-4 * y * y;
}

Surface sampled(Eigen::Index nx, Eigen::Index ny, double d, double (*f)(double, double)) {
  Surface s = makeCenteredSurface(nx, ny, d, d);
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) s.height_m(iy, ix) = f(s.x(ix), s.y(iy));
  }
  return s;
}

}  // namespace

TEST_CASE("resample: the same grid returns the source heights and mask exactly") {
  Surface s = sampled(41, 37, 0.5e-3, quadratic);
  s.valid(10, 12) = false;
  s.height_m(10, 12) = 0.0;
  s.x0_m += 0.123e-3;  // an origin off the pixel lattice of x = 0
  const Surface out = resample(s, s, {}, ResampleMethod::kBicubic);
  CHECK((out.valid == s.valid).all());
  CHECK((out.height_m == s.height_m).all());
}

TEST_CASE("resample: Keys bicubic reproduces a quadratic under rotation and offset") {
  const Surface src = sampled(81, 81, 0.5e-3, quadratic);  // 40 x 40 mm
  Surface target = makeCenteredSurface(61, 61, 0.3e-3, 0.3e-3);
  Placement2d p;
  p.offset_m = {1.1e-3, -0.7e-3};
  p.rotation_rad = 0.3;
  const Surface out = resample(src, target, p, ResampleMethod::kBicubic);
  Eigen::Index n_checked = 0;
  for (Eigen::Index iy = 0; iy < out.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < out.nx(); ++ix) {
      REQUIRE(out.valid(iy, ix));  // the 18 mm target lies well inside the 40 mm map
      const Eigen::Vector2d q = p.sourceOf({out.x(ix), out.y(iy)});
      CHECK(std::abs(out.height_m(iy, ix) - quadratic(q.x(), q.y())) < 1e-18);
      ++n_checked;
    }
  }
  CHECK(n_checked == 61 * 61);
}

TEST_CASE("resample: bicubic of a sine at 8 px per period within 1 % of its amplitude") {
  const double period = 4e-3;
  const Surface src = sampled(101, 101, 0.5e-3, [](double x, double y) {
    return 1e-7 * std::sin(2 * std::numbers::pi * (x + 0.3 * y) / 4e-3);
  });
  const Surface out = resample(src, makeCenteredSurface(71, 71, 0.37e-3, 0.37e-3), {},
                               ResampleMethod::kBicubic);
  double worst = 0.0;
  for (Eigen::Index iy = 0; iy < out.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < out.nx(); ++ix) {
      const double exact = 1e-7 * std::sin(2 * std::numbers::pi * (out.x(ix) + 0.3 * out.y(iy)) / period);
      worst = std::max(worst, std::abs(out.height_m(iy, ix) - exact));
    }
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("resample: invalid source pixels and the grid edge give invalid target pixels") {
  Surface src = sampled(21, 21, 1e-3, quadratic);
  src.valid(10, 10) = false;
  Surface target = makeCenteredSurface(51, 51, 0.5e-3, 0.5e-3);  // 25 mm over a 21 mm map
  const Surface out = resample(src, target, {}, ResampleMethod::kBicubic);
  CHECK_FALSE(out.valid(25, 25));  // on the invalid pixel
  CHECK_FALSE(out.valid(25, 26));  // its stencil holds the invalid pixel
  CHECK(out.valid(25, 32));        // 3.5 mm away
  CHECK_FALSE(out.valid(0, 0));    // off the map
  CHECK(out.height_m(0, 0) == 0.0);
}

TEST_CASE("resample: the area average of a plane is the plane at the target pixel centres") {
  // 0.25 mm pixels into 1 mm ones: 4 x 4 source centres per target pixel, symmetric about it.
  const Surface src = sampled(80, 80, 0.25e-3, [](double x, double y) { return 3e-6 * x - 2e-6 * y + 5e-8; });
  const Surface target = makeCenteredSurface(19, 19, 1e-3, 1e-3);
  REQUIRE(chooseResampleMethod(src, target.dx_m, target.dy_m) == ResampleMethod::kArea);
  const Surface out = resample(src, target, {}, ResampleMethod::kArea);
  for (Eigen::Index iy = 0; iy < out.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < out.nx(); ++ix) {
      REQUIRE(out.valid(iy, ix));
      CHECK(out.height_m(iy, ix) == Approx(3e-6 * out.x(ix) - 2e-6 * out.y(iy) + 5e-8).margin(1e-20));
    }
  }
}

TEST_CASE("resample: bicubic up to twice the source spacing, area beyond") {
  const Surface src = makeCenteredSurface(10, 10, 0.1e-3, 0.1e-3);
  CHECK(chooseResampleMethod(src, 0.05e-3, 0.05e-3) == ResampleMethod::kBicubic);
  CHECK(chooseResampleMethod(src, 0.2e-3, 0.2e-3) == ResampleMethod::kBicubic);
  CHECK(chooseResampleMethod(src, 0.21e-3, 0.1e-3) == ResampleMethod::kArea);
  CHECK(resampleMethodName(ResampleMethod::kArea) == "area");
}

TEST_CASE("Placement2d: sourceOf inverts targetOf") {
  Placement2d p;
  p.offset_m = {3e-3, -4e-3};
  p.rotation_rad = 1.2;
  const Eigen::Vector2d a(7e-3, 2e-3);
  CHECK((p.sourceOf(p.targetOf(a)) - a).norm() < 1e-18);
  const Eigen::Vector2d t = p.targetOf({1e-3, 0.0});  // rotated counter-clockwise
  CHECK(t.x() == Approx(3e-3 + 1e-3 * std::cos(1.2)));
  CHECK(t.y() == Approx(-4e-3 + 1e-3 * std::sin(1.2)));
}

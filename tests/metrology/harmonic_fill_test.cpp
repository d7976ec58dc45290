// Harmonic fill (harmonic_fill.hpp): planes and x² − y² are harmonic, so holes in them are
// filled exactly; the fill obeys the maximum principle; a part without data is an error.
#include "metrology/harmonic_fill.hpp"

#include <catch2/catch.hpp>

#include <random>

#include "metrology/aperture.hpp"

using namespace smoothsim::metrology;

namespace {

Surface harmonicSurface() {
  Surface s = makeCenteredSurface(60, 50, 1e-3, 1e-3);
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      const double x = s.x(ix), y = s.y(iy);
      s.height_m(iy, ix) = 1e-7 + 2e-6 * x - 1e-6 * y + 3e-4 * (x * x - y * y);
    }
  }
  return s;
}

}  // namespace

TEST_CASE("harmonicFill: interior holes in a harmonic surface are filled exactly") {
  const Surface truth = harmonicSurface();
  Surface holed = truth;
  const Mask hole1 = circularMask(truth, {-8e-3, 3e-3}, 9e-3);
  const Mask hole2 = circularMask(truth, {12e-3, -6e-3}, 5e-3);
  holed.valid = !(hole1 || hole2);
  holed.height_m = holed.valid.select(truth.height_m, 0.0);
  const Mask domain = Mask::Constant(truth.ny(), truth.nx(), true);
  const HarmonicFill f = harmonicFill(holed, domain);
  CHECK(f.filled == (hole1 || hole2).count());
  CHECK((f.surface.valid == domain).all());
  CHECK((f.surface.height_m - truth.height_m).abs().maxCoeff() < 1e-18);
}

TEST_CASE("harmonicFill: filled heights stay within the valid range, outside the domain is 0") {
  Surface s = makeCenteredSurface(40, 40, 1e-3, 1e-3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e-8, 2e-8);
  for (Eigen::Index i = 0; i < s.height_m.size(); ++i) s.height_m.data()[i] = u(rng);
  const Mask domain = circularMask(s, {0, 0}, 36e-3);
  s.valid = !circularMask(s, {5e-3, 0}, 12e-3) && domain;  // a hole and the rim outside
  const HarmonicFill f = harmonicFill(s, domain);
  CHECK(f.filled == (domain && !s.valid).count());
  const double lo = s.valid.select(s.height_m, 1.0).minCoeff();
  const double hi = s.valid.select(s.height_m, -1.0).maxCoeff();
  CHECK(domain.select(f.surface.height_m, lo).minCoeff() >= lo);
  CHECK(domain.select(f.surface.height_m, hi).maxCoeff() <= hi);
  CHECK((!domain).select(f.surface.height_m, 0.0).abs().maxCoeff() == 0.0);
}

TEST_CASE("harmonicFill: a part of the domain without any valid pixel is an error") {
  Surface s = makeCenteredSurface(20, 20, 1e-3, 1e-3);
  Mask domain = Mask::Constant(20, 20, true);
  domain.col(10).setConstant(false);  // two halves
  s.valid.setConstant(false);
  s.valid.leftCols(10).setConstant(true);
  CHECK_THROWS_WITH(harmonicFill(s, domain),
                    Catch::Contains("lies in a part of the domain without any valid pixel"));
  CHECK_THROWS_AS(harmonicFill(s, Mask::Constant(3, 3, true)), std::invalid_argument);
}

// Removal of piston/tilt/power and other terms (detrend.hpp).
#include "metrology/aperture.hpp"
#include "metrology/detrend.hpp"
#include "metrology/statistics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace smoothsim::metrology;

namespace {

Surface noisyDisk(std::uint64_t seed) {
  Surface s = makeCenteredSurface(120, 100, 0.5e-3, 0.5e-3);
  s.valid = circularMask(s, {2e-3, -1e-3}, 45e-3);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 3e-9);
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      s.height_m(iy, ix) = s.valid(iy, ix)
                               ? 1e-6 + 2e-6 * s.x(ix) - 5e-6 * s.y(iy) + normal(rng)
                               : 0.0;
    }
  }
  return s;
}

}  // namespace

TEST_CASE("detrend removes an exact plane plus power", "[detrend]") {
  Surface s = makeCenteredSurface(150, 130, 0.4e-3, 0.3e-3);
  s.valid = annularMask(s, {1e-3, 2e-3}, 5e-3, 38e-3);  // not centred on the grid, with a hole
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      const double x = s.x(ix);
      const double y = s.y(iy);
      s.height_m(iy, ix) = s.valid(iy, ix) ? 3e-7 + 4e-6 * x - 2e-6 * y + 1e-3 * (x * x + y * y) : 0.0;
    }
  }
  const std::vector<int> terms = fringeTermsByName("piston,tilt,power");
  REQUIRE(terms == std::vector<int>{1, 2, 3, 4});
  const DetrendResult r = detrend(s, terms);
  const double scale = s.height_m.abs().maxCoeff();
  CHECK(r.surface.height_m.abs().maxCoeff() < 1e-12 * scale);
  CHECK((r.surface.valid == s.valid).all());
  // Power coefficient: c·(x²+y²) = c·R²·(Z4 + 1)/2 on the fit disk of radius R.
  const double radius = r.fit.disk.radius_m;
  CHECK(r.fit.coefficients_m(3) == Approx(1e-3 * radius * radius / 2.0).epsilon(1e-10));
  // Piston + tilt alone leave the power term.
  const DetrendResult pt = detrend(s, fringeTermsByName("piston,tilt"));
  CHECK(statistics(pt.surface).rms_m > 1e-8);
}

TEST_CASE("detrend twice equals once", "[detrend]") {
  const Surface s = noisyDisk(3);
  for (const char* names : {"piston", "piston,tilt", "piston,tilt,power", "z1,z2,z3,z4,z9"}) {
    INFO(names);
    const std::vector<int> terms = fringeTermsByName(names);
    const DetrendResult once = detrend(s, terms);
    const DetrendResult twice = detrend(once.surface, terms);
    CHECK(twice.fit.coefficients_m.cwiseAbs().maxCoeff() < 1e-13 * 3e-9 * 1e3);
    CHECK((twice.surface.height_m - once.surface.height_m).abs().maxCoeff() < 1e-15);
    CHECK(std::abs(statistics(once.surface).mean_m) < 1e-18);
  }
  // Piston + tilt removal leaves the noise.
  CHECK(statistics(detrend(s, fringeTermsByName("piston,tilt")).surface).rms_m ==
        Approx(3e-9).epsilon(0.05));
}

TEST_CASE("term names parse and print", "[detrend]") {
  CHECK(fringeTermsByName(" Tilt , z9,piston") == std::vector<int>{1, 2, 3, 9});
  CHECK(fringeTermsByName("").empty());
  CHECK(fringeTermsByName("none").empty());
  CHECK(fringeTermsByName("defocus,4") == std::vector<int>{4});
  CHECK_THROWS_WITH(fringeTermsByName("piston,wobble"), Catch::Contains("wobble"));
  CHECK_THROWS_AS(fringeTermsByName("z38"), std::invalid_argument);
  CHECK(fringeTermNames(std::vector<int>{1, 2, 3, 4}) == "piston,tilt,power");
  CHECK(fringeTermNames(std::vector<int>{2, 1, 11}) == "piston,z2,z11");
  CHECK(fringeTermNames(std::vector<int>{}) == "none");
}

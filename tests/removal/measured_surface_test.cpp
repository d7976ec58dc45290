// Measured start surface (measured_surface.hpp): the map on the simulation grid is recovered
// exactly, placement follows p_part = R·p_map + offset, dropouts are filled and counted, a map
// that does not cover the clear aperture is refused.
#include "removal/measured_surface.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "metrology/aperture.hpp"
#include "metrology/detrend.hpp"

using namespace smoothsim;
using removal::MeasuredSurfaceOptions;

namespace {

double quadratic(double x, double y) {
  return 2e-8 + 1e-6 * x + 3e-4 * x * x - 2e-4 * x * y + 1e-4 * y * y;
}

removal::InitialSurfaceSpec grid(double diameter_m, double spacing_m) {
  removal::InitialSurfaceSpec g;
  g.part_diameter_m = diameter_m;
  g.spacing_m = spacing_m;
  return g;
}

/// The part's own grid carrying f everywhere (a map exactly on the simulation grid).
metrology::Surface mapOnGrid(const removal::InitialSurfaceSpec& g, double (*f)(double, double)) {
  metrology::Surface m = removal::partGrid(g.part_diameter_m, g.spacing_m);
  m.valid.setConstant(true);
  for (Eigen::Index iy = 0; iy < m.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < m.nx(); ++ix) m.height_m(iy, ix) = f(m.x(ix), m.y(iy));
  }
  return m;
}

}  // namespace

TEST_CASE("measured surface: a map on the simulation grid is the start surface, exactly") {
  const auto g = grid(40e-3, 0.5e-3);
  const metrology::Surface map = mapOnGrid(g, quadratic);
  MeasuredSurfaceOptions o;
  o.remove_terms = {};
  const removal::MeasuredSurface m = removal::measuredInitialSurface(map, o, g);
  const metrology::Surface part = removal::partGrid(g.part_diameter_m, g.spacing_m);
  CHECK((m.surface.valid == part.valid).all());
  CHECK((m.surface.height_m - part.valid.select(map.height_m, 0.0)).abs().maxCoeff() == 0.0);
  CHECK(m.summary.filled_pixels == 0);
  CHECK(m.summary.method == metrology::ResampleMethod::kBicubic);
  CHECK(m.summary.spacing_ratio == 1.0);
  CHECK(m.summary.part_pixels == part.validCount());
}

TEST_CASE("measured surface: removed terms are those of detrend over the map (measure --remove)") {
  const auto g = grid(40e-3, 0.5e-3);
  const metrology::Surface map = mapOnGrid(g, quadratic);
  MeasuredSurfaceOptions o;
  o.remove_terms = {1, 2, 3, 4};
  const removal::MeasuredSurface m = removal::measuredInitialSurface(map, o, g);
  const metrology::DetrendResult d = metrology::detrend(map, o.remove_terms);
  CHECK((m.surface.valid.select(m.surface.height_m - d.surface.height_m, 0.0)).abs().maxCoeff() == 0.0);
  REQUIRE(m.summary.removed_coefficients_m.size() == 4);
  CHECK(m.summary.removed_coefficients_m[1] == d.fit.coefficients_m(1));
}

TEST_CASE("measured surface: rotation and offset place the map on the part") {
  // A 60 mm map at 0.25 mm, on a Φ40 part at 0.4 mm, rotated 30° and shifted (1, -2) mm.
  metrology::Surface map = metrology::makeCenteredSurface(241, 241, 0.25e-3, 0.25e-3);
  for (Eigen::Index iy = 0; iy < map.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < map.nx(); ++ix) map.height_m(iy, ix) = quadratic(map.x(ix), map.y(iy));
  }
  MeasuredSurfaceOptions o;
  o.remove_terms = {};
  o.placement.offset_m = {1e-3, -2e-3};
  o.placement.rotation_rad = std::numbers::pi / 6;
  const removal::MeasuredSurface m = removal::measuredInitialSurface(map, o, grid(40e-3, 0.4e-3));
  CHECK(m.summary.method == metrology::ResampleMethod::kBicubic);
  CHECK(m.summary.spacing_ratio == Approx(1.6));
  CHECK(m.summary.filled_pixels == 0);
  double worst = 0.0;
  for (Eigen::Index iy = 0; iy < m.surface.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < m.surface.nx(); ++ix) {
      if (!m.surface.valid(iy, ix)) continue;
      const Eigen::Vector2d p = o.placement.sourceOf({m.surface.x(ix), m.surface.y(iy)});
      worst = std::max(worst, std::abs(m.surface.height_m(iy, ix) - quadratic(p.x(), p.y())));
    }
  }
  CHECK(worst < 1e-18);  // Keys' cubic reproduces quadratics
}

TEST_CASE("measured surface: dropouts inside the aperture are filled and counted") {
  const auto g = grid(40e-3, 0.5e-3);
  metrology::Surface map = mapOnGrid(g, quadratic);
  const metrology::Mask hole = metrology::circularMask(map, {5e-3, 2e-3}, 3e-3);
  map.valid = !hole;
  MeasuredSurfaceOptions o;
  o.remove_terms = {};
  const removal::MeasuredSurface m = removal::measuredInitialSurface(map, o, g);
  CHECK(m.summary.filled_pixels == hole.count());
  CHECK(m.summary.filled_in_aperture == hole.count());
  CHECK(m.summary.map_invalid == hole.count());
  CHECK(m.surface.validCount() == m.summary.part_pixels);
  // The fill is smooth: within the range of the map around the hole.
  const double filled_max = hole.select(m.surface.height_m, -1.0).maxCoeff();
  CHECK(filled_max <= quadratic(20e-3, -20e-3));
}

TEST_CASE("measured surface: a map smaller than the clear aperture is refused in one line") {
  const auto g = grid(40e-3, 0.5e-3);
  const metrology::Surface map = mapOnGrid(grid(30e-3, 0.5e-3), quadratic);  // 30.5 mm square
  MeasuredSurfaceOptions o;
  o.clear_aperture_diameter_m = 32e-3;
  CHECK_THROWS_WITH(removal::measuredInitialSurface(map, o, g),
                    Catch::Matches("the map covers x -15\\.250\\.\\.15\\.250 mm, y -15\\.250\\.\\.15\\.250 mm "
                                   "on the part, not the clear aperture Φ32 mm \\(its point .* mm is off the map\\)"));
  // Inside a smaller clear aperture it serves; the rim beyond the map is filled.
  o.clear_aperture_diameter_m = 30e-3;
  const removal::MeasuredSurface m = removal::measuredInitialSurface(map, o, g);
  CHECK(m.summary.filled_in_aperture == 0);
  CHECK(m.summary.filled_pixels > 0);
}

TEST_CASE("measured surface: too many missing pixels in the clear aperture are refused") {
  const auto g = grid(40e-3, 0.5e-3);
  metrology::Surface map = mapOnGrid(g, quadratic);
  map.valid = !metrology::circularMask(map, {0, 0}, 12e-3);  // 9 % of the Φ40 aperture
  MeasuredSurfaceOptions o;
  CHECK_THROWS_WITH(removal::measuredInitialSurface(map, o, g),
                    Catch::Contains("% that may be filled"));
  o.max_fill_fraction = 0.1;
  CHECK_NOTHROW(removal::measuredInitialSurface(map, o, g));
}

TEST_CASE("measured surface: a much coarser grid takes the area average") {
  const metrology::Surface map = mapOnGrid(grid(40e-3, 0.1e-3), quadratic);
  MeasuredSurfaceOptions o;
  o.remove_terms = {};
  const removal::MeasuredSurface m = removal::measuredInitialSurface(map, o, grid(40e-3, 0.5e-3));
  CHECK(m.summary.method == metrology::ResampleMethod::kArea);
  CHECK(m.summary.spacing_ratio == Approx(5.0));
  // The mean of a quadratic over a 5 × 5 box: the centre value + (dx²·(n²−1)/12)·(a_xx + a_yy).
  const double box = 1e-8 * (25.0 - 1.0) / 12.0 * (3e-4 + 1e-4);
  const Eigen::Index c = m.surface.nx() / 2;
  CHECK(m.surface.height_m(c, c + 10) == Approx(quadratic(m.surface.x(c + 10), 0.0) + box).epsilon(1e-9));
}

TEST_CASE("measured surface: invalid options are named") {
  MeasuredSurfaceOptions o;
  std::string error;
  o.max_fill_fraction = 2;
  CHECK_FALSE(o.IsValid(&error));
  CHECK(error == "max_fill_fraction: 2 outside [0, 1]");
  o = {};
  o.remove_terms = {0};
  CHECK_FALSE(o.IsValid(&error));
  CHECK(error == "remove_terms: 0 outside [1, 37]");
}

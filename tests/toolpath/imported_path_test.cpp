// An imported path (toolpath/imported_path.hpp) against the generated patterns it must be able
// to reproduce: a raster given back point by point (with its dwell, line and pass) is the same
// path; without dwell the feed gives a pass's dwell sum = its length / feed; bad samples name
// their index.

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "toolpath/asphere.hpp"
#include "toolpath/imported_path.hpp"
#include "toolpath/smoothing_path.hpp"

namespace {

namespace tp = smoothsim::toolpath;

tp::PathOptions smallRaster() {
  tp::PathOptions o;
  o.pitch_m = 8e-3;
  o.step_m = 1e-3;
  o.passes = 2;
  o.pass_shift_fraction = 0.5;
  return o;
}

std::vector<tp::PathSample> samplesOf(const tp::Path& path, bool with_dwell) {
  std::vector<tp::PathSample> out;
  for (const tp::DwellPoint& p : path.points) {
    tp::PathSample s;
    s.xy_m = p.position_m.head<2>();
    if (with_dwell) s.dwell_s = p.dwell_s;
    s.pass = p.pass;
    s.line = p.line;
    out.push_back(s);
  }
  return out;
}

tp::ImportedPathOptions importOptions(const tp::PathOptions& o, double diameter_m) {
  tp::ImportedPathOptions io;
  io.feed_m_per_s = o.feed_m_per_s;
  io.line_length_m = diameter_m + 2 * o.overrun_m;
  io.pitch_m = o.pitch_m;
  return io;
}

void requireSamePath(const tp::Path& a, const tp::Path& b, bool same_dwell) {
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const tp::DwellPoint &p = a.points[i], &q = b.points[i];
    INFO("point " << i);
    REQUIRE((p.position_m - q.position_m).norm() < 1e-15);
    REQUIRE((p.normal - q.normal).norm() < 1e-15);
    REQUIRE((p.feed_direction - q.feed_direction).norm() < 1e-12);
    REQUIRE(p.line == q.line);
    REQUIRE(p.pass == q.pass);
    REQUIRE(p.in_aperture == q.in_aperture);
    if (same_dwell) REQUIRE(p.dwell_s == q.dwell_s);
  }
}

}  // namespace

TEST_CASE("imported path: a raster given back point by point is the same path", "[imported_path]") {
  const tp::PathOptions o = smallRaster();
  SECTION("flat part, with dwell") {
    const tp::Path raster = tp::planarPath(60e-3, o);
    const tp::Path back = tp::importedPlanarPath(60e-3, samplesOf(raster, true), importOptions(o, 60e-3));
    requireSamePath(back, raster, true);
  }
  SECTION("asphere (Exp III), with dwell: z and the normal from the surface") {
    const tp::Asphere a = tp::experimentAsphere("III");
    const tp::Path raster = tp::smoothingPath(a, o);
    const tp::Path back =
        tp::importedPath(a, samplesOf(raster, true), importOptions(o, a.aperture_diameter_m));
    requireSamePath(back, raster, true);
  }
  SECTION("without dwell: trapezoidal dwell from the feed equals the raster's inside a line") {
    const tp::Path raster = tp::planarPath(60e-3, o);
    const tp::Path back = tp::importedPlanarPath(60e-3, samplesOf(raster, false), importOptions(o, 60e-3));
    requireSamePath(back, raster, false);
    // A pass's dwell sum is its path length / feed (the file's travel between lines included).
    for (int pass = 0; pass < o.passes; ++pass) {
      double dwell = 0.0, length = 0.0;
      const tp::DwellPoint* last = nullptr;
      for (const tp::DwellPoint& p : back.points) {
        if (p.pass != pass) continue;
        dwell += p.dwell_s;
        if (last) length += (p.position_m - last->position_m).norm();
        last = &p;
      }
      CHECK(dwell == Approx(length / o.feed_m_per_s).epsilon(1e-12));
    }
    // Inside a line (not at its ends) the dwell is the raster's step / feed.
    for (std::size_t i = 1; i + 1 < raster.points.size(); ++i) {
      const auto& p = raster.points;
      if (p[i - 1].line == p[i].line && p[i + 1].line == p[i].line && p[i - 1].pass == p[i].pass &&
          p[i + 1].pass == p[i].pass) {
        REQUIRE(back.points[i].dwell_s == Approx(p[i].dwell_s).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("imported path: repeat, per-point feed, counted lines, overrun", "[imported_path]") {
  std::vector<tp::PathSample> line;
  for (int i = 0; i <= 40; ++i) {
    tp::PathSample s;
    s.xy_m = {-40e-3 + 2e-3 * i, 0.0};  // 80 mm long: 10 mm on each side beyond the Φ60 part
    line.push_back(s);
  }
  tp::ImportedPathOptions o;
  o.feed_m_per_s = 10e-3;
  o.line_length_m = 20e-3;
  o.repeat = 3;
  const tp::Path p = tp::importedPlanarPath(61e-3, line, o);  // the edge between points
  REQUIRE(p.points.size() == 3 * line.size());
  CHECK(p.points.back().pass == 2);
  // Lines counted every 20 mm of path: 0..4 (point 40 at 80 mm starts line 4).
  CHECK(p.points[9].line == 0);
  CHECK(p.points[10].line == 1);
  CHECK(p.points[40].line == 4);
  // Points beyond |x| = 30.5 mm are overrun.
  int overrun = 0;
  for (std::size_t i = 0; i < line.size(); ++i) overrun += p.points[i].in_aperture ? 0 : 1;
  CHECK(overrun == 10);
  CHECK(p.points[0].feed_direction.isApprox(Eigen::Vector3d::UnitX()));
  // A per-point feed halves the dwell where it doubles.
  std::vector<tp::PathSample> fast = line;
  fast[20].feed_m_per_s = 20e-3;
  o.repeat = 1;
  const tp::Path q = tp::importedPlanarPath(60e-3, fast, o);
  CHECK(q.points[20].dwell_s == Approx(2e-3 / 20e-3));
  CHECK(q.points[19].dwell_s == Approx(2e-3 / 10e-3));
  CHECK(q.points[0].dwell_s == Approx(1e-3 / 10e-3));  // end point: half its spacing
}

TEST_CASE("imported path: a bad sample names its index", "[imported_path]") {
  std::vector<tp::PathSample> s(5);
  for (int i = 0; i < 5; ++i) s[static_cast<std::size_t>(i)].xy_m = {1e-3 * i, 0.0};
  tp::ImportedPathOptions o;
  o.line_length_m = 0.1;
  auto indexOf = [&](const std::vector<tp::PathSample>& v, double diameter_m = 60e-3) -> long {
    try {
      (void)tp::importedPlanarPath(diameter_m, v, o);
    } catch (const tp::PathSampleError& e) {
      return static_cast<long>(e.index());
    }
    return -1;
  };
  CHECK(indexOf(s) == -1);
  auto z_off = s;
  z_off[3].z_m = 0.1e-3;  // 0.1 mm above a flat part
  CHECK(indexOf(z_off) == 3);
  auto z_close = s;
  z_close[3].z_m = 5e-6;  // within the 10 µm tolerance
  CHECK(indexOf(z_close) == -1);
  auto down = s;
  down[1].pass = 1;
  down[2].pass = 0;
  CHECK(indexOf(down) == 2);
  auto dwell = s;
  dwell[4].dwell_s = -1.0;
  CHECK(indexOf(dwell) == 4);
  auto nan = s;
  nan[0].xy_m.x() = std::nan("");
  CHECK(indexOf(nan) == 0);
  CHECK_THROWS_AS(tp::importedPlanarPath(60e-3, {}, o), std::invalid_argument);
  // On an asphere, a sample beyond where the surface exists is refused with the radius.
  std::vector<tp::PathSample> far(1);
  far[0].xy_m = {5.0, 0.0};
  CHECK_THROWS_WITH(tp::importedPath(tp::experimentAsphere("I"), far, o),
                    Catch::Contains("imported path"));
}

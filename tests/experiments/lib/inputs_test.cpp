// A run from the user's own inputs (issue 17): a measured start surface ([surface] file), an
// imported path ([path] file) and the part's placement ([part]) through the experiment pipeline.
// Round trips against what the generated inputs give, the fill count, and the one-line errors.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "experiments/lib/path_file.hpp"
#include "experiments/lib/pipeline.hpp"
#include "metrology/evaluate.hpp"
#include "metrology/io/surface_io.hpp"
#include "removal/initial_surface.hpp"
#include "tests/experiments/lib/small_case.hpp"

namespace {

using namespace smoothsim::experiments;
namespace fs = std::filesystem;
namespace mt = smoothsim::metrology;
namespace tp = smoothsim::toolpath;
using smoothsim::experiments::test::smallCase;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("smoothsim_inputs_test_{}", ::getpid());
  fs::create_directories(dir);
  return dir / name;
}

/// A smooth map f(x, y) on the small case's part grid (float32-representable heights, as .gsf
/// stores them): ripple 8 mm + a tilt, valid on the part disc.
mt::Surface partMap(const ExperimentConfig& c) {
  mt::Surface s = smoothsim::removal::partGrid(c.removal.surface.part_diameter_m, c.removal.surface.spacing_m);
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      if (!s.valid(iy, ix)) continue;
      const double v = 40e-9 * std::sin(2 * std::numbers::pi * s.x(ix) / 8e-3) + 2e-6 * s.y(iy);
      s.height_m(iy, ix) = static_cast<double>(static_cast<float>(v));
    }
  }
  return s;
}

ExperimentConfig withMap(const fs::path& file, const std::string& remove = "none") {
  ExperimentConfig c = smallCase();
  c.removal.surface_file.file = file.string();
  c.removal.surface_file.remove = remove;
  c.removal.path.passes = 1;
  return c;
}

}  // namespace

TEST_CASE("start surface: a map written as .gsf on the part grid is recovered exactly",
          "[inputs][start_surface]") {
  ExperimentConfig c = smallCase();
  const mt::Surface map = partMap(c);
  const fs::path file = scratch("same_grid.gsf");
  mt::io::writeGsf(map, file);
  c = withMap(file);
  const ExperimentSetup s = prepareExperiment(c, {});
  REQUIRE(s.start_surface);
  const mt::Surface& start = s.start_surface->measured.surface;
  REQUIRE(start.nx() == map.nx());
  REQUIRE(start.ny() == map.ny());
  double diff = 0.0;
  for (Eigen::Index i = 0; i < map.height_m.size(); ++i) {
    if (map.valid.data()[i]) diff = std::max(diff, std::abs(start.height_m.data()[i] - map.height_m.data()[i]));
  }
  CHECK(diff <= 1e-9 * 40e-9);  // bicubic at the pixel centres: the source heights
  CHECK(s.start_surface->measured.summary.filled_pixels == 0);
  CHECK(s.start_surface->measured.summary.method == mt::ResampleMethod::kBicubic);
}

TEST_CASE("start surface: initial rms equals `measure` on the same file, terms and band",
          "[inputs][start_surface]") {
  ExperimentConfig c = smallCase();
  const fs::path file = scratch("measure.gsf");
  mt::io::writeGsf(partMap(c), file);
  c = withMap(file, "piston,tilt");
  const ExperimentResult r = runExperiment(c, {});
  REQUIRE(r.start_surface);
  // `smoothsim measure FILE --remove piston,tilt` with the experiment's aperture and band.
  const ExperimentSetup s = prepareExperiment(c, {});
  mt::EvaluateOptions measure = s.evaluation;
  measure.remove_terms = mt::fringeTermsByName("piston,tilt");
  const mt::Evaluation e = mt::evaluate(mt::io::readSurface(file), measure);
  CHECK(r.groups.front().initial_eval.statistics.rms_m ==
        Approx(e.statistics.rms_m).epsilon(1e-6));
  CHECK(r.groups.front().initial_eval.statistics.pv_m == Approx(e.statistics.pv_m).epsilon(1e-6));
}

TEST_CASE("start surface: resampled, rotated and offset map against the closed form",
          "[inputs][start_surface]") {
  // A map 2.5x finer than the simulation grid (area average) and one 1.25x finer (bicubic), placed
  // at (3, -2) mm rotated 30°: the start surface at each part pixel is f(R^-1 (q - t)).
  ExperimentConfig c = smallCase();
  const double angle = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Vector2d offset(3e-3, -2e-3);
  for (const double map_dx : {0.16e-3, 0.32e-3}) {
    const auto n = static_cast<Eigen::Index>(std::ceil(110e-3 / map_dx)) | 1;
    mt::Surface map = mt::makeCenteredSurface(n, n, map_dx, map_dx);
    auto f = [](double x, double y) {
      return 30e-9 * std::cos(2 * std::numbers::pi * (x + 0.5 * y) / 12e-3);
    };
    for (Eigen::Index iy = 0; iy < n; ++iy) {
      for (Eigen::Index ix = 0; ix < n; ++ix) {
        map.height_m(iy, ix) = static_cast<double>(static_cast<float>(f(map.x(ix), map.y(iy))));
      }
    }
    const fs::path file = scratch(fmt::format("rotated_{}.gsf", n));
    mt::io::writeGsf(map, file);
    ExperimentConfig m = withMap(file);
    m.removal.surface_file.offset_m = offset;
    m.removal.surface_file.rotation_rad = angle;
    const ExperimentSetup s = prepareExperiment(m, {});
    const mt::Surface& start = s.start_surface->measured.surface;
    const mt::Placement2d placement{offset, angle};
    double err2 = 0.0, ref2 = 0.0;
    for (Eigen::Index iy = 0; iy < start.ny(); ++iy) {
      for (Eigen::Index ix = 0; ix < start.nx(); ++ix) {
        if (!start.valid(iy, ix)) continue;
        const Eigen::Vector2d p = placement.sourceOf({start.x(ix), start.y(iy)});
        const double want = f(p.x(), p.y());
        err2 += std::pow(start.height_m(iy, ix) - want, 2);
        ref2 += want * want;
      }
    }
    INFO("map spacing " << map_dx * 1e3 << " mm, method "
                        << mt::resampleMethodName(s.start_surface->measured.summary.method));
    // Bicubic at 1.25x: interpolation error ~ (h/λ)^3; the area average of a 2.5-pixel box blurs
    // the 12/√1.25 mm period by sinc²-like factors: both well under 1 % rms here.
    CHECK(std::sqrt(err2 / ref2) < 1e-2);
    CHECK(s.start_surface->measured.summary.method ==
          (map_dx < 0.2e-3 ? mt::ResampleMethod::kArea : mt::ResampleMethod::kBicubic));
  }
}

TEST_CASE("start surface: dropouts in the aperture are filled and counted; a small map is refused",
          "[inputs][start_surface]") {
  ExperimentConfig c = smallCase();
  mt::Surface map = partMap(c);
  const Eigen::Index cy = map.ny() / 2, cx = map.nx() / 2;
  for (Eigen::Index k = 0; k < 10; ++k) {
    map.valid(cy + 3 * k - 15, cx + 7) = false;  // 10 isolated dropouts near the centre
    map.height_m(cy + 3 * k - 15, cx + 7) = 0.0;
  }
  const fs::path file = scratch("dropouts.gsf");
  mt::io::writeGsf(map, file);
  const ExperimentSetup s = prepareExperiment(withMap(file), {});
  CHECK(s.start_surface->measured.summary.filled_in_aperture == 10);
  CHECK(s.start_surface->measured.summary.map_invalid >= 10);

  // A map that covers only a 40 mm square of the Φ80 part (its clear aperture is Φ64).
  const mt::Surface small = mt::makeCenteredSurface(101, 101, 0.4e-3, 0.4e-3);
  const fs::path small_file = scratch("small.gsf");
  mt::io::writeGsf(small, small_file);
  try {
    (void)prepareExperiment(withMap(small_file), {});
    FAIL("a map smaller than the clear aperture must be refused");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find(small_file.string()) == 0);
    CHECK(what.find("cover") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
}

TEST_CASE("path file: the generated path written as CSV runs as the same path", "[inputs][path_file]") {
  ExperimentConfig c = smallCase();
  const ExperimentSetup generated = prepareExperiment(c, {});
  const fs::path file = scratch("path.csv");
  {
    std::ofstream out(file);
    out << "# the small case's raster, point by point\npass, line, x_mm, y_mm, dwell_s\n";
    for (const tp::DwellPoint& p : generated.path.points) {
      out << fmt::format("{}, {}, {:.17g}, {:.17g}, {:.17g}\n", p.pass, p.line,
                         p.position_m.x() * 1e3, p.position_m.y() * 1e3, p.dwell_s);
    }
  }
  const PathFile pf = readPathFile(file.string());
  CHECK(pf.has_pass);
  CHECK(pf.passes == c.removal.path.passes);
  ExperimentConfig imported = c;
  imported.removal.path_file = file.string();
  const ExperimentSetup s = prepareExperiment(imported, {});
  REQUIRE(s.path.points.size() == generated.path.points.size());
  for (std::size_t i = 0; i < s.path.points.size(); ++i) {
    const tp::DwellPoint &a = s.path.points[i], &b = generated.path.points[i];
    REQUIRE((a.position_m - b.position_m).norm() < 1e-15);
    REQUIRE((a.normal - b.normal).norm() < 1e-12);
    REQUIRE((a.feed_direction - b.feed_direction).norm() < 1e-9);
    REQUIRE(a.dwell_s == Approx(b.dwell_s).epsilon(1e-15));
    REQUIRE(a.line == b.line);
    REQUIRE(a.pass == b.pass);
    REQUIRE(a.in_aperture == b.in_aperture);
  }
}

TEST_CASE("path file: bad rows are file:line errors", "[inputs][path_file]") {
  auto errorOf = [](const std::string& name, const std::string& text) -> std::string {
    const fs::path file = scratch(name);
    std::ofstream(file) << text;
    try {
      (void)readPathFile(file.string());
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  CHECK(errorOf("ok.csv", "x_mm,y_mm\n0,0\n1,0\n").empty());
  const std::string nan = errorOf("nan.csv", "x_mm,y_mm\n0,0\n# comment\nnan,1\n");
  CHECK(nan.find("nan.csv:4: x_mm = 'nan' is not a finite number") != std::string::npos);
  CHECK(errorOf("missing.csv", "x_mm,dwell_s\n0,1\n").find("missing.csv:1: the header must name") !=
        std::string::npos);
  CHECK(errorOf("cells.csv", "x_mm,y_mm\n0,0\n1\n").find("cells.csv:3: 1 cells, the header has 2") !=
        std::string::npos);
  CHECK(errorOf("both.csv", "x_mm,y_mm,dwell_s,feed_mm_per_s\n").find("not both") != std::string::npos);
  CHECK(errorOf("unknown.csv", "x_mm,y_mm,speed\n").find("unknown column 'speed'") != std::string::npos);
  CHECK(errorOf("pass.csv", "x_mm,y_mm,pass\n0,0,1\n0,1,0\n").find("pass.csv:3: pass 0 after pass 1") !=
        std::string::npos);
  CHECK(errorOf("empty.csv", "").find("empty") != std::string::npos);
  CHECK(errorOf("header_only.csv", "x_mm,y_mm\n").find("no dwell points") != std::string::npos);
}

TEST_CASE("part placement: keys move the part; an unreachable part is one line", "[inputs][part]") {
  PartKeys keys;
  keys.position_mm[2] = 500.0;
  keys.orientation_deg[2] = 90.0;
  const tp::Placement p = partPlacement(keys);
  CHECK(p.base_T_part.translation().isApprox(Eigen::Vector3d(1.2, 0.0, 0.5)));
  CHECK((p.base_T_part.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  CHECK(partOrientationDeg(p).isApprox(Eigen::Vector3d(0, 0, 90)));

  ExperimentConfig c = smallCase();
  c.part.position_mm[0] = 3000.0;  // 3 m in front of a TX200 (reach 2.19 m)
  try {
    (void)prepareExperiment(c, {});
    FAIL("an unreachable part must be refused");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("out of reach") != std::string::npos);
    CHECK(what.find("dwell point 0 at (x, y)") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
}

TEST_CASE("input keys: relative files resolve against the config's directory", "[inputs][keys]") {
  const fs::path dir = scratch("configs");
  fs::create_directories(dir);
  mt::io::writeGsf(partMap(smallCase()), dir / "map.gsf");
  std::ofstream(dir / "path.csv") << "x_mm,y_mm\n0,0\n1,0\n";
  std::string text =
      readConfigText(std::string(SMOOTHSIM_TEST_DATA_DIR) + "/../../experiments/configs/exp3.toml");
  text.replace(text.find("[surface]"), 9, "[surface]\nfile = \"map.gsf\"\nfile_remove = \"piston,tilt,power\"");
  text.replace(text.find("[part]") == std::string::npos ? text.find("[metrology]") : text.find("[part]"), 0,
               "[part]\nposition_z_mm = 550\n\n");
  const fs::path config = dir / "exp.toml";
  std::ofstream(config) << text;
  const ExperimentConfig c = loadExperimentConfig(config.string());
  CHECK(fs::path(c.removal.surface_file.file) == (dir / "map.gsf").lexically_normal());
  CHECK(c.removal.surface_file.remove == "piston,tilt,power");
  REQUIRE(c.part.position_mm[2]);
  CHECK(*c.part.position_mm[2] == 550.0);
  CHECK(!c.part.position_mm[0]);
}

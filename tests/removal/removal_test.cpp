// Physics tests of the removal module (DESIGN.md §4.4): Preston removal under uniform dwell,
// ripple decay at the Winkler/bridging closed-form rate, path ripple of a Gaussian TIF, the head
// under normal errors, tilt, mass balance, engine A vs engine B, options.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "removal/engine_exact.hpp"
#include "removal/engine_fft.hpp"
#include "removal/initial_surface.hpp"
#include "removal/pad_kernel.hpp"
#include "removal/simulate.hpp"
#include "removal_test_util.hpp"
#include "toolpath/smoothing_path.hpp"

using namespace smoothsim;
using namespace smoothsim::removal;
using removal::test::boxStats;
using removal::test::flatSquare;
using removal::test::sineAmplitude;

namespace {

SimulationOptions smallToolOptions() {
  SimulationOptions o;
  o.tool.pad_diameter_m = 20e-3;
  o.tool.head = HeadType::kPneumatic;
  o.tool.pneumatic_force_N = 5000.0 * o.tool.padArea();  // 5 kPa
  return o;
}

/// Dwell at every pixel of |x|, |y| ≤ half_m (pitch = step = dx): a uniform dwell density.
toolpath::Path everyPixelRaster(double half_m, double dx_m, double feed_m_per_s, int passes) {
  toolpath::PathOptions r;
  r.overrun_m = 0.0;
  r.pitch_m = dx_m;
  r.step_m = dx_m;
  r.feed_m_per_s = feed_m_per_s;
  r.passes = passes;
  return toolpath::planarPath(2.0 * half_m, r);
}

}  // namespace

TEST_CASE("uniform dwell over a flat area removes k_p·p·v̄·t uniformly", "[removal][preston]") {
  SimulationOptions o = smallToolOptions();
  // A plate that follows everything longer than λ_c ≈ 2 mm: the bowl the removal itself digs
  // (tens of mm wide) must not feed back into the pressure here.
  o.tool.plate_bending_stiffness_Nm = 2e-4;
  const double dx = 0.25e-3, feed = 5e-3;
  const metrology::Surface part = flatSquare(25e-3, dx);
  const toolpath::Path path = everyPixelRaster(15e-3, dx, feed, 1);
  const SimulationResult r = simulate(o, part, path);

  const double p = o.tool.pneumatic_force_N / o.tool.padArea();
  const double v = spinMeanSpeed(o.tool);
  const double coverage_s = (dx / feed) * o.tool.padArea() / (dx * dx);
  const double expected = o.process.preston_m2_per_N * p * v * coverage_s;
  const auto box = boxStats(r.removal_m, part, 15e-3 - o.tool.padRadius() - 1e-3);
  REQUIRE(box.n > 500);
  CHECK(box.mean == Approx(expected).epsilon(1e-3));
  CHECK((box.max - box.min) / box.mean < 1e-3);
  CHECK(r.pressure.partial_contact_points == 0);
  CHECK(r.pressure.lift_off_points == 0);
  // The footprint-mean speed of the sampled pad is the closed-form (2/3)ωR (feed 2 % of ωR).
  const PadKernel k = makePadKernel(o.tool, feed, dx, dx);
  CHECK(k.mean_speed_m_per_s == Approx(v).epsilon(1e-3));
  CHECK(k.area_m2 == Approx(o.tool.padArea()).epsilon(1e-4));
}

namespace {
/// Runs `passes` passes of a uniform raster over a sine ripple; returns the fitted decay rate
/// [1/s of coverage] and the closed-form rate k_p·v̄·k_w·T(λ).
std::pair<double, double> rippleDecayRate(const SimulationOptions& o, double wavelength,
                                          double half_part, double half_raster, int passes) {
  const double dx = 0.25e-3, feed = 50e-3;
  metrology::Surface part = flatSquare(half_part, dx);
  RippleSpec ripple;
  ripple.pattern = RipplePattern::kSine;
  ripple.period_m = wavelength;
  ripple.pv_m = 300e-9;
  for (Eigen::Index iy = 0; iy < part.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < part.nx(); ++ix) {
      part.height_m(iy, ix) = rippleHeight(ripple, part.x(ix), part.y(iy));
    }
  }
  const toolpath::Path path = everyPixelRaster(half_raster, dx, feed, passes);
  const double interior = std::max(half_raster - o.tool.padRadius() - 0.5e-3,
                                   wavelength / 2);
  std::vector<double> t{0.0}, log_a{std::log(sineAmplitude(part, wavelength, interior))};
  const double coverage_per_pass = (dx / feed) * o.tool.padArea() / (dx * dx);
  SimulationOptions opts = o;
  opts.engine.snapshot_every_passes = 1;
  const SimulationResult r = simulate(opts, part, path);
  REQUIRE(r.snapshots.size() == static_cast<std::size_t>(passes));
  for (const auto& snap : r.snapshots) {
    t.push_back(coverage_per_pass * (snap.pass + 1));
    log_a.push_back(std::log(sineAmplitude(snap.surface, wavelength, interior)));
  }
  // Least-squares slope of log amplitude against coverage time.
  const double n = static_cast<double>(t.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sl += log_a[i];
    stt += t[i] * t[i];
    stl += t[i] * log_a[i];
  }
  const double fitted = -(n * stl - st * sl) / (n * stt - st * st);
  const PadKernel k = makePadKernel(o.tool, feed, dx, dx);
  const double closed = o.process.preston_m2_per_N * k.mean_speed_m_per_s *
                        o.tool.winklerStiffness() * plateTransfer(o.tool, wavelength);
  return {fitted, closed};
}
}  // namespace

TEST_CASE("a sine ripple under a rigid plate decays at k_p·v·k_w·T", "[removal][smoothing]") {
  SimulationOptions o = smallToolOptions();
  o.tool.plate_bending_stiffness_Nm = 33.0;  // λ_c ≈ 40 mm: T(4 mm) = 0.9999
  REQUIRE(o.tool.criticalWavelength() == Approx(40e-3).epsilon(0.01));
  const auto [fitted, closed] = rippleDecayRate(o, 4e-3, 25e-3, 15e-3, 5);
  CHECK(fitted == Approx(closed).epsilon(0.02));
  // Also the FFT engine's result must not depend on how the path is sliced.
  SimulationOptions fine = o;
  fine.engine.lines_per_slice = 1;
  const auto [fitted_fine, closed_fine] = rippleDecayRate(fine, 4e-3, 25e-3, 15e-3, 2);
  CHECK(fitted_fine == Approx(closed_fine).epsilon(0.02));
}

TEST_CASE("a ripple much longer than λ_c is not smoothed", "[removal][smoothing]") {
  SimulationOptions o = smallToolOptions();
  o.tool.plate_bending_stiffness_Nm = 2e-4;  // λ_c ≈ 2 mm
  REQUIRE(o.tool.criticalWavelength() == Approx(2e-3).epsilon(0.01));
  const double lambda = 20e-3;  // T = 1e-4
  const auto [fitted, closed] = rippleDecayRate(o, lambda, 30e-3, 20e-3, 2);
  const double rigid = closed / plateTransfer(o.tool, lambda);  // the T = 1 rate
  CHECK(std::abs(fitted) < 0.01 * rigid);
  // while a ripple at λ_c itself decays at half the rigid rate (T(λ_c) = 1/2)
  CHECK(plateTransfer(o.tool, o.tool.criticalWavelength()) == Approx(0.5));
}

TEST_CASE("Gaussian TIF on a raster leaves a path ripple PV/z̄ = 4·exp(−2π²σ²/s²)",
          "[removal][raster]") {
  SimulationOptions o = smallToolOptions();
  o.tool.contact_profile = ContactProfile::kGaussian;
  o.tool.gaussian_sigma_m = 2e-3;  // truncated at R = 5σ
  o.tool.spindle_rpm = 0.0;        // a dragged pad: v_rel = feed everywhere
  const double dx = 0.25e-3, pitch = 6e-3;
  const metrology::Surface part = flatSquare(40e-3, dx);
  toolpath::PathOptions spec;
  spec.overrun_m = 10e-3;  // lines out to 30 mm from the centre of the 40 mm square
  spec.pitch_m = pitch;
  spec.step_m = dx;
  spec.feed_m_per_s = 0.1;
  spec.passes = 1;
  const SimulationResult r = simulate(o, part, toolpath::planarPath(40e-3, spec));
  // Across-line profile averaged along the lines over the interior.
  const double half = 12e-3;
  const auto box = boxStats(r.removal_m, part, half);
  std::vector<double> profile;
  for (Eigen::Index iy = 0; iy < part.ny(); ++iy) {
    if (std::abs(part.y(iy)) > half) continue;
    double sum = 0;
    int n = 0;
    for (Eigen::Index ix = 0; ix < part.nx(); ++ix) {
      if (std::abs(part.x(ix)) > half) continue;
      sum += r.removal_m(iy, ix);
      ++n;
    }
    profile.push_back(sum / n);
  }
  const auto [lo, hi] = std::minmax_element(profile.begin(), profile.end());
  const double x = 2 * std::numbers::pi * std::numbers::pi * 4e-6 / (pitch * pitch);
  CHECK((*hi - *lo) / box.mean == Approx(4 * std::exp(-x)).epsilon(0.05));
}

TEST_CASE("normal error changes removal by −K_s·e_n/F, lift-off at e_n ≥ δ0", "[removal][head]") {
  SimulationOptions o;
  o.tool.pad_diameter_m = 20e-3;
  o.tool.spring_stiffness_N_per_m = 800.0;
  o.tool.nominal_compression_m = 2e-3;  // F0 = 1.6 N ≈ 5.1 kPa
  const double f0 = headForce(o.tool, 0.0);
  const double dx = 0.5e-3;
  const metrology::Surface part = flatSquare(20e-3, dx);
  toolpath::PathOptions spec;
  spec.overrun_m = 2e-3;  // lines out to 12 mm
  spec.pitch_m = dx;
  spec.step_m = dx;
  spec.passes = 1;
  const toolpath::Path path = toolpath::planarPath(20e-3, spec);
  auto mean_removal = [&](double e_n, SimulationResult* out = nullptr) {
    std::vector<toolpath::PathError> errors(path.points.size());
    for (auto& e : errors) e.normal_m = e_n;
    SimulationResult r = simulate(o, part, path, errors);
    const double m = boxStats(r.removal_m, part, 1e-3).mean;
    if (out) *out = std::move(r);
    return m;
  };
  const double z0 = mean_removal(0.0);
  REQUIRE(z0 > 0.0);
  for (const double e_n : {-0.4e-3, 0.3e-3, 1.5e-3}) {
    const double relative = mean_removal(e_n) / z0 - 1.0;
    CHECK(relative == Approx(-o.tool.spring_stiffness_N_per_m * e_n / f0).epsilon(1e-6));
  }
  for (const double e_n : {2e-3, 3e-3}) {
    SimulationResult r;
    CHECK(mean_removal(e_n, &r) == 0.0);
    CHECK(r.removal_m.abs().maxCoeff() == 0.0);
    CHECK(r.pressure.lift_off_points == static_cast<long>(path.points.size()));
  }
  // A pneumatic head ignores e_n.
  o.tool.head = HeadType::kPneumatic;
  o.tool.pneumatic_force_N = f0;
  CHECK(mean_removal(1.5e-3) == Approx(z0).epsilon(1e-9));
}

namespace {

/// One dwell of 1 s at the origin of a flat Φ30 square (feed 5 mm/s, so K > 0 over the whole
/// pad): the pressure p = removal/(k_p·dt·K) on the pad pixels (centre on a pixel, so no
/// bilinear splat), χ and the pixel offsets.
struct SingleDwell {
  std::vector<double> x, y, chi, p;
  double dA = 0.0;
  SimulationResult result;
};
SingleDwell singleTiltedDwell(const SimulationOptions& o, double tilt_along, double tilt_across) {
  const double dx = 0.25e-3, feed = 5e-3;
  const metrology::Surface part = flatSquare(15e-3, dx);
  toolpath::Path path;
  path.feed_m_per_s = feed;
  toolpath::DwellPoint pt;
  pt.dwell_s = 1.0;
  path.points.push_back(pt);
  std::vector<toolpath::PathError> errors(1);
  errors[0].tilt_along_rad = tilt_along;
  errors[0].tilt_across_rad = tilt_across;
  SingleDwell s;
  s.result = simulate(o, part, path, errors);
  s.dA = dx * dx;
  const PadKernel k = makePadKernel(o.tool, feed, dx, dx);
  const Eigen::Index c = part.nx() / 2;
  for (Eigen::Index ky = 0; ky < k.weight.rows(); ++ky) {
    for (Eigen::Index kx = 0; kx < k.weight.cols(); ++kx) {
      if (k.weight(ky, kx) <= 0.0) continue;
      const Eigen::Index iy = c + ky - k.half_y, ix = c + kx - k.half_x;
      s.x.push_back(part.x(ix));
      s.y.push_back(part.y(iy));
      s.chi.push_back(k.weight(ky, kx));
      s.p.push_back(s.result.removal_m(iy, ix) /
                    (o.process.preston_m2_per_N * pt.dwell_s * k.speed_weight(ky, kx)));
    }
  }
  return s;
}

/// Least-squares plane p = a + g_x·x + g_y·y over the pixels with |ρ| ≤ radius.
Eigen::Vector3d pressurePlane(const SingleDwell& s, double radius) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (std::hypot(s.x[i], s.y[i]) > radius) continue;
    const Eigen::Vector3d row(1.0, s.x[i], s.y[i]);
    ata += row * row.transpose();
    atb += row * s.p[i];
  }
  return ata.ldlt().solve(atb);
}

/// Σ χ·p·dA: the force the pad carries.
double padForce(const SingleDwell& s) {
  double f = 0.0;
  for (std::size_t i = 0; i < s.p.size(); ++i) f += s.chi[i] * s.p[i] * s.dA;
  return f;
}

}  // namespace

TEST_CASE("backing and pad in series: k_t = k_w·k_b/(k_w + k_b), no backing gives k_w",
          "[removal][tilt]") {
  Tool t;
  CHECK(t.backingStiffness() == Approx(1e8).epsilon(1e-12));
  CHECK(t.tiltStiffness() == Approx(1.0 / (1.0 / t.winklerStiffness() + 1.0 / 1e8)).epsilon(1e-12));
  CHECK(t.tiltStiffness() < t.backingStiffness());
  t.backing_thickness_m = 0.0;
  CHECK(t.tiltStiffness() == t.winklerStiffness());
  CHECK(std::isinf(t.backingStiffness()));
  std::string error;
  CHECK(t.IsValid(&error));
  t.backing_thickness_m = -1e-3;
  CHECK_FALSE(t.IsValid(&error));
  CHECK(error.find("backing_thickness_m") != std::string::npos);
  t.backing_thickness_m = 5e-3;
  t.backing_modulus_Pa = 1e3;
  CHECK_FALSE(t.IsValid(&error));
  CHECK(error.find("backing_modulus_Pa") != std::string::npos);
}

TEST_CASE("a tilted flat pad in full contact has p(x) = F/A + k_t·δθ·x unless gimballed",
          "[removal][tilt]") {
  for (const double backing_m : {10e-3, 0.0}) {  // default backing; rigid holder (k_t = k_w)
    SimulationOptions o = smallToolOptions();
    o.tool.backing_thickness_m = backing_m;
    const double k_t = o.tool.tiltStiffness();
    if (backing_m == 0.0) CHECK(k_t == o.tool.winklerStiffness());
    const double dx = 0.25e-3;
    const double a_c = makePadKernel(o.tool, 5e-3, dx, dx).area_m2;
    const double p0 = o.tool.pneumatic_force_N / a_c;
    const double theta = 0.5 * p0 / (k_t * o.tool.padRadius());  // |g|·R = 0.56·p0
    for (const EngineType engine : {EngineType::kFft, EngineType::kExact}) {
      INFO("backing " << backing_m << " m, engine " << static_cast<int>(engine));
      o.engine.type = engine;
      o.tool.gimballed = false;
      SingleDwell s = singleTiltedDwell(o, theta, 0.5 * theta);
      CHECK(s.result.pressure.partial_contact_points == 0);
      Eigen::Vector3d plane = pressurePlane(s, 0.8 * o.tool.padRadius());
      // Tilt about t_across by θ_along presses +x in; θ_across about t_along lifts +y.
      CHECK(plane(1) == Approx(k_t * theta).epsilon(1e-6));
      CHECK(plane(2) == Approx(-0.5 * k_t * theta).epsilon(1e-6));
      CHECK(plane(0) == Approx(p0).epsilon(1e-6));
      CHECK(padForce(s) == Approx(o.tool.pneumatic_force_N).epsilon(1e-9));
      o.tool.gimballed = true;
      s = singleTiltedDwell(o, theta, 0.5 * theta);
      plane = pressurePlane(s, 0.8 * o.tool.padRadius());
      CHECK(std::abs(plane(1)) < 1e-9 * k_t * theta);
      CHECK(std::abs(plane(2)) < 1e-9 * k_t * theta);
      CHECK(plane(0) == Approx(p0).epsilon(1e-9));
    }
  }
}

TEST_CASE("partial contact starts at k_t·δθ·R = F/A and keeps Σ p dA = F", "[removal][tilt]") {
  SimulationOptions o = smallToolOptions();  // Φ20, 5 kPa; R = 40 pixels: rim pixel at x = −R
  const double dx = 0.25e-3;
  const double p0 = o.tool.pneumatic_force_N / makePadKernel(o.tool, 5e-3, dx, dx).area_m2;
  const double threshold = p0 / (o.tool.tiltStiffness() * o.tool.padRadius());
  CHECK(threshold == Approx(5.03e-3).epsilon(0.01));  // Φ20 at 5 kPa (the Φ40 default: 2.5 mrad)
  for (const EngineType engine : {EngineType::kFft, EngineType::kExact}) {
    INFO("engine " << static_cast<int>(engine));
    o.engine.type = engine;
    const SingleDwell below = singleTiltedDwell(o, 0.999 * threshold, 0.0);
    CHECK(below.result.pressure.partial_contact_points == 0);
    CHECK(below.result.pressure.mean_lifted_fraction == 0.0);
    CHECK(below.result.pressure.mean_contact_fraction == Approx(1.0).epsilon(1e-9));
    CHECK(below.result.pressure.overhang_points == 0);
    CHECK(*std::min_element(below.p.begin(), below.p.end()) > 0.0);
    for (const double factor : {1.001, 4.0}) {
      INFO("tilt / threshold " << factor);
      const SingleDwell above = singleTiltedDwell(o, factor * threshold, 0.0);
      CHECK(above.result.pressure.partial_contact_points == 1);
      // The −x rim lifts: p = 0 there (engine B: to the rounding of its FFT convolutions).
      CHECK(std::abs(*std::min_element(above.p.begin(), above.p.end())) <= 1e-12 * p0);
      CHECK(padForce(above) == Approx(o.tool.pneumatic_force_N).epsilon(1e-9));
    }
  }
  // Far beyond the threshold the engines agree to rounding, the −x side is off.
  o.engine.type = EngineType::kFft;
  const SingleDwell b = singleTiltedDwell(o, 4.0 * threshold, 0.0);
  o.engine.type = EngineType::kExact;
  const SingleDwell a = singleTiltedDwell(o, 4.0 * threshold, 0.0);
  const metrology::Grid& ra = a.result.removal_m;
  const Eigen::Index c = ra.cols() / 2;
  CHECK(ra(c, c - 36) == 0.0);  // x = −9 mm
  CHECK(ra(c, c + 36) > 0.0);
  CHECK((ra - b.result.removal_m).abs().maxCoeff() < 1e-12 * ra.abs().maxCoeff());
  // The lifted share of the pad: the χ-weighted area where p = 0, the same in both engines.
  double lifted = 0.0, total = 0.0;
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    total += a.chi[i];
    if (a.p[i] == 0.0) lifted += a.chi[i];
  }
  CHECK(a.result.pressure.mean_lifted_fraction == Approx(lifted / total).epsilon(1e-12));
  CHECK(a.result.pressure.mean_lifted_fraction > 0.1);
  CHECK(b.result.pressure.mean_lifted_fraction ==
        Approx(a.result.pressure.mean_lifted_fraction).epsilon(1e-9));
}

TEST_CASE("a pad overhanging the part edge carries F on the overlap: F/A_c, counted as overhang",
          "[removal][edge]") {
  SimulationOptions o = smallToolOptions();  // Φ20, 5 kPa
  const double dx = 0.25e-3;
  const metrology::Surface part = flatSquare(15e-3, dx);
  toolpath::Path path;
  path.feed_m_per_s = 5e-3;
  toolpath::DwellPoint pt;
  pt.dwell_s = 1.0;
  pt.position_m = Eigen::Vector3d(15e-3, 0.0, 0.0);  // pad centre on the +x edge column
  path.points.push_back(pt);
  const PadKernel k = makePadKernel(o.tool, path.feed_m_per_s, dx, dx);
  // The pad's columns ix ≤ centre lie on the part: χ summed over them.
  double on_part = 0.0, on_part_speed = 0.0;
  for (Eigen::Index ky = 0; ky < k.weight.rows(); ++ky) {
    for (Eigen::Index kx = 0; kx <= k.half_x; ++kx) {
      on_part += k.weight(ky, kx);
      on_part_speed += k.speed_weight(ky, kx);
    }
  }
  const double fraction = on_part * dx * dx / k.area_m2;
  // Half the pad plus half its centre column (dx·2R of πR²).
  CHECK(fraction == Approx(0.5 + dx / (std::numbers::pi * o.tool.padRadius())).epsilon(1e-3));
  for (const EngineType engine : {EngineType::kFft, EngineType::kExact}) {
    INFO("engine " << static_cast<int>(engine));
    o.engine.type = engine;
    const SimulationResult r = simulate(o, part, path);
    CHECK(r.pressure.overhang_points == 1);
    CHECK(r.pressure.mean_contact_fraction == Approx(fraction).epsilon(1e-9));
    CHECK(r.pressure.mean_pressure_Pa ==
          Approx(o.tool.pneumatic_force_N / (fraction * k.area_m2)).epsilon(1e-9));
    CHECK(r.pressure.mean_on_part_pressure_Pa == 0.0);
    CHECK(r.pressure.partial_contact_points == 0);
    // Mass balance on the overlap: volume = k_p·F·v̄_overlap·dt.
    CHECK(r.summary.passes.back().removed_volume_m3 ==
          Approx(o.process.preston_m2_per_N * o.tool.pneumatic_force_N *
                 (on_part_speed / on_part) * pt.dwell_s)
              .epsilon(1e-9));
  }
}

TEST_CASE("mass balance: removed volume = Σ k_p·F·v̄·dt in full contact", "[removal][mass]") {
  SimulationOptions o;
  o.tool.pad_diameter_m = 10e-3;
  o.tool.spring_stiffness_N_per_m = 200.0;  // F0 = 0.4 N = 5.1 kPa on Φ10
  // Small k_p: the nm-deep bowl the run digs feeds back into the pressure only at ~1e-7.
  o.process.preston_m2_per_N = 1e-13;
  InitialSurfaceSpec spec;
  spec.part_diameter_m = 40e-3;
  spec.spacing_m = 0.25e-3;
  spec.ripple.pattern = RipplePattern::kNone;
  const metrology::Surface part = makeInitialSurface(spec);
  toolpath::PathOptions rs;
  rs.overrun_m = 0.0;
  rs.pitch_m = 2e-3;
  rs.step_m = 0.5e-3;
  rs.passes = 2;
  rs.pass_shift_fraction = 0.37;
  const toolpath::Path path = toolpath::planarPath(18e-3, rs);
  std::vector<toolpath::PathError> errors(path.points.size());
  double expected = 0.0;
  const PadKernel k = makePadKernel(o.tool, rs.feed_m_per_s, spec.spacing_m,
                                    spec.spacing_m);
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const double s = static_cast<double>(i);
    errors[i].normal_m = 0.8e-3 * std::sin(0.013 * s);
    errors[i].along_m = 0.3e-3 * std::cos(0.007 * s);
    errors[i].across_m = 0.2e-3 * std::sin(0.011 * s);
    expected += o.process.preston_m2_per_N * headForce(o.tool, errors[i].normal_m) *
                k.mean_speed_m_per_s * path.points[i].dwell_s;
  }
  for (const EngineType engine : {EngineType::kFft, EngineType::kExact}) {
    o.engine.type = engine;
    const SimulationResult r = simulate(o, part, path, errors);
    const double volume = r.removal_m.sum() * spec.spacing_m * spec.spacing_m;
    INFO("engine " << static_cast<int>(engine) << " volume/expected - 1 = " << volume / expected - 1);
    CHECK(volume == Approx(expected).epsilon(1e-6));
    CHECK(r.summary.passes.back().removed_volume_m3 == Approx(volume).epsilon(1e-12));
    CHECK(r.pressure.partial_contact_points == 0);
  }
}

namespace {

/// A Φ40 mm part under a rigid-holder Φ20 pad, two crossed passes with offset, gradient and tilt
/// errors (some pads lose contact): the engines' agreement case.
struct PathErrorCase {
  metrology::Surface part;
  SimulationOptions options;
  toolpath::Path path;
  std::vector<toolpath::PathError> errors;
};

PathErrorCase pathErrorCase() {
  PathErrorCase c;
  InitialSurfaceSpec spec = InitialSurfaceSpec::ExperimentI();
  spec.part_diameter_m = 40e-3;
  spec.spacing_m = 0.25e-3;
  c.part = makeInitialSurface(spec);
  SimulationOptions& o = c.options;
  o.tool.pad_diameter_m = 20e-3;
  o.tool.spring_stiffness_N_per_m = 800.0;  // 5.1 kPa
  o.tool.backing_thickness_m = 0.0;  // rigid holder: 0.1 mrad tilts reach partial contact
  o.process.preston_m2_per_N = 1.6e-12;
  toolpath::PathOptions rs;
  rs.overrun_m = 8e-3;  // lines out to 28 mm from the centre of the Φ40 part
  rs.pitch_m = 4e-3;
  rs.step_m = 0.5e-3;
  rs.passes = 2;
  rs.pass_rotation_rad = std::numbers::pi / 2;
  c.path = toolpath::planarPath(40e-3, rs);
  c.errors.resize(c.path.points.size());
  for (std::size_t i = 0; i < c.errors.size(); ++i) {
    const Eigen::Vector3d& q = c.path.points[i].position_m;
    c.errors[i].normal_m = 0.3e-3 + 10e-3 * q.x();        // offset + gradient
    c.errors[i].across_m = 0.2e-3 + 5e-3 * q.y();
    c.errors[i].tilt_along_rad = 1e-4 * (0.5 + 20 * q.y());  // some pads lose contact
  }
  return c;
}

}  // namespace

TEST_CASE("engines A and B agree on a Φ40 mm part with path errors", "[removal][engines]") {
  PathErrorCase c = pathErrorCase();
  const metrology::Surface& part = c.part;
  const toolpath::Path& path = c.path;
  const std::vector<toolpath::PathError>& errors = c.errors;
  SimulationOptions& o = c.options;
  o.engine.type = EngineType::kFft;
  const SimulationResult b = simulate(o, part, path, errors);
  o.engine.type = EngineType::kExact;
  const SimulationResult a = simulate(o, part, path, errors);
  const double n = static_cast<double>(part.validCount());
  const auto rms = [&](const metrology::Grid& g) {
    return std::sqrt(part.valid.select(g.square(), 0.0).sum() / n);
  };
  const double removal_rms = rms(a.removal_m);
  const double diff_rms = rms(a.removal_m - b.removal_m);
  INFO("removal rms " << removal_rms * 1e9 << " nm, A-B rms " << diff_rms * 1e9 << " nm, "
                      << a.summary.BriefReport() << " | " << b.summary.BriefReport());
  CHECK(diff_rms <= 0.01 * removal_rms);
  // The difference is also small against the ripple-driven part (removal about its mean).
  const double mean = part.valid.select(a.removal_m, 0.0).sum() / n;
  CHECK(diff_rms <= 0.05 * rms(part.valid.select(a.removal_m - mean, 0.0)));
  CHECK(a.pressure.partial_contact_points > 0);
  CHECK(b.pressure.partial_contact_points ==
        Approx(a.pressure.partial_contact_points).epsilon(0.05));
  CHECK(a.pressure.lift_off_points == b.pressure.lift_off_points);
  CHECK(a.pressure.contact_points == b.pressure.contact_points);
  // Bit-reproducible: the same run again gives the same bits.
  o.engine.type = EngineType::kFft;
  const SimulationResult b2 = simulate(o, part, path, errors);
  CHECK((b2.removal_m == b.removal_m).all());
}

// Another FFT plan of the same sizes rounds differently (metrology/fft.hpp, "Plans and wisdom":
// the shipped wisdom's plans replace FFTW_ESTIMATE's for the listed sizes). Through 2 passes of
// partial contact that moves engine B's removal only in the last digits: stated bound 1e-12 of
// the removal rms (measured 2026-12-17: 2.2e-16), and the same contact counts. (Over the 12
// passes of an experiment the partial-contact decisions amplify it: `experiment run all` with
// the shipped wisdom moves summary.json's numbers by at most 2.4e-8, BENCHMARKS.md.)
TEST_CASE("engine B: another FFT plan moves the removal by < 1e-12 of its rms", "[removal][engines]") {
  PathErrorCase c = pathErrorCase();
  c.options.engine.type = EngineType::kFft;
  c.options.engine.fft_measure = false;  // FFTW_ESTIMATE (no wisdom lists these sizes)
  const SimulationResult estimate = simulate(c.options, c.part, c.path, c.errors);
  c.options.engine.fft_measure = true;   // FFTW_MEASURE: plans chosen by timing
  const SimulationResult measured = simulate(c.options, c.part, c.path, c.errors);
  const double n = static_cast<double>(c.part.validCount());
  const auto rms = [&](const metrology::Grid& g) {
    return std::sqrt(c.part.valid.select(g.square(), 0.0).sum() / n);
  };
  const double removal_rms = rms(estimate.removal_m);
  const double diff_rms = rms(estimate.removal_m - measured.removal_m);
  INFO("removal rms " << removal_rms * 1e9 << " nm, difference rms " << diff_rms * 1e9 << " nm");
  CHECK(diff_rms <= 1e-12 * removal_rms);
  CHECK(estimate.pressure.partial_contact_points == measured.pressure.partial_contact_points);
  CHECK(estimate.pressure.lift_off_points == measured.pressure.lift_off_points);
}

TEST_CASE("options validation names the field", "[removal][options]") {
  std::string error;
  SimulationOptions o;
  CHECK(o.IsValid(&error));
  CHECK(o.tool.padArea() * 5000.0 == Approx(headForce(o.tool, 0.0)).epsilon(1e-3));
  CHECK(spinMeanSpeed(o.tool) > 0.1);
  CHECK(spinMeanSpeed(o.tool) < 1.0);
  CHECK(o.tool.criticalWavelength() == Approx(10e-3).epsilon(0.02));
  auto expect_error = [&](SimulationOptions bad, const std::string& field) {
    std::string e;
    CHECK_FALSE(bad.IsValid(&e));
    CHECK(e.find(field) != std::string::npos);
  };
  SimulationOptions bad = o;
  bad.tool.pad_diameter_m = 1e-3;
  expect_error(bad, "tool.pad_diameter_m");
  bad = o;
  bad.tool.spring_stiffness_N_per_m = 1e5;  // 160 kPa
  expect_error(bad, "nominal pressure");
  bad = o;
  bad.tool.orbit_radius_m = 15e-3;
  expect_error(bad, "tool.orbit_radius_m");
  bad = o;
  bad.process.preston_m2_per_N = 1e-9;
  expect_error(bad, "process.preston_m2_per_N");
  bad = o;
  bad.engine.max_contact_iterations = 0;
  expect_error(bad, "engine.max_contact_iterations");
  bad = o;
  bad.engine.lines_per_slice = 0;
  expect_error(bad, "engine.lines_per_slice");
  bad = o;
  bad.tool.contact_profile = ContactProfile::kGaussian;
  bad.tool.gaussian_sigma_m = 0.0;
  expect_error(bad, "tool.gaussian_sigma_m");

  // Boundary errors of simulate().
  const metrology::Surface part = flatSquare(10e-3, 0.5e-3);
  toolpath::Path path;
  path.points.resize(3);
  std::vector<toolpath::PathError> two(2);
  CHECK_THROWS_AS(simulate(o, part, path, two), std::invalid_argument);
  path.points[1].dwell_s = -1.0;
  CHECK_THROWS_AS(simulate(o, part, path), std::invalid_argument);
  SimulationOptions invalid = o;
  invalid.process.preston_m2_per_N = 0.0;
  path.points[1].dwell_s = 0.0;
  CHECK_THROWS_WITH(simulate(invalid, part, path), Catch::Contains("process.preston_m2_per_N"));
  InitialSurfaceSpec spec;
  spec.spacing_m = 0.0;
  CHECK_FALSE(spec.IsValid(&error));
  CHECK(error.find("spacing_m") != std::string::npos);
}

TEST_CASE("head force and plate transfer closed forms", "[removal][tool]") {
  Tool t;
  CHECK(headForce(t, 0.0) == Approx(t.spring_stiffness_N_per_m * t.nominal_compression_m));
  CHECK(headForce(t, t.nominal_compression_m) == 0.0);
  CHECK(headForce(t, 1.0) == 0.0);
  CHECK(plateTransfer(t, t.criticalWavelength()) == Approx(0.5));
  CHECK(plateTransfer(t, 0.5 * t.criticalWavelength()) == Approx(16.0 / 17.0));
  CHECK(plateTransferAtFrequency(t, 1.0 / (2 * t.criticalWavelength())) == Approx(1.0 / 17.0));
  CHECK(plateTransferAtFrequency(t, 0.0) == 0.0);
  CHECK(t.criticalWavelength() ==
        Approx(2 * std::numbers::pi *
               std::pow(t.plate_bending_stiffness_Nm / (t.pad_modulus_Pa / t.pad_thickness_m),
                        0.25)));
}

TEST_CASE("initial surfaces: the experiments' ripples and a seeded power-law background",
          "[removal][initial]") {
  InitialSurfaceSpec s = InitialSurfaceSpec::ExperimentI();
  s.part_diameter_m = 40e-3;
  s.background.rms_m = 0.0;
  const metrology::Surface ripple = makeInitialSurface(s);
  const double pv = ripple.valid.select(ripple.height_m, -1.0).maxCoeff() -
                    ripple.valid.select(ripple.height_m, 1.0).minCoeff();
  CHECK(pv == Approx(300e-9).epsilon(1e-3));
  CHECK(ripple.height_m(ripple.ny() / 2, ripple.nx() / 2 + 5) ==
        Approx(150e-9 * std::sin(2 * std::numbers::pi * 1e-3 / 4e-3)));
  CHECK(ripple.valid(0, 0) == false);
  CHECK(ripple.height_m(0, 0) == 0.0);
  const double r_max = 20e-3;
  CHECK(ripple.valid(ripple.ny() / 2, 0) == (std::abs(ripple.x(0)) <= r_max));

  s.ripple.pattern = RipplePattern::kNone;
  s.background.rms_m = 5e-9;
  const metrology::Surface a = makeInitialSurface(s);
  const metrology::Surface b = makeInitialSurface(s);
  s.background.seed = 2;
  const metrology::Surface c = makeInitialSurface(s);
  const double n = static_cast<double>(a.validCount());
  const double mean = a.valid.select(a.height_m, 0.0).sum() / n;
  CHECK(mean == Approx(0.0).margin(1e-15));
  CHECK(std::sqrt(a.valid.select(a.height_m.square(), 0.0).sum() / n) == Approx(5e-9));
  CHECK((a.height_m == b.height_m).all());
  CHECK((a.height_m - c.height_m).abs().maxCoeff() > 1e-9);

  for (const auto& preset : {InitialSurfaceSpec::ExperimentI(), InitialSurfaceSpec::ExperimentII(),
                             InitialSurfaceSpec::ExperimentIII()}) {
    std::string error;
    CHECK(preset.IsValid(&error));
  }
  CHECK(InitialSurfaceSpec::ExperimentIII().ripple.period_m == 4.4e-3);
}

TEST_CASE("The initial surface's grid is bounded before anything is allocated", "[removal][limits]") {
  InitialSurfaceSpec spec = InitialSurfaceSpec::ExperimentI();  // Φ150
  std::string error;
  spec.spacing_m = 0.037e-3;  // n = 4056: 16.45 M px, just under 2^24
  CHECK(spec.IsValid(&error));
  spec.spacing_m = 1e-6;      // n = 150001: 2.25e10 px
  CHECK_FALSE(spec.IsValid(&error));
  CHECK(error == "spacing_m: 1e-06 asks for 2.25e+10 pixels (150001 per side) over the 0.15 m "
                 "part, above max_grid_pixels = 16777216");
  spec.spacing_m = 1e-300;    // the count itself would overflow an integer
  CHECK_FALSE(spec.IsValid(&error));
  CHECK_THAT(error, Catch::StartsWith("spacing_m: 1e-300 asks for inf pixels (1.5e+299 per side)"));
  CHECK_THROWS_AS(makeInitialSurface(spec), std::invalid_argument);
  spec.spacing_m = 1e-6;
  spec.max_grid_pixels = std::uint64_t{1} << 36;  // a larger machine may allow it
  CHECK(spec.IsValid(&error));
}

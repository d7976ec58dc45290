// The evaluation pipeline (evaluate.hpp): remove terms → band-pass → statistics in the aperture.
#include "metrology/evaluate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace smoothsim::metrology;

namespace {

// A Φ100 mm part on a 0.25 mm grid: tilt + power (removed), a 4 mm ripple of amplitude 20 nm
// (in band) and a 0.5 mm ripple of 5 nm (out of band).
Surface part(bool with_form = true) {
  Surface s = makeCenteredSurface(440, 440, 0.25e-3, 0.25e-3);
  s.valid = circularMask(s, {0.0, 0.0}, 100e-3);
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) {
      const double x = s.x(ix);
      const double y = s.y(iy);
      const double form = with_form ? 2e-6 + 3e-5 * x - 1e-5 * y + 4e-4 * (x * x + y * y) : 0.0;
      const double z = form + 20e-9 * std::sin(2.0 * std::numbers::pi * x / 4e-3) +
                       5e-9 * std::sin(2.0 * std::numbers::pi * y / 0.5e-3);
      s.height_m(iy, ix) = s.valid(iy, ix) ? z : 0.0;
    }
  }
  return s;
}

}  // namespace

TEST_CASE("evaluate: remove piston/tilt/power, band-pass 1-10 mm, statistics in 80 % aperture",
          "[evaluate]") {
  const Surface s = part();
  EvaluateOptions o;
  o.remove_terms = fringeTermsByName("piston,tilt,power");
  o.aperture = ApertureSpec::fraction(0.8);
  o.psd_source = PsdSource::kDetrendedInAperture;
  std::string why;
  REQUIRE(o.IsValid(&why));
  const Evaluation e = evaluate(s, o);
  CHECK(e.aperture.outer_diameter_m == Approx(80e-3).margin(0.25e-3));
  CHECK(e.statistics.n_valid == e.aperture.mask.count());
  // Only the 4 mm ripple is left: rms a/√2, PV ≈ 2a (edge ringing of the disk stays outside 80 %).
  CHECK(e.statistics.rms_m == Approx(20e-9 / std::sqrt(2.0)).epsilon(0.02));
  CHECK(e.statistics.pv_m == Approx(40e-9).epsilon(0.1));
  CHECK(std::abs(e.statistics.mean_m) < 1e-9);
  REQUIRE(e.pvr);
  CHECK(e.pvr->pvr_m >= e.pvr->fit_pv_m);
  REQUIRE(e.psd);
  Eigen::Index peak = 0;
  e.psd->psd_m2m.maxCoeff(&peak);
  CHECK(e.psd->frequency_cpm(peak) == Approx(1.0 / 4e-3).margin(e.psd->df_cpm));
  // The conventions say what was done.
  CHECK(e.conventions.removed.find("piston,tilt,power") != std::string::npos);
  CHECK(e.conventions.filter.find("1 mm to 10 mm") != std::string::npos);
  CHECK(e.conventions.rms.find("standard deviation about the mean") != std::string::npos);
  CHECK(e.conventions.aperture.find("80 %") != std::string::npos);
  CHECK(e.conventions.pvr.find("37-term Fringe Zernike") != std::string::npos);
  CHECK(e.conventions.psd.find("detrended (unfiltered)") != std::string::npos);

  // Without the filter both ripples are left: the statistics are those of the ripples alone
  // over the same pixels (the form is removed exactly; the ripples barely project on Z1..Z4).
  o.bandpass.reset();
  o.compute_pvr = false;
  const Evaluation raw = evaluate(s, o);
  const Statistics ripples = statistics(part(false), e.aperture.mask);
  CHECK(raw.statistics.rms_m == Approx(ripples.rms_m).epsilon(2e-3));
  CHECK(raw.statistics.pv_m == Approx(ripples.pv_m).epsilon(1e-2));
  CHECK_FALSE(raw.pvr);
  CHECK(raw.conventions.filter == "no filter");
}

TEST_CASE("evaluate rejects bad options naming the field", "[evaluate]") {
  const Surface s = part();
  EvaluateOptions o;
  o.remove_terms = {0};
  CHECK_THROWS_WITH(evaluate(s, o), Catch::Contains("remove_terms"));
  o = EvaluateOptions{};
  o.bandpass->low_wavelength_m = -1.0;
  CHECK_THROWS_WITH(evaluate(s, o), Catch::Contains("low_wavelength_m"));
  o = EvaluateOptions{};
  ApertureSpec far = ApertureSpec::diameter(1e-3);
  far.centre_m = Eigen::Vector2d(1.0, 1.0);
  o.aperture = far;
  CHECK_THROWS_WITH(evaluate(s, o), Catch::Contains("no valid pixel"));
}

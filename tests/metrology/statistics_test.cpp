// PV, rms, mean and PVr (statistics.hpp).
#include "metrology/aperture.hpp"
#include "metrology/statistics.hpp"
#include "metrology/zernike.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace smoothsim::metrology;

TEST_CASE("statistics over a mask: mean, population rms, PV", "[statistics]") {
  Surface s = makeCenteredSurface(5, 2, 1e-3, 1e-3);
  s.height_m << 1, 2, 3, 4, 100, -1, 0, 7, 8, 9;
  s.height_m *= 1e-9;
  s.valid(0, 4) = false;  // the 100 is invalid
  Mask m = Mask::Constant(2, 5, true);
  m(1, 0) = false;  // the −1 is outside the mask
  const Statistics st = statistics(s, m);
  CHECK(st.n_valid == 8);
  const double mean = (1 + 2 + 3 + 4 + 0 + 7 + 8 + 9) / 8.0;
  double ss = 0.0;
  for (double v : {1, 2, 3, 4, 0, 7, 8, 9}) ss += (v - mean) * (v - mean);
  CHECK(st.mean_m == Approx(mean * 1e-9).epsilon(1e-14));
  CHECK(st.rms_m == Approx(std::sqrt(ss / 8.0) * 1e-9).epsilon(1e-14));
  CHECK(st.pv_m == Approx(9e-9).epsilon(1e-14));
  CHECK(st.min_m == 0.0);
  CHECK(statistics(s).n_valid == 9);
  CHECK_THROWS_AS(statistics(s, Mask::Constant(2, 5, false)), std::invalid_argument);
  CHECK_THROWS_AS(statistics(s, Mask::Constant(3, 5, true)), std::invalid_argument);
}

TEST_CASE("rms is stable against a large offset (std about the mean)", "[statistics]") {
  Surface s = makeCenteredSurface(300, 200, 1e-3, 1e-3);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0.0, 1e-9);
  for (Eigen::Index i = 0; i < s.height_m.size(); ++i) s.height_m.data()[i] = normal(rng);
  const double rms = statistics(s).rms_m;
  s.height_m += 0.01;  // 10 mm offset, 7 orders of magnitude above the rms
  CHECK(statistics(s).rms_m == Approx(rms).epsilon(1e-6));
}

TEST_CASE("PVr of a pure low-order Zernike surface equals its PV", "[statistics]") {
  Surface s = makeCenteredSurface(201, 201, 0.3e-3, 0.3e-3);
  const UnitDisk disk{{0.0, 0.0}, 28e-3};
  s.valid = circularMask(s, disk.centre_m, 2.0 * disk.radius_m);
  const std::vector<int> terms = {4, 5, 9, 16};
  Eigen::VectorXd c(4);
  c << 40e-9, -15e-9, 10e-9, 3e-9;
  s.height_m = s.valid.select(evaluateZernike(s, disk, terms, c), 0.0);
  const Statistics st = statistics(s);
  const PvrResult r = pvr(s, s.valid, disk);
  CHECK(r.residual_rms_m < 1e-12 * st.pv_m);
  CHECK(r.pvr_m == Approx(st.pv_m).epsilon(1e-9));
  CHECK(r.fit.terms.size() == 37);

  // Add noise: PVr = PV(fit) + 3 rms(residual), and it is far below the noisy PV.
  std::mt19937_64 rng(17);
  std::normal_distribution<double> normal(0.0, 4e-9);
  for (Eigen::Index i = 0; i < s.height_m.size(); ++i) {
    if (s.valid.data()[i]) s.height_m.data()[i] += normal(rng);
  }
  const PvrResult rn = pvr(s, s.valid, disk);
  CHECK(rn.pvr_m == Approx(rn.fit_pv_m + 3.0 * rn.residual_rms_m).epsilon(1e-15));
  CHECK(rn.residual_rms_m == Approx(4e-9).epsilon(0.03));
  CHECK(rn.fit_pv_m == Approx(st.pv_m).epsilon(0.02));
  CHECK(rn.pvr_m < statistics(s).pv_m);
}

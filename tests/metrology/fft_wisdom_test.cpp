// The FFTW wisdom shipped with the project (metrology/fft.hpp, "Plans and wisdom"): it covers
// every size bench/fftw_wisdom_sizes.txt lists, its plans are correct transforms, and they agree
// with FFTW_ESTIMATE's plans to the stated tolerance (they round differently, not worse).

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "metrology/fft.hpp"

using namespace smoothsim::metrology;

namespace {

struct ListedSize {
  std::string kind;
  Eigen::Index a = 0, b = 0;
};

std::vector<ListedSize> listedSizes() {
  const std::string path = std::string(SMOOTHSIM_DATA_DIR) + "/../bench/fftw_wisdom_sizes.txt";
  std::ifstream in(path);
  REQUIRE(in.good());
  std::vector<ListedSize> sizes;
  for (std::string line; std::getline(in, line);) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    ListedSize s;
    if (fields >> s.kind >> s.a >> s.b) sizes.push_back(s);
  }
  return sizes;
}

RealGrid sample(Eigen::Index ny, Eigen::Index nx) {
  RealGrid g(ny, nx);
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      const auto i = static_cast<double>(iy * nx + ix);
      g(iy, ix) = std::sin(0.37 * i) + 0.5 * std::cos(0.011 * i * i / static_cast<double>(nx)) +
                  1e-3 * static_cast<double>(ix);
    }
  }
  return g;
}

/// Restores the shipped wisdom however the test ends (other test cases may share the process).
struct RestoreShippedWisdom {
  ~RestoreShippedWisdom() {
    forgetFftWisdom();
    importFftWisdom(shippedFftWisdom());
  }
};

}  // namespace

TEST_CASE("shipped FFTW wisdom: FFTW accepts it and it holds a plan for every listed size") {
  REQUIRE_FALSE(shippedFftWisdom().empty());
  CHECK(importFftWisdom(shippedFftWisdom()));
  const std::vector<ListedSize> sizes = listedSizes();
  REQUIRE(sizes.size() >= 50);
  for (const ListedSize& s : sizes) {
    INFO(s.kind << " " << s.a << " x " << s.b);
    if (s.kind == "fft2d") {
      CHECK_NOTHROW(Fft2d(s.a, s.b, FftRigour::kFromWisdom));
    } else if (s.kind == "rows") {
      CHECK_NOTHROW(RowFft(s.a, s.b, FftRigour::kFromWisdom));
    } else {
      REQUIRE(s.kind == "cols");
      CHECK_NOTHROW(ColumnFft(s.a, s.b, FftRigour::kFromWisdom));
    }
  }
  // A size nobody listed has no wisdom: the constructor names the size.
  CHECK_THROWS_WITH(Fft2d(997, 991, FftRigour::kFromWisdom),
                    Catch::Contains("997 x 991") && Catch::Contains("no FFTW_PATIENT wisdom"));
}

TEST_CASE("shipped FFTW wisdom: damaged or foreign wisdom is rejected and changes nothing") {
  RestoreShippedWisdom restore;
  std::string damaged(shippedFftWisdom());
  damaged.resize(damaged.size() / 2);
  CHECK_FALSE(importFftWisdom(damaged));
  CHECK_FALSE(importFftWisdom("(fftw-2.1.5 fftw_wisdom #x1 #x2 #x3 #x4)"));
  CHECK_FALSE(importFftWisdom(""));
  CHECK_NOTHROW(Fft2d(784, 784, FftRigour::kFromWisdom));
  forgetFftWisdom();
  CHECK_THROWS_AS(Fft2d(784, 784, FftRigour::kFromWisdom), std::runtime_error);
}

// The tolerance: FFTW's transforms have a relative rms error of O(ε·log N) (Frigo & Johnson
// 2005); two correct plans of one size differ by about that. For the listed sizes (up to
// 960², forward spectra of order 1e5) the largest difference of a spectrum bin is stated as
// 1e-14 of the largest bin, ≈ 45 ε; measured (2026-12-17, all 54 sizes): 2.9e-16, ≈ 1.3 ε.
TEST_CASE("shipped FFTW wisdom: its plans agree with FFTW_ESTIMATE's within 1e-14 of the peak") {
  RestoreShippedWisdom restore;
  constexpr double kTolerance = 1e-14;
  for (const ListedSize& s : listedSizes()) {
    if (s.kind != "fft2d") continue;
    INFO(s.a << " x " << s.b);
    const RealGrid x = sample(s.a, s.b);
    ComplexGrid from_wisdom, from_estimate;
    RealGrid back;
    {
      importFftWisdom(shippedFftWisdom());
      Fft2d plan(s.a, s.b, FftRigour::kFromWisdom);
      plan.forward(x, from_wisdom);
      plan.inverse(from_wisdom, back);  // a correct transform: inverse(forward(x)) = N·x
      const double n = static_cast<double>(s.a * s.b);
      CHECK((back / n - x).abs().maxCoeff() <= 1e-13 * x.abs().maxCoeff());
    }
    {
      forgetFftWisdom();
      Fft2d plan(s.a, s.b, FftRigour::kEstimate);
      plan.forward(x, from_estimate);
    }
    const double peak = from_estimate.abs().maxCoeff();
    const double diff = (from_wisdom - from_estimate).abs().maxCoeff() / peak;
    INFO("relative difference " << diff);
    CHECK(diff <= kTolerance);
  }
}

// Fft2d (metrology/fft.hpp): the new-array executes give the same bits as the buffer executes.

#include <catch2/catch.hpp>

#include <cmath>

#include "metrology/fft.hpp"

using namespace smoothsim::metrology;

namespace {

RealGrid sample(Eigen::Index ny, Eigen::Index nx) {
  RealGrid g(ny, nx);
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      const auto i = static_cast<double>(iy * nx + ix);
      g(iy, ix) = std::sin(0.37 * i) + 1e-3 * static_cast<double>(ix);
    }
  }
  return g;
}

}  // namespace

TEST_CASE("Fft2d::executeForwardFrom equals a copy into realBuffer + executeForward, bit for bit",
          "[metrology][fft]") {
  for (const auto& [ny, nx] : {std::pair<Eigen::Index, Eigen::Index>{12, 10}, {35, 48}, {7, 9}}) {
    INFO(ny << " x " << nx);
    Fft2d fft(ny, nx);
    const RealGrid in = sample(ny, nx);
    fft.realBuffer() = in;
    fft.executeForward();
    const ComplexGrid reference = fft.spectrumBuffer();

    fft.realBuffer().setConstant(-7.0);
    fft.spectrumBuffer().setZero();
    fft.executeForwardFrom(in);
    CHECK((ComplexGrid(fft.spectrumBuffer()) == reference).all());
    CHECK((in == sample(ny, nx)).all());  // the input is preserved

    // A block of a larger grid (not contiguous) and a map shifted by one double (another
    // alignment) take the copy path and still give the same bits.
    RealGrid wide = RealGrid::Zero(ny, nx + 3);
    wide.leftCols(nx) = in;
    fft.spectrumBuffer().setZero();
    fft.executeForwardFrom(wide.leftCols(nx));
    CHECK((ComplexGrid(fft.spectrumBuffer()) == reference).all());
    Eigen::Array<double, Eigen::Dynamic, 1> storage(ny * nx + 1);
    Eigen::Map<RealGrid> shifted(storage.data() + 1, ny, nx);
    shifted = in;
    fft.spectrumBuffer().setZero();
    fft.executeForwardFrom(shifted);
    CHECK((ComplexGrid(fft.spectrumBuffer()) == reference).all());

    CHECK_THROWS_AS(fft.executeForwardFrom(RealGrid::Zero(ny + 1, nx)), std::invalid_argument);
  }
}

TEST_CASE("Fft2d::executeInverseInto equals executeInverse + a copy of realBuffer, bit for bit",
          "[metrology][fft]") {
  Fft2d fft(20, 18);
  const RealGrid in = sample(20, 18);
  fft.executeForwardFrom(in);
  const ComplexGrid spectrum = fft.spectrumBuffer();
  fft.executeInverse();  // destroys the spectrum
  const RealGrid reference = fft.realBuffer();
  CHECK((reference / (20.0 * 18.0) - in).abs().maxCoeff() < 1e-12);

  fft.spectrumBuffer() = spectrum;
  fft.realBuffer().setConstant(-7.0);
  RealGrid out(20, 18);
  fft.executeInverseInto(out);
  CHECK((out == reference).all());
  // A block of a wider grid (not contiguous) takes the copy path.
  RealGrid wide = RealGrid::Zero(20, 21);
  fft.spectrumBuffer() = spectrum;
  fft.executeInverseInto(wide.leftCols(18));
  CHECK((wide.leftCols(18) == reference).all());
  CHECK((wide.rightCols(3) == 0.0).all());
  CHECK_THROWS_AS(fft.executeInverseInto(wide), std::invalid_argument);
}

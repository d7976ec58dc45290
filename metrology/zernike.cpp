#include "metrology/zernike.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace smoothsim::metrology {
namespace {

// One Fringe term as used by the evaluator: Z = P(ρ²)·Re/Im((u + iv)^|m|), where
// P(ρ²) = R_n^|m|(ρ)/ρ^|m| is a polynomial in ρ² (n − |m| is even). This avoids atan2 and the
// 0/0 at the centre.
struct Term {
  int n = 0;
  int m = 0;  // signed: > 0 cosine, < 0 sine
  int abs_m = 0;
  std::array<double, 7> poly{};  // coefficients of (ρ²)^0 .. (ρ²)^6
  int degree = 0;                // highest power of ρ² used
};

double factorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

ZernikeOrder orderOf(int j) {
  if (j < 1 || j > kFringeTermCount) {
    throw std::invalid_argument("Fringe Zernike index " + std::to_string(j) +
                                " out of range, expected 1..37");
  }
  // Groups g = (n + |m|)/2 = 0..5; inside a group |m| runs from g down to 0 (n = 2g − |m|), cos
  // then sin. That gives Z1..Z36; the Fringe set ends with the m = 0 term of group 6 only.
  if (j == kFringeTermCount) return {12, 0};
  int index = 0;
  for (int g = 0;; ++g) {
    for (int am = g; am >= 0; --am) {
      const int n = 2 * g - am;
      for (int sign : {1, -1}) {
        if (am == 0 && sign < 0) continue;
        if (++index == j) return {n, sign * am};
      }
    }
  }
}

Term makeTerm(int j) {
  Term t;
  const ZernikeOrder o = orderOf(j);
  t.n = o.n;
  t.m = o.m;
  t.abs_m = std::abs(o.m);
  const int half = (t.n - t.abs_m) / 2;
  t.degree = half;
  for (int s = 0; s <= half; ++s) {
    const double c = (s % 2 == 0 ? 1.0 : -1.0) * factorial(t.n - s) /
                     (factorial(s) * factorial((t.n + t.abs_m) / 2 - s) *
                      factorial((t.n - t.abs_m) / 2 - s));
    t.poly[static_cast<std::size_t>(half - s)] = c;
  }
  return t;
}

std::vector<Term> makeTerms(std::span<const int> terms) {
  std::vector<Term> out;
  out.reserve(terms.size());
  for (int j : terms) out.push_back(makeTerm(j));
  return out;
}

// Values of `terms` at normalised coordinates (u, v) into out[0..terms.size()).
inline void evaluateTerms(const std::vector<Term>& terms, double u, double v, double* out) {
  const double r2 = u * u + v * v;
  std::array<std::complex<double>, 7> pw;  // (u + iv)^m, m = 0..6
  pw[0] = 1.0;
  const std::complex<double> w(u, v);
  for (std::size_t m = 1; m < pw.size(); ++m) pw[m] = pw[m - 1] * w;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const Term& t = terms[k];
    double p = t.poly[static_cast<std::size_t>(t.degree)];
    for (int d = t.degree - 1; d >= 0; --d) p = p * r2 + t.poly[static_cast<std::size_t>(d)];
    const std::complex<double> a = pw[static_cast<std::size_t>(t.abs_m)];
    out[k] = p * (t.m >= 0 ? a.real() : a.imag());
  }
}

void checkTerms(std::span<const int> terms, const char* where) {
  std::array<bool, kFringeTermCount + 1> seen{};
  for (int j : terms) {
    if (j < 1 || j > kFringeTermCount) {
      throw std::invalid_argument(std::string(where) + ": Fringe Zernike index " +
                                  std::to_string(j) + " out of range, expected 1..37");
    }
    if (seen[static_cast<std::size_t>(j)]) {
      throw std::invalid_argument(std::string(where) + ": Fringe Zernike index " +
                                  std::to_string(j) + " given twice");
    }
    seen[static_cast<std::size_t>(j)] = true;
  }
}

void checkDisk(const UnitDisk& disk, const char* where) {
  if (!(disk.radius_m > 0.0) || !std::isfinite(disk.radius_m) || !disk.centre_m.allFinite()) {
    throw std::invalid_argument(std::string(where) + ": unit disk radius must be finite and > 0 m, got " +
                                std::to_string(disk.radius_m));
  }
}

}  // namespace

ZernikeOrder fringeOrder(int j) { return orderOf(j); }

double fringeZernike(int j, double rho, double theta_rad) {
  const std::vector<Term> t{makeTerm(j)};
  double value = 0.0;
  evaluateTerms(t, rho * std::cos(theta_rad), rho * std::sin(theta_rad), &value);
  return value;
}

Eigen::MatrixXd fringeZernikeBasis(const UnitDisk& disk, std::span<const double> x_m,
                                   std::span<const double> y_m, int max_term) {
  checkDisk(disk, "fringeZernikeBasis");
  if (x_m.size() != y_m.size()) {
    throw std::invalid_argument("fringeZernikeBasis: x has " + std::to_string(x_m.size()) +
                                " points but y has " + std::to_string(y_m.size()));
  }
  if (max_term < 1 || max_term > kFringeTermCount) {
    throw std::invalid_argument("fringeZernikeBasis: max_term " + std::to_string(max_term) +
                                " out of range, expected 1..37");
  }
  std::vector<int> indices(static_cast<std::size_t>(max_term));
  for (int j = 1; j <= max_term; ++j) indices[static_cast<std::size_t>(j - 1)] = j;
  const std::vector<Term> terms = makeTerms(indices);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> values(
      static_cast<Eigen::Index>(x_m.size()), max_term);
  const double inv_r = 1.0 / disk.radius_m;
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    evaluateTerms(terms, (x_m[i] - disk.centre_m.x()) * inv_r, (y_m[i] - disk.centre_m.y()) * inv_r,
                  values.row(static_cast<Eigen::Index>(i)).data());
  }
  return values;
}

ZernikeFit fitZernike(const Surface& surface, const Mask& mask, const UnitDisk& disk,
                      std::span<const int> terms) {
  checkTerms(terms, "fitZernike");
  checkDisk(disk, "fitZernike");
  if (mask.rows() != surface.ny() || mask.cols() != surface.nx()) {
    throw std::invalid_argument("fitZernike: mask is " + std::to_string(mask.rows()) + " x " +
                                std::to_string(mask.cols()) + ", surface is " +
                                std::to_string(surface.ny()) + " x " +
                                std::to_string(surface.nx()));
  }
  ZernikeFit fit;
  fit.terms.assign(terms.begin(), terms.end());
  fit.disk = disk;
  const auto nt = static_cast<Eigen::Index>(terms.size());
  fit.coefficients_m = Eigen::VectorXd::Zero(nt);
  if (nt == 0) return fit;
  const std::vector<Term> t = makeTerms(terms);
  const double inv_r = 1.0 / disk.radius_m;

  // Normal equations G c = b accumulated over blocks of pixels: the basis block (nt × kBlock,
  // column per pixel) feeds a symmetric rank-k update, which Eigen runs as a blocked GEMM.
  constexpr Eigen::Index kBlock = 2048;
  Eigen::MatrixXd basis(nt, kBlock);
  Eigen::VectorXd z(kBlock);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(nt, nt);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nt);
  Eigen::Index filled = 0;
  auto flush = [&]() {
    if (filled == 0) return;
    const auto b = basis.leftCols(filled);
    gram.selfadjointView<Eigen::Lower>().rankUpdate(b);
    rhs.noalias() += b * z.head(filled);
    filled = 0;
  };
  for (Eigen::Index iy = 0; iy < surface.ny(); ++iy) {
    const double v = (surface.y(iy) - disk.centre_m.y()) * inv_r;
    for (Eigen::Index ix = 0; ix < surface.nx(); ++ix) {
      if (!(mask(iy, ix) && surface.valid(iy, ix))) continue;
      const double u = (surface.x(ix) - disk.centre_m.x()) * inv_r;
      evaluateTerms(t, u, v, basis.col(filled).data());
      z(filled) = surface.height_m(iy, ix);
      ++fit.n_used;
      if (++filled == kBlock) flush();
    }
  }
  flush();
  if (fit.n_used < nt) {
    throw std::invalid_argument("fitZernike: " + std::to_string(fit.n_used) +
                                " usable pixels for " + std::to_string(nt) + " terms");
  }
  gram.triangularView<Eigen::StrictlyUpper>() = gram.transpose();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(gram);
  // Relative pivot threshold on G = AᵀA, i.e. ~1e-6 on the singular values of A.
  cod.setThreshold(1e-12);
  fit.coefficients_m = cod.solve(rhs);
  fit.rank = cod.rank();

  // Residual (second pass, no storage of the design matrix).
  std::vector<double> values(static_cast<std::size_t>(nt));
  double mean = 0.0;  // Welford: stable when piston is not among the terms
  double m2 = 0.0;
  double count = 0.0;
  for (Eigen::Index iy = 0; iy < surface.ny(); ++iy) {
    const double v = (surface.y(iy) - disk.centre_m.y()) * inv_r;
    for (Eigen::Index ix = 0; ix < surface.nx(); ++ix) {
      if (!(mask(iy, ix) && surface.valid(iy, ix))) continue;
      const double u = (surface.x(ix) - disk.centre_m.x()) * inv_r;
      evaluateTerms(t, u, v, values.data());
      const double r = surface.height_m(iy, ix) -
                       Eigen::Map<const Eigen::VectorXd>(values.data(), nt).dot(fit.coefficients_m);
      count += 1.0;
      const double delta = r - mean;
      mean += delta / count;
      m2 += delta * (r - mean);
    }
  }
  fit.residual_rms_m = std::sqrt(m2 / count);
  return fit;
}

Grid evaluateZernike(const Surface& geometry, const UnitDisk& disk, std::span<const int> terms,
                     const Eigen::Ref<const Eigen::VectorXd>& coefficients_m) {
  checkTerms(terms, "evaluateZernike");
  checkDisk(disk, "evaluateZernike");
  if (coefficients_m.size() != static_cast<Eigen::Index>(terms.size())) {
    throw std::invalid_argument("evaluateZernike: " + std::to_string(terms.size()) + " terms but " +
                                std::to_string(coefficients_m.size()) + " coefficients");
  }
  const std::vector<Term> t = makeTerms(terms);
  Grid out = Grid::Zero(geometry.ny(), geometry.nx());
  if (terms.empty()) return out;
  std::vector<double> values(terms.size());
  const double inv_r = 1.0 / disk.radius_m;
  const auto nt = static_cast<Eigen::Index>(terms.size());
  for (Eigen::Index iy = 0; iy < geometry.ny(); ++iy) {
    const double v = (geometry.y(iy) - disk.centre_m.y()) * inv_r;
    for (Eigen::Index ix = 0; ix < geometry.nx(); ++ix) {
      const double u = (geometry.x(ix) - disk.centre_m.x()) * inv_r;
      evaluateTerms(t, u, v, values.data());
      out(iy, ix) = Eigen::Map<const Eigen::VectorXd>(values.data(), nt).dot(coefficients_m);
    }
  }
  return out;
}

Grid evaluateZernike(const Surface& geometry, const ZernikeFit& fit) {
  return evaluateZernike(geometry, fit.disk, fit.terms, fit.coefficients_m);
}

std::vector<int> allFringeTerms() {
  std::vector<int> terms(kFringeTermCount);
  for (int j = 1; j <= kFringeTermCount; ++j) terms[static_cast<std::size_t>(j - 1)] = j;
  return terms;
}

}  // namespace smoothsim::metrology

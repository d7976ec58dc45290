#include "metrology/harmonic_fill.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

namespace smoothsim::metrology {

HarmonicFill harmonicFill(const Surface& surface, const Mask& domain) {
  const Eigen::Index ny = surface.ny(), nx = surface.nx();
  if (domain.rows() != ny || domain.cols() != nx) {
    throw std::invalid_argument("harmonicFill: domain is " + std::to_string(domain.rows()) + " x " +
                                std::to_string(domain.cols()) + ", surface is " +
                                std::to_string(ny) + " x " + std::to_string(nx));
  }
  HarmonicFill out;
  out.surface = surface;
  out.surface.valid = domain;
  out.surface.height_m = (domain && surface.valid).select(surface.height_m, 0.0);
  // Unknowns: domain pixels without data, numbered row by row.
  Eigen::Array<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> index =
      Eigen::Array<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Constant(ny, nx, -1);
  std::vector<std::array<Eigen::Index, 2>> unknown;
  for (Eigen::Index iy = 0; iy < ny; ++iy) {
    for (Eigen::Index ix = 0; ix < nx; ++ix) {
      if (domain(iy, ix) && !surface.valid(iy, ix)) {
        index(iy, ix) = static_cast<Eigen::Index>(unknown.size());
        unknown.push_back({iy, ix});
      }
    }
  }
  out.filled = static_cast<Eigen::Index>(unknown.size());
  if (unknown.empty()) return out;
  // Row k: deg·z_k − Σ unknown neighbours = Σ known neighbours (neighbours inside the domain;
  // a missing neighbour is the zero-slope boundary). Symmetric, positive definite when every
  // connected part touches a known pixel.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(out.filled);
  Eigen::VectorXd known_neighbours = Eigen::VectorXd::Zero(out.filled);
  constexpr std::array<std::array<int, 2>, 4> kSteps{{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}};
  for (Eigen::Index k = 0; k < out.filled; ++k) {
    const auto [iy, ix] = unknown[static_cast<std::size_t>(k)];
    double degree = 0.0;
    for (const auto& [sy, sx] : kSteps) {
      const Eigen::Index jy = iy + sy, jx = ix + sx;
      if (jy < 0 || jx < 0 || jy >= ny || jx >= nx || !domain(jy, jx)) continue;
      degree += 1.0;
      if (index(jy, jx) >= 0) {
        entries.emplace_back(k, index(jy, jx), -1.0);
      } else {
        rhs(k) += surface.height_m(jy, jx);
        known_neighbours(k) += 1.0;
      }
    }
    entries.emplace_back(k, k, degree);
  }
  Eigen::SparseMatrix<double> laplacian(out.filled, out.filled);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  // A part with no known pixel makes the matrix singular: find it first (flood fill from the
  // unknowns next to a known pixel), so the message says what is wrong.
  std::vector<char> reached(unknown.size(), 0);
  std::vector<Eigen::Index> stack;
  for (Eigen::Index k = 0; k < out.filled; ++k) {
    if (known_neighbours(k) > 0.0) {
      reached[static_cast<std::size_t>(k)] = 1;
      stack.push_back(k);
    }
  }
  while (!stack.empty()) {
    const Eigen::Index k = stack.back();
    stack.pop_back();
    for (Eigen::SparseMatrix<double>::InnerIterator it(laplacian, k); it; ++it) {
      if (it.row() != k && !reached[static_cast<std::size_t>(it.row())]) {
        reached[static_cast<std::size_t>(it.row())] = 1;
        stack.push_back(it.row());
      }
    }
  }
  for (Eigen::Index k = 0; k < out.filled; ++k) {
    if (!reached[static_cast<std::size_t>(k)]) {
      const auto [iy, ix] = unknown[static_cast<std::size_t>(k)];
      throw std::invalid_argument("harmonicFill: pixel (row " + std::to_string(iy) + ", column " +
                                  std::to_string(ix) +
                                  ") lies in a part of the domain without any valid pixel");
    }
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(laplacian);
  if (solver.info() != Eigen::Success) {
    throw std::invalid_argument("harmonicFill: the Laplace system could not be factorised");
  }
  const Eigen::VectorXd z = solver.solve(rhs);
  for (Eigen::Index k = 0; k < out.filled; ++k) {
    const auto [iy, ix] = unknown[static_cast<std::size_t>(k)];
    out.surface.height_m(iy, ix) = z(k);
  }
  return out;
}

}  // namespace smoothsim::metrology

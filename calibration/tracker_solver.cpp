#include "calibration/tracker_solver.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::calibration {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// ILM on the scaled variables z = x/s (identifier.hpp): h = −(J̃ᵀJ̃ + μI)⁻¹J̃ᵀr, Nielsen (1999)
// damping μ ← μ·max(1/3, 1 − (2ρ − 1)³) on success, μ ← μν, ν ← 2ν on failure.
Summary solveLm(const IlmOptions& o, const TrackerProblem& p, Eigen::VectorXd* x) {
  const auto start = Clock::now();
  Summary s;
  s.method = "ILM";
  const Eigen::VectorXd& scale = p.columnScales();
  auto rms = [&](const Eigen::VectorXd& r) {
    double sw = 0.0;
    for (double w : p.weights()) sw += w;
    return sw > 0.0 ? std::sqrt(r.squaredNorm() / sw) : 0.0;
  };
  auto record = [&](int it, double cost) {
    IterationRecord rec;
    rec.iteration = it;
    rec.train_rmse_m = cost;
    rec.test_rmse_m = p.hasTest() ? p.testRmse(*x) : 0.0;
    rec.evaluations = s.evaluations;
    rec.time_s = seconds(start);
    s.records.push_back(rec);
    if (o.common.callback) o.common.callback(rec);
  };
  auto finish = [&](Termination t, std::string message, double cost) {
    s.termination = t;
    s.message = std::move(message);
    s.final_train_rmse_m = cost;
    s.final_test_rmse_m = p.hasTest() ? p.testRmse(*x) : 0.0;
    const double target = cost + 1e-3 * (s.initial_train_rmse_m - cost);
    for (const IterationRecord& rec : s.records) {
      if (rec.train_rmse_m <= target) {
        s.iterations_to_converge = rec.iteration;
        break;
      }
    }
    s.time_s = seconds(start);
  };

  Eigen::VectorXd r, r_new;
  p.residuals(*x, &r);
  ++s.evaluations;
  double cost = rms(r);
  s.initial_train_rmse_m = cost;
  record(0, cost);
  if (!std::isfinite(cost)) {
    finish(Termination::kFailure, "objective not finite at the start", cost);
    return s;
  }
  double mu = -1.0, nu = 2.0;
  Eigen::MatrixXd J;
  for (int it = 1; it <= o.common.max_iterations; ++it) {
    s.iterations = it;
    p.jacobian(*x, &J);
    ++s.jacobian_evaluations;
    J = J * scale.asDiagonal();
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    if (g.lpNorm<Eigen::Infinity>() <= o.gradient_tolerance) {
      finish(Termination::kGradientTolerance, "scaled gradient below gradient_tolerance", cost);
      return s;
    }
    if (mu < 0.0) mu = o.initial_damping_tau * A.diagonal().maxCoeff();
    const double z_norm = x->cwiseQuotient(scale).norm();
    bool accepted = false;
    for (int attempt = 0; attempt < 60 && !accepted; ++attempt) {
      Eigen::MatrixXd M = A;
      M.diagonal().array() += mu;
      const Eigen::VectorXd h = -M.ldlt().solve(g);
      if (h.norm() <= o.parameter_tolerance * (z_norm + o.parameter_tolerance)) {
        finish(Termination::kParameterTolerance, "step below parameter_tolerance", cost);
        return s;
      }
      const Eigen::VectorXd x_new = *x + scale.cwiseProduct(h);
      p.residuals(x_new, &r_new);
      ++s.evaluations;
      const double predicted = 0.5 * h.dot(mu * h - g);
      const double actual = 0.5 * (r.squaredNorm() - r_new.squaredNorm());
      const double rho = predicted > 0.0 ? actual / predicted : -1.0;
      accepted = std::isfinite(r_new.squaredNorm()) && actual > 0.0;
      if (accepted) {
        mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        const double old_cost = cost;
        *x = x_new;
        r.swap(r_new);
        cost = rms(r);
        record(it, cost);
        if (std::abs(old_cost - cost) <= o.common.function_tolerance * old_cost) {
          finish(Termination::kFunctionTolerance, "relative RMSE change below function_tolerance", cost);
          return s;
        }
      } else {
        mu *= nu;
        nu *= 2.0;
      }
    }
    if (!accepted) {
      finish(Termination::kParameterTolerance, "no decrease in 60 damped steps (floating-point floor)", cost);
      return s;
    }
  }
  finish(Termination::kMaxIterations, "max_iterations reached", cost);
  return s;
}

}  // namespace

bool TrackerSolveOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!lm.IsValid(error)) return false;
  if (!(huber_threshold_m >= 0.0 && std::isfinite(huber_threshold_m))) {
    return fail(fmt::format("TrackerSolveOptions.huber_threshold_m = {} must be >= 0", huber_threshold_m));
  }
  if (max_irls_iterations < 1) {
    return fail(fmt::format("TrackerSolveOptions.max_irls_iterations = {} must be >= 1", max_irls_iterations));
  }
  if (!(irls_weight_tolerance > 0.0)) {
    return fail(fmt::format("TrackerSolveOptions.irls_weight_tolerance = {} must be > 0", irls_weight_tolerance));
  }
  return true;
}

TrackerSolveSummary solveTracker(const TrackerSolveOptions& options, TrackerProblem& problem,
                                 Eigen::VectorXd* x) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  if (x->size() != problem.numParameters()) {
    throw std::invalid_argument(fmt::format("solveTracker: x has {} entries, expected {}", x->size(),
                                            problem.numParameters()));
  }
  const auto start = Clock::now();
  TrackerSolveSummary out;
  const bool robust = options.huber_threshold_m > 0.0;
  problem.setWeights(std::vector<double>(problem.train().size(), 1.0));
  for (int round = 1; round <= (robust ? options.max_irls_iterations : 1); ++round) {
    out.summary = solveLm(options.lm, problem, x);
    out.irls_iterations = round;
    if (!robust) break;
    const std::vector<double> w = huberWeights(problem.trainErrors(*x), options.huber_threshold_m);
    double change = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) change = std::max(change, std::abs(w[i] - problem.weights()[i]));
    problem.setWeights(w);
    if (change <= options.irls_weight_tolerance) break;
  }
  const std::vector<double> e = problem.trainErrors(*x);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (problem.weights()[i] < 1.0) out.outliers.push_back({static_cast<int>(i), e[i], problem.weights()[i]});
  }
  std::sort(out.outliers.begin(), out.outliers.end(),
            [](const Outlier& a, const Outlier& b) { return a.error_m > b.error_m; });
  out.time_s = seconds(start);
  return out;
}

}  // namespace smoothsim::calibration

// LM (reference), ILM (M1) and CILM (M5): the gradient identifiers (paper eq. 8–12).
#include "calibration/solver_support.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace smoothsim::calibration::detail {
namespace {

// The linearisation at x in scaled variables z = x / s: J̃ = J·diag(s), g = J̃ᵀr, A = J̃ᵀJ̃.
struct Linearisation {
  Eigen::MatrixXd A;
  Eigen::VectorXd g;
};

Linearisation linearise(SolveTracker& t, const Eigen::VectorXd& x, const Eigen::VectorXd& r) {
  const IdentificationProblem& p = t.problem();
  Eigen::MatrixXd J;
  p.jacobian(x, &J);
  t.countJacobian();
  J = J * p.columnScales().asDiagonal();
  return {J.transpose() * J, J.transpose() * r};
}

// h = −(A + μI)⁻¹ g  (eq. 8 in scaled variables).
Eigen::VectorXd dampedStep(const Linearisation& lin, double mu) {
  Eigen::MatrixXd M = lin.A;
  M.diagonal().array() += mu;
  return -M.ldlt().solve(lin.g);
}

// Residuals and RMS at the start x, recorded as iteration 0; false (Summary finished as a
// failure) when the objective is not finite there.
bool startAt(SolveTracker& t, const Eigen::VectorXd& x, Eigen::VectorXd* r, double* cost) {
  t.problem().residuals(x, r);
  t.countEvaluations(1);
  *cost = t.problem().residualRms(*r);
  t.record(0, x, *cost);
  if (std::isfinite(*cost)) return true;
  t.finish(Termination::kFailure, "objective not finite at the start", x, *cost);
  return false;
}

// Shared loop of LM and ILM; they differ only in the damping update (a policy, STYLE.md §5).
// Each iteration computes one Jacobian and tries steps until one lowers the cost.
template <typename DampingRule>
Summary runLm(const char* name, const CommonOptions& common, double tau, double parameter_tol,
              double gradient_tol, DampingRule rule, const IdentificationProblem& problem,
              Eigen::VectorXd* x) {
  Summary summary;
  SolveTracker t(problem, common, name, &summary);
  const Eigen::VectorXd& s = problem.columnScales();
  Eigen::VectorXd r, r_new;
  double cost = 0.0;
  if (!startAt(t, *x, &r, &cost)) return summary;
  double mu = -1.0;
  double nu = 2.0;
  constexpr int kMaxRejections = 60;
  for (int it = 1; it <= common.max_iterations; ++it) {
    const Linearisation lin = linearise(t, *x, r);
    if (lin.g.lpNorm<Eigen::Infinity>() <= gradient_tol) {
      t.finish(Termination::kGradientTolerance, "scaled gradient below gradient_tolerance", *x, cost);
      return summary;
    }
    if (mu < 0.0) mu = tau * lin.A.diagonal().maxCoeff();
    const Eigen::VectorXd z = x->cwiseQuotient(s);
    bool accepted = false;
    for (int attempt = 0; attempt < kMaxRejections && !accepted; ++attempt) {
      const Eigen::VectorXd h = dampedStep(lin, mu);
      if (h.norm() <= parameter_tol * (z.norm() + parameter_tol)) {
        t.finish(Termination::kParameterTolerance, "step below parameter_tolerance", *x, cost);
        return summary;
      }
      const Eigen::VectorXd x_new = *x + s.cwiseProduct(h);
      problem.residuals(x_new, &r_new);
      t.countEvaluations(1);
      const double cost_new = problem.residualRms(r_new);
      // Gain ratio ρ = actual / predicted decrease of F = ½‖r‖² (Madsen et al. 2004 eq. 2.18):
      // L(0) − L(h) = ½ hᵀ(μh − g).
      const double predicted = 0.5 * h.dot(mu * h - lin.g);
      const double actual = 0.5 * (r.squaredNorm() - r_new.squaredNorm());
      const double rho = predicted > 0.0 ? actual / predicted : -1.0;
      accepted = std::isfinite(cost_new) && actual > 0.0;
      rule(accepted, rho, &mu, &nu);
      if (accepted) {
        const double old_cost = cost;
        *x = x_new;
        r.swap(r_new);
        cost = cost_new;
        t.record(it, *x, cost);
        if (smallRelativeChange(old_cost, cost, common.function_tolerance)) {
          t.finish(Termination::kFunctionTolerance, "relative RMSE change below function_tolerance",
                   *x, cost);
          return summary;
        }
      }
    }
    if (!accepted) {
      t.finish(Termination::kParameterTolerance,
               fmt::format("no decrease in {} damped steps (at the floating-point floor)",
                           kMaxRejections),
               *x, cost);
      return summary;
    }
  }
  t.finish(Termination::kMaxIterations, "max_iterations reached", *x, cost);
  return summary;
}

}  // namespace

Summary solveLm(const LmOptions& o, const IdentificationProblem& problem, Eigen::VectorXd* x) {
  // Marquardt (1963): μ ÷ factor after a success, × factor after a failure.
  const double factor = o.damping_factor;
  auto rule = [factor](bool accepted, double, double* mu, double*) {
    *mu = accepted ? *mu / factor : *mu * factor;
  };
  return runLm("LM", o.common, o.initial_damping_tau, o.parameter_tolerance, o.gradient_tolerance,
               rule, problem, x);
}

Summary solveIlm(const IlmOptions& o, const IdentificationProblem& problem, Eigen::VectorXd* x) {
  // Nielsen (1999), Madsen et al. (2004) alg. 3.16: μ ← μ·max(1/3, 1 − (2ρ − 1)³), ν ← 2 on
  // success; μ ← μ·ν, ν ← 2ν on failure.
  auto rule = [](bool accepted, double rho, double* mu, double* nu) {
    if (accepted) {
      *mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      *nu = 2.0;
    } else {
      *mu *= *nu;
      *nu *= 2.0;
    }
  };
  return runLm("ILM", o.common, o.initial_damping_tau, o.parameter_tolerance, o.gradient_tolerance,
               rule, problem, x);
}

Summary solveCilm(const CilmOptions& o, const IdentificationProblem& problem, Eigen::VectorXd* x) {
  Summary summary;
  SolveTracker t(problem, o.common, "CILM", &summary);
  const Eigen::VectorXd& s = problem.columnScales();
  Eigen::VectorXd r_k, r_k1;
  double cost_k = 0.0;
  if (!startAt(t, *x, &r_k, &cost_k)) return summary;
  Eigen::VectorXd best_x = *x;
  double best_cost = cost_k;
  double mu = -1.0;
  for (int it = 1; it <= o.common.max_iterations; ++it) {
    // Eq. 9: x_k1 = x_k − (J_kᵀJ_k + μI)⁻¹ J_kᵀ f(x_k)  (scaled variables, constant μ).
    const Linearisation lin_k = linearise(t, *x, r_k);
    if (mu < 0.0) mu = o.initial_damping_tau * lin_k.A.diagonal().maxCoeff();
    const Eigen::VectorXd z_k = x->cwiseQuotient(s);
    const Eigen::VectorXd z_k1 = z_k + dampedStep(lin_k, mu);
    const Eigen::VectorXd x_k1 = s.cwiseProduct(z_k1);
    // Eq. 10: the second step from x_k1.
    problem.residuals(x_k1, &r_k1);
    t.countEvaluations(1);
    const Linearisation lin_k1 = linearise(t, x_k1, r_k1);
    const Eigen::VectorXd z_k2 = z_k1 + dampedStep(lin_k1, mu);
    // Eq. 11–12: nodes on [a, b]; the best of the nodes and b starts the next round.
    Eigen::VectorXd next_z = z_k2;
    double next_cost = t.cost(s.cwiseProduct(z_k2));
    for (const Eigen::VectorXd& node : chebyshevNodes(z_k, z_k1, z_k2, o.num_nodes)) {
      const double c = t.cost(s.cwiseProduct(node));
      if (c < next_cost) {
        next_cost = c;
        next_z = node;
      }
    }
    const Eigen::VectorXd step = next_z - z_k;
    *x = s.cwiseProduct(next_z);
    problem.residuals(*x, &r_k);  // the residual vector for the next linearisation
    t.countEvaluations(1);
    const double old_cost = cost_k;
    cost_k = next_cost;
    if (std::isfinite(cost_k) && cost_k < best_cost) {
      best_cost = cost_k;
      best_x = *x;
    }
    t.record(it, best_x, best_cost);
    if (!std::isfinite(cost_k)) {
      *x = best_x;
      t.finish(Termination::kFailure, "objective not finite", best_x, best_cost);
      return summary;
    }
    if (step.norm() <= o.parameter_tolerance * (z_k.norm() + o.parameter_tolerance)) {
      *x = best_x;
      t.finish(Termination::kParameterTolerance, "step below parameter_tolerance", best_x,
               best_cost);
      return summary;
    }
    if (cost_k >= old_cost || smallRelativeChange(old_cost, cost_k, o.common.function_tolerance)) {
      *x = best_x;
      t.finish(Termination::kFunctionTolerance,
               "relative RMSE change below function_tolerance (or no decrease)", best_x, best_cost);
      return summary;
    }
  }
  *x = best_x;
  t.finish(Termination::kMaxIterations, "max_iterations reached", best_x, best_cost);
  return summary;
}

}  // namespace smoothsim::calibration::detail

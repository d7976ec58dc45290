#pragma once
// Ceres Solver as a peer of our identifiers (issue 9, "our LM/CILM vs Ceres on the identical
// calibration problem"): the residual r(x) and the analytic Jacobian of a
// calibration::IdentificationProblem wrapped as ceres::CostFunctions over one parameter block x
// (the problem's free vector, paper sign, SI units), so both sides minimise the same function
// from the same start. Used by bench/ceres_bench.cpp and tests/calibration/ceres_agreement_test.cpp.
//
// Objectives: Ceres minimises F(x) = ½‖r(x)‖²; our identifiers minimise the train RMSE
// sqrt(‖r‖²/n) (problem.hpp), a monotone function of F with the same minimiser. Costs are
// compared as F on both sides (halfSquaredNorm).

#include "calibration/problem.hpp"

#include <ceres/ceres.h>

#include <Eigen/Core>

#include <string>

namespace smoothsim::bench {

/// The whole training set as one residual block of dimension 3n over x.
class WholeProblemCost final : public ceres::CostFunction {
 public:
  explicit WholeProblemCost(const calibration::IdentificationProblem& problem) : problem_(problem) {
    set_num_residuals(problem.numResiduals());
    mutable_parameter_block_sizes()->push_back(problem.numParameters());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Index n = problem_.numParameters();
    const Eigen::Index m = problem_.numResiduals();
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
    problem_.residuals(x, &r_);
    Eigen::Map<Eigen::VectorXd>(residuals, m) = r_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      problem_.jacobian(x, &J_);
      // Ceres wants row-major m × n.
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], m, n) = J_;
    }
    return r_.allFinite();
  }

 private:
  const calibration::IdentificationProblem& problem_;
  mutable Eigen::VectorXd r_;  // scratch (Ceres evaluates one block at a time with num_threads 1)
  mutable Eigen::MatrixXd J_;
};

/// One training measurement (3 residuals) over x: residualBlock(x, i). Each block rebuilds the
/// model at x (residualBlock does), so this form costs more per evaluation than WholeProblemCost.
class PoseCost final : public ceres::CostFunction {
 public:
  PoseCost(const calibration::IdentificationProblem& problem, int index)
      : problem_(problem), index_(index) {
    set_num_residuals(3);
    mutable_parameter_block_sizes()->push_back(problem.numParameters());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Index n = problem_.numParameters();
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
    Eigen::Vector3d r;
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, n);
    problem_.residualBlock(x, index_, &r, &J);  // always with J (residualBlock's contract)
    Eigen::Map<Eigen::Vector3d>{residuals} = r;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[0], 3, n) = J;
    }
    return r.allFinite();
  }

 private:
  const calibration::IdentificationProblem& problem_;
  int index_;
};

/// How the problem is handed to Ceres.
enum class CeresBlocks {
  kWhole,    ///< one block of 3n residuals (WholeProblemCost)
  kPerPose,  ///< n blocks of 3 (PoseCost)
};

/// Outcome of one Ceres solve.
struct CeresRun {
  double initial_cost = 0.0;  ///< F = ½‖r‖² at the start [m²]
  double final_cost = 0.0;    ///< F at the solution [m²]
  int iterations = 0;         ///< Ceres' iterations (summary.iterations.size() − 1)
  int successful_steps = 0;   ///< accepted steps (iteration 0 not counted)
  int jacobian_evaluations = 0;
  int residual_evaluations = 0;
  bool usable = false;        ///< termination CONVERGENCE or NO_CONVERGENCE
  std::string report;         ///< BriefReport()
};

/// How tightly Ceres is asked to converge.
enum class CeresTolerances {
  kDefault,  ///< Ceres' own defaults (function 1e-6, gradient 1e-10, parameter 1e-8, 50 iterations)
  /// Our LM's stopping rule translated: function_tolerance 2e-9 (ours stops at a relative RMSE
  /// change of 1e-9, and F ∝ RMSE², so ΔF/F ≈ 2·ΔRMSE/RMSE), parameter_tolerance 1e-12 (ours:
  /// 1e-12 on the scaled step), gradient 1e-10 (Ceres' default), 100 iterations (ours).
  kMatched,
  /// At the floating-point floor (function 1e-15, gradient 1e-20, parameter 1e-15, 500
  /// iterations): Ceres stops only at the optimum.
  kTight,
};

/// Ceres' LM with its default settings except: the linear solver, the tolerances, one thread,
/// no output.
inline ceres::Solver::Options ceresOptions(ceres::LinearSolverType linear_solver,
                                           CeresTolerances tolerances) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = linear_solver;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  if (tolerances == CeresTolerances::kMatched) {
    o.function_tolerance = 2e-9;
    o.parameter_tolerance = 1e-12;
    o.max_num_iterations = 100;
  } else if (tolerances == CeresTolerances::kTight) {
    o.function_tolerance = 1e-15;
    o.gradient_tolerance = 1e-20;
    o.parameter_tolerance = 1e-15;
    o.max_num_iterations = 500;
  }
  return o;
}

/// Our identifier's options with the tolerances at the floor, as CeresTolerances::kTight for
/// Ceres: function and parameter tolerance 1e-15, gradient 1e-20 where the method has one, 500
/// iterations.
template <typename Options>
Options atTheFloor(Options o) {
  o.common.function_tolerance = 1e-15;
  o.common.max_iterations = 500;
  o.parameter_tolerance = 1e-15;
  if constexpr (requires { o.gradient_tolerance; }) o.gradient_tolerance = 1e-20;
  return o;
}

/// Solves `problem` with Ceres from *x (updated in place).
inline CeresRun solveWithCeres(const calibration::IdentificationProblem& problem,
                               const ceres::Solver::Options& options, CeresBlocks blocks,
                               Eigen::VectorXd* x) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem cp(po);
  if (blocks == CeresBlocks::kWhole) {
    cp.AddResidualBlock(new WholeProblemCost(problem), nullptr, x->data());
  } else {
    for (int i = 0; i < problem.numResidualBlocks(); ++i) {
      cp.AddResidualBlock(new PoseCost(problem, i), nullptr, x->data());
    }
  }
  ceres::Solver::Summary s;
  ceres::Solve(options, &cp, &s);
  CeresRun run;
  run.initial_cost = s.initial_cost;
  run.final_cost = s.final_cost;
  run.iterations = static_cast<int>(s.iterations.size()) - 1;
  run.successful_steps = s.num_successful_steps - 1;  // Ceres counts iteration 0 as one
  run.jacobian_evaluations = s.num_jacobian_evaluations;
  run.residual_evaluations = s.num_residual_evaluations;
  run.usable = s.IsSolutionUsable();
  run.report = s.BriefReport();
  return run;
}

/// F(x) = ½‖r(x)‖², the objective Ceres reports, for one of our solutions.
inline double halfSquaredNorm(const calibration::IdentificationProblem& problem,
                              const Eigen::VectorXd& x) {
  Eigen::VectorXd r;
  problem.residuals(x, &r);
  return 0.5 * r.squaredNorm();
}

}  // namespace smoothsim::bench

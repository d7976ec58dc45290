#pragma once
// The six identifiers of paper §3 behind one interface (STYLE.md §4, Ceres Solver::Options/Summary):
//
//   Summary solve(const IdentifierOptions& options, const IdentificationProblem& problem,
//                 Eigen::VectorXd* x);
//
// x (paper sign, x = G − G_true, problem.hpp) is the start on entry (the identifiers that start
// from a point use it; usually 0 = the nominal model) and the identified errors on exit. Every
// method minimises the same objective, the training RMSE (paper eq. 1, ‖ΔE‖₂), and records train
// and test RMSE per iteration in one Summary type.
//
//   LM        plain Levenberg–Marquardt (paper eq. 8), Marquardt's ×10/÷10 damping — the reference
//   ILM (M1)  LM with Nielsen's gain-ratio damping rule (Nielsen 1999; Madsen et al. 2004 alg. 3.16)
//   IPSO (M2) particle swarm with fitness-adaptive inertia weight
//   GA-MSAA (M3) real-coded genetic algorithm cascaded with a modified simulated annealing
//   EKF-QIBAS (M4) extended Kalman filter pass over the samples, then beetle-antennae search with
//             a quadratic-interpolation step
//   CILM (M5) Chebyshev-interpolated LM, paper eq. 9–12
//
// The gradient methods work in column-scaled variables z = x ∘ (1/s) (s = problem.columnScales()),
// so one damping value fits lengths and angles; eq. 8–12 are applied to z unchanged (a diagonal
// change of variables). The metaheuristics search the box [lowerBounds, upperBounds] around zero
// error, as published: no gradient seeding, no LM polishing.

#include "calibration/problem.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace smoothsim::calibration {

/// One row per iteration (iteration 0 is the start).
struct IterationRecord {
  int iteration = 0;
  double train_rmse_m = 0.0;  ///< objective at the current best point
  double test_rmse_m = 0.0;   ///< on the problem's test set (0 without one)
  long evaluations = 0;       ///< objective evaluations so far (one = one pass over the samples)
  double time_s = 0.0;        ///< wall time since the start
};

enum class Termination {
  kFunctionTolerance,   ///< relative objective change below function_tolerance
  kParameterTolerance,  ///< step below parameter_tolerance
  kGradientTolerance,   ///< scaled gradient below gradient_tolerance (gradient methods)
  kStalled,             ///< metaheuristic: no improvement for `stall_iterations`
  kMaxIterations,
  kFailure,             ///< numerical failure (non-finite objective)
};

const char* toString(Termination t);

struct Summary {
  std::string method;                ///< "LM", "ILM", "IPSO", "GA-MSAA", "EKF-QIBAS", "CILM"
  Termination termination = Termination::kMaxIterations;
  std::string message;
  int iterations = 0;                ///< iterations run
  /// Iterations until the train RMSE first got within 0.1 % of its total decrease from the final
  /// value (our definition of "iterations to converge"; the paper reads it off its Fig 6).
  int iterations_to_converge = 0;
  long evaluations = 0;              ///< objective evaluations
  long jacobian_evaluations = 0;
  double time_s = 0.0;               ///< wall time of solve()
  double initial_train_rmse_m = 0.0;
  double final_train_rmse_m = 0.0;
  double final_test_rmse_m = 0.0;
  std::vector<IterationRecord> records;
  [[nodiscard]] bool converged() const {
    return termination != Termination::kMaxIterations && termination != Termination::kFailure;
  }
  [[nodiscard]] std::string BriefReport() const;
};

/// Fields shared by every method.
struct CommonOptions {
  int max_iterations = 100;          ///< ≥ 1; iterations (LM steps, CILM rounds, generations…)
  double function_tolerance = 1e-9;  ///< stop when |ΔRMSE|/RMSE below, ≥ 0 (our choice: far
                                     ///< below the noise, still lets a noise-free fit reach 1e-12 m)
  std::uint64_t seed = 1;            ///< for the stochastic methods
  /// Called after every iteration (progress, logging); may be empty. Runs on the solving thread.
  std::function<void(const IterationRecord&)> callback;
  bool IsValid(std::string* error) const;
  static CommonOptions WithMaxIterations(int n) {
    CommonOptions c;
    c.max_iterations = n;
    return c;
  }
};

struct LmOptions {
  CommonOptions common;
  double initial_damping_tau = 1e-3;    ///< μ0 = τ·max diag(JᵀJ) scaled, > 0 (Madsen et al.
                                        ///< 2004 §3.2: 1e-3 when x0 is rough)
  double damping_factor = 10.0;         ///< μ ×/÷ this on reject/accept, > 1 (Marquardt 1963)
  double parameter_tolerance = 1e-12;   ///< ‖Δz‖ ≤ tol·(‖z‖ + tol) stops, ≥ 0 (Madsen et al.)
  double gradient_tolerance = 1e-15;    ///< ‖J̃ᵀr‖∞ [m] below stops, ≥ 0 (our choice)
  bool IsValid(std::string* error) const;
};

struct IlmOptions {
  CommonOptions common;
  double initial_damping_tau = 1e-3;    ///< as LmOptions (Madsen et al. 2004)
  double parameter_tolerance = 1e-12;   ///< as LmOptions
  double gradient_tolerance = 1e-15;    ///< as LmOptions
  bool IsValid(std::string* error) const;
};

struct CilmOptions {
  CommonOptions common;
  int num_nodes = 8;                    ///< M of eq. 12, ≥ 1 (our choice: the paper does not give M;
                                        ///< 8 nodes cost 8 evaluations per round, ~1 LM Jacobian)
  double initial_damping_tau = 1e-3;    ///< μ of eq. 9–10 = τ·max diag(JᵀJ) at x0, kept constant
                                        ///< (the paper's μ is a constant; τ as Madsen et al. 2004)
  double parameter_tolerance = 1e-12;   ///< as LmOptions
  bool IsValid(std::string* error) const;
  /// The paper's setting (eq. 9–12 as written; the defaults).
  static CilmOptions Paper() { return {}; }
};

struct IpsoOptions {
  CommonOptions common = CommonOptions::WithMaxIterations(300);
  int swarm_size = 40;               ///< particles, ≥ 2 (Shi & Eberhart 1998 use 20–40)
  double inertia_max = 0.9;          ///< w_max, (0, 1.2] (Shi & Eberhart 1998)
  double inertia_min = 0.4;          ///< w_min, [0, w_max] (Shi & Eberhart 1998)
  double cognitive = 2.0;            ///< c1, ≥ 0 (Kennedy & Eberhart 1995)
  double social = 2.0;               ///< c2, ≥ 0 (Kennedy & Eberhart 1995)
  double max_velocity_fraction = 0.2;  ///< |v| ≤ this × box width per axis, (0, 1] (common choice)
  int stall_iterations = 60;         ///< stop after this many iterations without improvement, ≥ 1
  bool IsValid(std::string* error) const;
};

struct GaMsaaOptions {
  CommonOptions common = CommonOptions::WithMaxIterations(200);  ///< GA generations + SA temperature levels
  int population = 40;                ///< GA population, ≥ 4 (our choice, budget as IPSO)
  int ga_generations = 120;           ///< generations before handing over to MSAA, ≥ 1, < max
  double crossover_rate = 0.9;        ///< [0, 1] (typical real-coded GA, Deb 2001)
  double blend_alpha = 0.5;           ///< BLX-α crossover, ≥ 0 (Eshelman & Schaffer 1993)
  double mutation_rate = 0.05;        ///< per gene, [0, 1] (≈ 1/n for n ≈ 21)
  double mutation_sigma_fraction = 0.1;  ///< Gaussian mutation σ / box width, > 0 (our choice)
  int tournament_size = 3;            ///< ≥ 2 (Goldberg & Deb 1991)
  int elite = 2;                      ///< copied unchanged, [0, population)
  int sa_moves_per_level = 40;        ///< Metropolis moves per temperature level, ≥ 1
  double sa_initial_temperature = 0.05;  ///< T0 relative to the start RMSE, > 0 (our choice)
  double sa_cooling = 0.9;            ///< T ← c·T per level, (0, 1) (Kirkpatrick 1983: 0.8–0.99)
  double sa_initial_step_fraction = 0.02;  ///< neighbourhood σ / box width at the start, > 0
  double sa_target_acceptance = 0.3;  ///< step adapts toward this acceptance ratio, (0, 1)
                                      ///< (the "modified" SA: Corana et al. 1987 step control)
  int stall_iterations = 40;          ///< ≥ 1
  bool IsValid(std::string* error) const;
};

struct EkfQibasOptions {
  CommonOptions common = CommonOptions::WithMaxIterations(200);  ///< EKF passes + BAS iterations
  int ekf_passes = 2;                 ///< passes over the training samples, ≥ 1 (our choice)
  double ekf_prior_sigma_fraction = 0.5;  ///< P0 = (this × half box)², > 0 (our choice: box ≈ 2σ)
  double ekf_measurement_sigma_m = 0.05e-3;  ///< R = σ²I [m], > 0 (tracker noise plus
                                             ///< unmodelled error, our choice)
  double ekf_process_noise_fraction = 0.0;  ///< Q = (this × half box)² per sample, ≥ 0
  double bas_initial_step_fraction = 0.05;  ///< δ0 / half box (scaled), > 0 (Jiang & Li 2017)
  double bas_antenna_ratio = 2.0;     ///< d = δ / this, > 0 (Jiang & Li 2017: d0 = δ0 / c, c = 2)
  double bas_step_decay = 0.95;       ///< δ ← η δ, (0, 1) (Jiang & Li 2017: 0.95)
  int stall_iterations = 40;          ///< ≥ 1
  bool IsValid(std::string* error) const;
};

using IdentifierOptions =
    std::variant<LmOptions, IlmOptions, IpsoOptions, GaMsaaOptions, EkfQibasOptions, CilmOptions>;

/// Checks the options (throws std::invalid_argument with the field name) and runs the method.
Summary solve(const IdentifierOptions& options, const IdentificationProblem& problem,
              Eigen::VectorXd* x);

/// "LM", "ILM", "IPSO", "GA-MSAA", "EKF-QIBAS", "CILM".
std::string methodName(const IdentifierOptions& options);
/// Default options by method name (case-sensitive, the names above); throws on unknown names.
IdentifierOptions defaultOptions(const std::string& method);
/// The paper's five methods M1..M5 plus LM first: {"LM", "ILM", "IPSO", "GA-MSAA", "EKF-QIBAS",
/// "CILM"}.
std::vector<std::string> methodNames();

/// One CILM round (paper eq. 11–12): the M Chebyshev nodes on [a, b], a = (x_k + x_k1)/2, b = x_k2,
///   x_kC(m) = (a + b)/2 + (b − a)/2 · cos((2m − 1)π / (2M)),  m = 1..M.
std::vector<Eigen::VectorXd> chebyshevNodes(const Eigen::VectorXd& x_k, const Eigen::VectorXd& x_k1,
                                            const Eigen::VectorXd& x_k2, int num_nodes);

}  // namespace smoothsim::calibration

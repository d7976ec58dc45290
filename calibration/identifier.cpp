#include "calibration/identifier.hpp"

#include "calibration/solver_support.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::calibration {

const char* toString(Termination t) {
  switch (t) {
    case Termination::kFunctionTolerance: return "function_tolerance";
    case Termination::kParameterTolerance: return "parameter_tolerance";
    case Termination::kGradientTolerance: return "gradient_tolerance";
    case Termination::kStalled: return "stalled";
    case Termination::kMaxIterations: return "max_iterations";
    case Termination::kFailure: return "failure";
  }
  return "?";
}

std::string Summary::BriefReport() const {
  return fmt::format("{}: {} after {} iterations ({} to converge), {} evaluations, {:.3f} s; "
                     "train RMSE {:.4f} -> {:.4f} mm, test RMSE {:.4f} mm",
                     method, toString(termination), iterations, iterations_to_converge,
                     evaluations, time_s, initial_train_rmse_m * 1e3, final_train_rmse_m * 1e3,
                     final_test_rmse_m * 1e3);
}

namespace {

// Validation helpers: each failure message names Struct.field, the value and the range.
struct Check {
  std::string* error;
  const char* owner;
  bool ok = true;
  template <typename T>
  void require(bool condition, const char* field, T value, const char* range) {
    if (ok && !condition) {
      ok = false;
      if (error) *error = fmt::format("{}.{} = {} must be {}", owner, field, value, range);
    }
  }
};

bool commonValid(const CommonOptions& c, const char* owner, std::string* error) {
  std::string inner;
  if (!c.IsValid(&inner)) {
    if (error) *error = fmt::format("{}.common.{}", owner, inner);
    return false;
  }
  return true;
}

}  // namespace

bool CommonOptions::IsValid(std::string* error) const {
  // Reports "<field> = v must be ..." (the caller prefixes the owning struct).
  if (max_iterations < 1) {
    if (error) *error = fmt::format("max_iterations = {} must be ≥ 1", max_iterations);
    return false;
  }
  if (!(function_tolerance >= 0.0 && std::isfinite(function_tolerance))) {
    if (error) *error = fmt::format("function_tolerance = {} must be ≥ 0", function_tolerance);
    return false;
  }
  return true;
}

bool LmOptions::IsValid(std::string* error) const {
  if (!commonValid(common, "LmOptions", error)) return false;
  Check c{error, "LmOptions"};
  c.require(initial_damping_tau > 0.0 && std::isfinite(initial_damping_tau), "initial_damping_tau",
            initial_damping_tau, "> 0");
  c.require(damping_factor > 1.0 && std::isfinite(damping_factor), "damping_factor",
            damping_factor, "> 1");
  c.require(parameter_tolerance >= 0.0, "parameter_tolerance", parameter_tolerance, "≥ 0");
  c.require(gradient_tolerance >= 0.0, "gradient_tolerance", gradient_tolerance, "≥ 0");
  return c.ok;
}

bool IlmOptions::IsValid(std::string* error) const {
  if (!commonValid(common, "IlmOptions", error)) return false;
  Check c{error, "IlmOptions"};
  c.require(initial_damping_tau > 0.0 && std::isfinite(initial_damping_tau), "initial_damping_tau",
            initial_damping_tau, "> 0");
  c.require(parameter_tolerance >= 0.0, "parameter_tolerance", parameter_tolerance, "≥ 0");
  c.require(gradient_tolerance >= 0.0, "gradient_tolerance", gradient_tolerance, "≥ 0");
  return c.ok;
}

bool CilmOptions::IsValid(std::string* error) const {
  if (!commonValid(common, "CilmOptions", error)) return false;
  Check c{error, "CilmOptions"};
  c.require(num_nodes >= 1, "num_nodes", num_nodes, "≥ 1");
  c.require(initial_damping_tau > 0.0 && std::isfinite(initial_damping_tau), "initial_damping_tau",
            initial_damping_tau, "> 0");
  c.require(parameter_tolerance >= 0.0, "parameter_tolerance", parameter_tolerance, "≥ 0");
  return c.ok;
}

bool IpsoOptions::IsValid(std::string* error) const {
  if (!commonValid(common, "IpsoOptions", error)) return false;
  Check c{error, "IpsoOptions"};
  c.require(swarm_size >= 2, "swarm_size", swarm_size, "≥ 2");
  c.require(inertia_max > 0.0 && inertia_max <= 1.2, "inertia_max", inertia_max, "in (0, 1.2]");
  c.require(inertia_min >= 0.0 && inertia_min <= inertia_max, "inertia_min", inertia_min,
            "in [0, inertia_max]");
  c.require(cognitive >= 0.0, "cognitive", cognitive, "≥ 0");
  c.require(social >= 0.0, "social", social, "≥ 0");
  c.require(max_velocity_fraction > 0.0 && max_velocity_fraction <= 1.0, "max_velocity_fraction",
            max_velocity_fraction, "in (0, 1]");
  c.require(stall_iterations >= 1, "stall_iterations", stall_iterations, "≥ 1");
  return c.ok;
}

bool GaMsaaOptions::IsValid(std::string* error) const {
  if (!commonValid(common, "GaMsaaOptions", error)) return false;
  Check c{error, "GaMsaaOptions"};
  c.require(population >= 4, "population", population, "≥ 4");
  c.require(ga_generations >= 1 && ga_generations < common.max_iterations, "ga_generations",
            ga_generations, "in [1, common.max_iterations)");
  c.require(crossover_rate >= 0.0 && crossover_rate <= 1.0, "crossover_rate", crossover_rate,
            "in [0, 1]");
  c.require(blend_alpha >= 0.0, "blend_alpha", blend_alpha, "≥ 0");
  c.require(mutation_rate >= 0.0 && mutation_rate <= 1.0, "mutation_rate", mutation_rate,
            "in [0, 1]");
  c.require(mutation_sigma_fraction > 0.0, "mutation_sigma_fraction", mutation_sigma_fraction,
            "> 0");
  c.require(tournament_size >= 2, "tournament_size", tournament_size, "≥ 2");
  c.require(elite >= 0 && elite < population, "elite", elite, "in [0, population)");
  c.require(sa_moves_per_level >= 1, "sa_moves_per_level", sa_moves_per_level, "≥ 1");
  c.require(sa_initial_temperature > 0.0, "sa_initial_temperature", sa_initial_temperature, "> 0");
  c.require(sa_cooling > 0.0 && sa_cooling < 1.0, "sa_cooling", sa_cooling, "in (0, 1)");
  c.require(sa_initial_step_fraction > 0.0, "sa_initial_step_fraction", sa_initial_step_fraction,
            "> 0");
  c.require(sa_target_acceptance > 0.0 && sa_target_acceptance < 1.0, "sa_target_acceptance",
            sa_target_acceptance, "in (0, 1)");
  c.require(stall_iterations >= 1, "stall_iterations", stall_iterations, "≥ 1");
  return c.ok;
}

bool EkfQibasOptions::IsValid(std::string* error) const {
  if (!commonValid(common, "EkfQibasOptions", error)) return false;
  Check c{error, "EkfQibasOptions"};
  c.require(ekf_passes >= 1 && ekf_passes < common.max_iterations, "ekf_passes", ekf_passes,
            "in [1, common.max_iterations)");
  c.require(ekf_prior_sigma_fraction > 0.0, "ekf_prior_sigma_fraction", ekf_prior_sigma_fraction,
            "> 0");
  c.require(ekf_measurement_sigma_m > 0.0, "ekf_measurement_sigma_m", ekf_measurement_sigma_m,
            "> 0");
  c.require(ekf_process_noise_fraction >= 0.0, "ekf_process_noise_fraction",
            ekf_process_noise_fraction, "≥ 0");
  c.require(bas_initial_step_fraction > 0.0, "bas_initial_step_fraction",
            bas_initial_step_fraction, "> 0");
  c.require(bas_antenna_ratio > 0.0, "bas_antenna_ratio", bas_antenna_ratio, "> 0");
  c.require(bas_step_decay > 0.0 && bas_step_decay < 1.0, "bas_step_decay", bas_step_decay,
            "in (0, 1)");
  c.require(stall_iterations >= 1, "stall_iterations", stall_iterations, "≥ 1");
  return c.ok;
}

std::vector<Eigen::VectorXd> chebyshevNodes(const Eigen::VectorXd& x_k, const Eigen::VectorXd& x_k1,
                                            const Eigen::VectorXd& x_k2, int num_nodes) {
  if (num_nodes < 1) {
    throw std::invalid_argument(fmt::format("chebyshevNodes: num_nodes = {} must be ≥ 1", num_nodes));
  }
  if (x_k1.size() != x_k.size() || x_k2.size() != x_k.size()) {
    throw std::invalid_argument("chebyshevNodes: x_k, x_k1, x_k2 differ in size");
  }
  const Eigen::VectorXd a = 0.5 * (x_k + x_k1);  // eq. 11
  const Eigen::VectorXd& b = x_k2;
  std::vector<Eigen::VectorXd> nodes;
  nodes.reserve(static_cast<std::size_t>(num_nodes));
  for (int m = 1; m <= num_nodes; ++m) {  // eq. 12
    const double c = std::cos((2.0 * m - 1.0) * M_PI / (2.0 * num_nodes));
    nodes.push_back(0.5 * (a + b) + 0.5 * (b - a) * c);
  }
  return nodes;
}

Summary solve(const IdentifierOptions& options, const IdentificationProblem& problem,
              Eigen::VectorXd* x) {
  if (x == nullptr) throw std::invalid_argument("solve: x is null");
  if (x->size() != problem.numParameters()) {
    throw std::invalid_argument(fmt::format("solve: x has {} entries, the problem has {} free "
                                            "parameters",
                                            x->size(), problem.numParameters()));
  }
  return std::visit(
      [&](const auto& o) -> Summary {
        using T = std::decay_t<decltype(o)>;
        detail::checkOptions(o);
        if constexpr (std::is_same_v<T, LmOptions>) return detail::solveLm(o, problem, x);
        if constexpr (std::is_same_v<T, IlmOptions>) return detail::solveIlm(o, problem, x);
        if constexpr (std::is_same_v<T, CilmOptions>) return detail::solveCilm(o, problem, x);
        if constexpr (std::is_same_v<T, IpsoOptions>) return detail::solveIpso(o, problem, x);
        if constexpr (std::is_same_v<T, GaMsaaOptions>) return detail::solveGaMsaa(o, problem, x);
        if constexpr (std::is_same_v<T, EkfQibasOptions>) {
          return detail::solveEkfQibas(o, problem, x);
        }
      },
      options);
}

std::string methodName(const IdentifierOptions& options) {
  static constexpr const char* kNames[] = {"LM", "ILM", "IPSO", "GA-MSAA", "EKF-QIBAS", "CILM"};
  return kNames[options.index()];
}

std::vector<std::string> methodNames() {
  return {"LM", "ILM", "IPSO", "GA-MSAA", "EKF-QIBAS", "CILM"};
}

IdentifierOptions defaultOptions(const std::string& method) {
  if (method == "LM") return LmOptions{};
  if (method == "ILM") return IlmOptions{};
  if (method == "IPSO") return IpsoOptions{};
  if (method == "GA-MSAA") return GaMsaaOptions{};
  if (method == "EKF-QIBAS") return EkfQibasOptions{};
  if (method == "CILM") return CilmOptions{};
  throw std::invalid_argument(fmt::format(
      "unknown identifier '{}': expected one of LM, ILM, IPSO, GA-MSAA, EKF-QIBAS, CILM", method));
}

namespace detail {

SolveTracker::SolveTracker(const IdentificationProblem& problem, const CommonOptions& common,
                           std::string method, Summary* summary)
    : problem_(problem), common_(common), summary_(summary),
      start_(std::chrono::steady_clock::now()) {
  summary_->method = std::move(method);
}

double SolveTracker::cost(const Eigen::VectorXd& x) {
  ++summary_->evaluations;
  return problem_.cost(x);
}

void SolveTracker::record(int iteration, const Eigen::VectorXd& best_x, double best_cost) {
  IterationRecord r;
  r.iteration = iteration;
  r.train_rmse_m = best_cost;
  r.test_rmse_m = problem_.hasTest() ? problem_.testRmse(best_x) : 0.0;
  r.evaluations = summary_->evaluations;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  summary_->records.push_back(r);
  summary_->iterations = iteration;
  if (common_.callback) common_.callback(r);
}

void SolveTracker::finish(Termination termination, const std::string& message,
                          const Eigen::VectorXd& best_x, double best_cost) {
  Summary& s = *summary_;
  s.termination = termination;
  s.message = message;
  s.final_train_rmse_m = best_cost;
  s.final_test_rmse_m = problem_.hasTest() ? problem_.testRmse(best_x) : 0.0;
  if (!s.records.empty()) {
    s.initial_train_rmse_m = s.records.front().train_rmse_m;
    const double threshold = best_cost + 1e-3 * (s.initial_train_rmse_m - best_cost);
    s.iterations_to_converge = s.records.back().iteration;
    for (const IterationRecord& r : s.records) {
      if (r.train_rmse_m <= threshold) {
        s.iterations_to_converge = r.iteration;
        break;
      }
    }
  }
  s.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace detail
}  // namespace smoothsim::calibration

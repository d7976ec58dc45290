#include "calibration/protocol.hpp"

#include "common/parallel_for.hpp"
#include "common/random.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numeric>
#include <span>
#include <stdexcept>

#include <fmt/format.h>

namespace smoothsim::calibration {
namespace {

MetricStats stats(const std::vector<double>& v) {
  MetricStats s;
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double e : v) ss += (e - s.mean) * (e - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

MeasurementSet pick(const MeasurementSet& all, const std::vector<int>& idx) {
  MeasurementSet out;
  out.reserve(idx.size());
  for (int i : idx) out.push_back(all[static_cast<std::size_t>(i)]);
  return out;
}

// Seeds each stochastic identifier per case and method, so a case can be rerun alone.
IdentifierOptions seeded(IdentifierOptions o, std::uint64_t seed) {
  std::visit([&](auto& m) { m.common.seed = seed; }, o);
  return o;
}

}  // namespace

std::vector<IdentifierOptions> ProtocolOptions::defaultMethods() {
  std::vector<IdentifierOptions> v;
  for (const std::string& name : methodNames()) v.push_back(defaultOptions(name));
  return v;
}

bool ProtocolOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (cases < 1) return fail(fmt::format("ProtocolOptions.cases = {} must be ≥ 1", cases));
  if (samples_per_case < 2) {
    return fail(fmt::format("ProtocolOptions.samples_per_case = {} must be ≥ 2", samples_per_case));
  }
  if (!(train_fraction > 0.0 && train_fraction < 1.0)) {
    return fail(fmt::format("ProtocolOptions.train_fraction = {} must be in (0, 1)", train_fraction));
  }
  if (methods.empty()) return fail("ProtocolOptions.methods is empty");
  if (threads < 1) return fail(fmt::format("ProtocolOptions.threads = {} must be ≥ 1", threads));
  return problem.IsValid(error);
}

ComparisonResult runComparison(const kinematics::RobotModel& model,
                               const MeasurementSet& measurements, const ProtocolOptions& options,
                               const kinematics::ParamVector* x_true) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("runComparison: " + why);
  if (static_cast<int>(measurements.size()) < options.samples_per_case) {
    throw std::invalid_argument(fmt::format(
        "runComparison: {} measurements, fewer than samples_per_case = {}", measurements.size(),
        options.samples_per_case));
  }
  const int n_train = static_cast<int>(std::lround(options.train_fraction * options.samples_per_case));
  if (n_train < 1 || n_train >= options.samples_per_case) {
    throw std::invalid_argument("runComparison: train_fraction leaves an empty train or test set");
  }
  common::Rng rng(options.seed);
  ComparisonResult result;
  // The cases, drawn in order from one random stream: their train/test split, problem and BC.
  std::vector<std::unique_ptr<const CalibrationProblem>> problems;
  for (int c = 0; c < options.cases; ++c) {
    // Partial Fisher–Yates: the first samples_per_case of a shuffled index list, in drawn order;
    // the first 80 % train, the rest test.
    std::vector<int> idx(measurements.size());
    std::iota(idx.begin(), idx.end(), 0);
    common::shuffleFirst(std::span<int>(idx), static_cast<std::size_t>(options.samples_per_case), rng);
    CaseResult cr;
    cr.train_indices.assign(idx.begin(), idx.begin() + n_train);
    cr.test_indices.assign(idx.begin() + n_train, idx.begin() + options.samples_per_case);
    auto problem = std::make_unique<const CalibrationProblem>(
        model, pick(measurements, cr.train_indices), pick(measurements, cr.test_indices),
        options.mask, options.problem);
    cr.identifiability = problem->identifiability();
    for (int k = 0; k < problem->numParameters(); ++k) cr.parameter_names.push_back(problem->parameterName(k));
    cr.before_point_errors_m = problem->testErrors(Eigen::VectorXd::Zero(problem->numParameters()));
    cr.before = errorMetrics(cr.before_point_errors_m);
    if (x_true) cr.true_combinations = problem->combinationsOf(*x_true);
    cr.methods.resize(options.methods.size());
    result.cases.push_back(std::move(cr));
    problems.push_back(std::move(problem));
  }
  // Every (case, method) solve: a task writing only its own slot.
  const std::size_t n_methods = options.methods.size();
  std::mutex progress_mutex;
  parallelFor(result.cases.size() * n_methods, options.threads, [&](std::size_t t) {
    const std::size_t c = t / n_methods, m = t % n_methods;
    const CalibrationProblem& problem = *problems[c];
    CaseResult::Method& out = result.cases[c].methods[m];
    out.x = Eigen::VectorXd::Zero(problem.numParameters());
    const std::uint64_t seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(c) * 101ULL + m;
    out.summary = solve(seeded(options.methods[m], seed), problem, &out.x);
    out.point_errors_m = problem.testErrors(out.x);
    out.test = errorMetrics(out.point_errors_m);
    if (x_true) out.combination_error = out.x - result.cases[c].true_combinations;
    if (options.progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(static_cast<int>(c), out.summary.method, out.summary);
    }
  });
  // The statistics over the cases, per method.
  std::vector<std::vector<double>> rmse(n_methods), mean(n_methods), max(n_methods),
      iters(n_methods), conv(n_methods), time(n_methods);
  std::vector<double> bc_rmse, bc_mean, bc_max;
  for (const CaseResult& cr : result.cases) {
    bc_rmse.push_back(cr.before.rmse_m);
    bc_mean.push_back(cr.before.mean_m);
    bc_max.push_back(cr.before.max_m);
    for (std::size_t m = 0; m < n_methods; ++m) {
      const CaseResult::Method& out = cr.methods[m];
      rmse[m].push_back(out.test.rmse_m);
      mean[m].push_back(out.test.mean_m);
      max[m].push_back(out.test.max_m);
      iters[m].push_back(out.summary.iterations);
      conv[m].push_back(out.summary.iterations_to_converge);
      time[m].push_back(out.summary.time_s);
    }
  }
  result.before.method = "BC";
  result.before.rmse_m = stats(bc_rmse);
  result.before.mean_m = stats(bc_mean);
  result.before.max_m = stats(bc_max);
  for (std::size_t m = 0; m < n_methods; ++m) {
    MethodStats s;
    s.method = methodName(options.methods[m]);
    s.rmse_m = stats(rmse[m]);
    s.mean_m = stats(mean[m]);
    s.max_m = stats(max[m]);
    s.iterations = stats(iters[m]);
    s.iterations_to_converge = stats(conv[m]);
    s.time_s = stats(time[m]);
    result.methods.push_back(s);
  }
  return result;
}

}  // namespace smoothsim::calibration

// Calibration speed targets (issue 4): one LM/ILM/CILM solve of a 120-sample case < 20 ms; the
// whole comparison (10 cases × 6 methods) < 60 s. Floors measured in the same run: one objective
// evaluation and one Jacobian of the same case.
#include "calibration/identifier.hpp"
#include "calibration/protocol.hpp"
#include "calibration/scenario.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace smoothsim::calibration;

const PaperScenario& scenario() {
  static const PaperScenario s = makeScenario();
  return s;
}

const CalibrationProblem& caseProblem() {
  static const CalibrationProblem p = [] {
    const auto& m = scenario().measurements;
    return CalibrationProblem(scenario().trackerNominal(), MeasurementSet(m.begin(), m.begin() + 120),
                              MeasurementSet(m.begin() + 120, m.begin() + 150));
  }();
  return p;
}

void solveOnce(benchmark::State& state, const IdentifierOptions& options) {
  const CalibrationProblem& p = caseProblem();
  double rmse = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
    const Summary s = solve(options, p, &x);
    rmse = s.final_test_rmse_m;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["test_rmse_mm"] = rmse * 1e3;
}

void BM_Objective120(benchmark::State& state) {
  const CalibrationProblem& p = caseProblem();
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
  for (auto _ : state) benchmark::DoNotOptimize(p.cost(x));
}
void BM_Jacobian120(benchmark::State& state) {
  const CalibrationProblem& p = caseProblem();
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
  Eigen::MatrixXd J;
  for (auto _ : state) {
    p.jacobian(x, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
void BM_SolveLm120(benchmark::State& state) { solveOnce(state, LmOptions{}); }
void BM_SolveIlm120(benchmark::State& state) { solveOnce(state, IlmOptions{}); }
void BM_SolveCilm120(benchmark::State& state) { solveOnce(state, CilmOptions{}); }
void BM_SolveIpso120(benchmark::State& state) { solveOnce(state, IpsoOptions{}); }
void BM_SolveGaMsaa120(benchmark::State& state) { solveOnce(state, GaMsaaOptions{}); }
void BM_SolveEkfQibas120(benchmark::State& state) { solveOnce(state, EkfQibasOptions{}); }

void BM_FullComparison(benchmark::State& state) {
  ProtocolOptions o;  // 10 cases × 150 samples × 6 methods (the paper's protocol)
  for (auto _ : state) {
    const ComparisonResult r = runComparison(scenario().trackerNominal(), scenario().measurements, o);
    state.counters["cilm_rmse_mm"] = r.methods.back().rmse_m.mean * 1e3;
  }
}

}  // namespace

BENCHMARK(BM_Objective120)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Jacobian120)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveLm120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveIlm120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveCilm120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveIpso120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveGaMsaa120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SolveEkfQibas120)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullComparison)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();

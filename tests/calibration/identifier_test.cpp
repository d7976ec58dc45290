// The six identifiers: exact recovery on noise-free data, the CILM step (eq. 11–12), the
// metaheuristics' improvement and reproducibility, option validation.
#include "calibration/identifier.hpp"
#include "calibration/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace smoothsim;
using namespace smoothsim::calibration;
namespace km = smoothsim::kinematics;

namespace {

struct Split {
  MeasurementSet train, test;
};

Split split(const MeasurementSet& all, int n_train) {
  Split s;
  s.train.assign(all.begin(), all.begin() + n_train);
  s.test.assign(all.begin() + n_train, all.end());
  return s;
}

}  // namespace

TEST_CASE("identifiers: LM, ILM and CILM recover the identifiable errors from noise-free data",
          "[calibration][identifier]") {
  ScenarioOptions so;
  so.name = "geometric_only";
  so.num_poses = 150;
  const PaperScenario s = makeScenario(so);
  const Split d = split(s.measurements, 120);
  const CalibrationProblem p(s.trackerNominal(), d.train, d.test);
  const Eigen::VectorXd truth = p.combinationsOf(s.paperTrueErrors());
  for (const IdentifierOptions& o : {IdentifierOptions{LmOptions{}}, IdentifierOptions{IlmOptions{}},
                                     IdentifierOptions{CilmOptions{}}}) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
    const Summary sum = solve(o, p, &x);
    INFO(sum.BriefReport());
    CHECK(sum.converged());
    CHECK(sum.final_train_rmse_m < 1e-9);  // 1e-6 mm
    CHECK(sum.final_test_rmse_m < 1e-9);
    CHECK(sum.records.front().train_rmse_m > 1e-4);
    for (int k = 0; k < p.numParameters(); ++k) {
      INFO(p.parameterName(k) << ": identified " << x[k] << ", true " << truth[k]);
      CHECK(std::abs(x[k] - truth[k]) < (p.isLength(k) ? 1e-9 : 1e-8));  // 1e-6 mm / 1e-8 rad
    }
  }
}

TEST_CASE("CILM: the nodes follow paper eq. 11–12 (1-D)", "[calibration][identifier][cilm]") {
  Eigen::VectorXd xk(1), xk1(1), xk2(1);
  xk << 0.0;
  xk1 << 2.0;
  xk2 << 3.0;
  // a = (0 + 2)/2 = 1, b = 3: nodes 2 + cos((2m − 1)π/(2M)) for M = 4.
  const auto nodes = chebyshevNodes(xk, xk1, xk2, 4);
  REQUIRE(nodes.size() == 4);
  const double expected[] = {2.0 + std::cos(M_PI / 8), 2.0 + std::cos(3 * M_PI / 8),
                             2.0 + std::cos(5 * M_PI / 8), 2.0 + std::cos(7 * M_PI / 8)};
  for (int m = 0; m < 4; ++m) CHECK(nodes[static_cast<std::size_t>(m)][0] == Approx(expected[m]).epsilon(1e-15));
  // Symmetric about the midpoint, strictly inside (a, b); M = 1 gives the midpoint.
  CHECK(nodes[0][0] + nodes[3][0] == Approx(4.0));
  CHECK(chebyshevNodes(xk, xk1, xk2, 1)[0][0] == Approx(2.0));
  CHECK_THROWS_WITH(chebyshevNodes(xk, xk1, xk2, 0), Catch::Contains("num_nodes"));
}

TEST_CASE("CILM: the nodes follow paper eq. 11–12 (24-D)", "[calibration][identifier][cilm]") {
  Eigen::VectorXd xk(24), xk1(24), xk2(24);
  for (int i = 0; i < 24; ++i) {
    xk[i] = std::sin(i + 1.0);
    xk1[i] = std::cos(2.0 * i);
    xk2[i] = 0.1 * i - 1.0;
  }
  const int M = 7;
  const auto nodes = chebyshevNodes(xk, xk1, xk2, M);
  REQUIRE(nodes.size() == static_cast<std::size_t>(M));
  for (int m = 1; m <= M; ++m) {
    for (int i = 0; i < 24; ++i) {
      const double a = (xk[i] + xk1[i]) / 2.0, b = xk2[i];
      const double want = (a + b) / 2.0 + (b - a) / 2.0 * std::cos((2.0 * m - 1.0) * M_PI / (2.0 * M));
      CHECK(nodes[static_cast<std::size_t>(m - 1)][i] == Approx(want).epsilon(1e-14).margin(1e-15));
    }
  }
}

TEST_CASE("identifiers: each metaheuristic improves on BC and is reproducible for a seed",
          "[calibration][identifier]") {
  ScenarioOptions so;
  so.num_poses = 60;
  const PaperScenario s = makeScenario(so);
  const Split d = split(s.measurements, 48);
  const CalibrationProblem p(s.trackerNominal(), d.train, d.test);
  const double bc_train = p.cost(Eigen::VectorXd::Zero(p.numParameters()));
  const double bc_test = p.testRmse(Eigen::VectorXd::Zero(p.numParameters()));
  for (const std::string name : {"IPSO", "GA-MSAA", "EKF-QIBAS"}) {
    IdentifierOptions o = defaultOptions(name);
    std::visit([](auto& m) { m.common.seed = 7; }, o);
    Eigen::VectorXd x1 = Eigen::VectorXd::Zero(p.numParameters()), x2 = x1, x3 = x1;
    const Summary s1 = solve(o, p, &x1);
    const Summary s2 = solve(o, p, &x2);
    INFO(s1.BriefReport());
    CHECK(s1.final_train_rmse_m < 0.8 * bc_train);
    CHECK(s1.final_test_rmse_m < bc_test);
    CHECK(x1 == x2);  // bit-reproducible
    CHECK(s1.evaluations == s2.evaluations);
    CHECK(s1.records.size() == s2.records.size());
    std::visit([](auto& m) { m.common.seed = 8; }, o);
    solve(o, p, &x3);
    CHECK(x3 != x1);
    // Per-iteration records are monotone in the best train RMSE.
    for (std::size_t i = 1; i < s1.records.size(); ++i) {
      CHECK(s1.records[i].train_rmse_m <= s1.records[i - 1].train_rmse_m);
    }
  }
}

TEST_CASE("identifiers: default options are valid, invalid ones name the field",
          "[calibration][identifier]") {
  std::string why;
  for (const std::string& name : methodNames()) {
    const IdentifierOptions o = defaultOptions(name);
    std::visit([&](const auto& m) { CHECK(m.IsValid(&why)); }, o);
    CHECK(methodName(o) == name);
  }
  CHECK_THROWS_WITH(defaultOptions("SGD"), Catch::Contains("unknown identifier"));

  ScenarioOptions so;
  so.name = "geometric_only";
  so.num_poses = 20;
  const PaperScenario s = makeScenario(so);
  const CalibrationProblem p(s.trackerNominal(), s.measurements, {});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
  auto rejects = [&](IdentifierOptions o, const char* field) {
    INFO(field);
    CHECK_THROWS_WITH(solve(o, p, &x), Catch::Contains(field));
  };
  LmOptions lm;
  lm.damping_factor = 1.0;
  rejects(lm, "LmOptions.damping_factor");
  lm = {};
  lm.common.max_iterations = 0;
  rejects(lm, "LmOptions.common.max_iterations");
  IlmOptions ilm;
  ilm.initial_damping_tau = -1;
  rejects(ilm, "IlmOptions.initial_damping_tau");
  CilmOptions cilm;
  cilm.num_nodes = 0;
  rejects(cilm, "CilmOptions.num_nodes");
  IpsoOptions pso;
  pso.inertia_min = 0.95;
  rejects(pso, "IpsoOptions.inertia_min");
  GaMsaaOptions ga;
  ga.sa_cooling = 1.0;
  rejects(ga, "GaMsaaOptions.sa_cooling");
  ga = {};
  ga.ga_generations = ga.common.max_iterations;
  rejects(ga, "GaMsaaOptions.ga_generations");
  EkfQibasOptions ekf;
  ekf.ekf_measurement_sigma_m = 0.0;
  rejects(ekf, "EkfQibasOptions.ekf_measurement_sigma_m");
  Eigen::VectorXd wrong(3);
  CHECK_THROWS_WITH(solve(LmOptions{}, p, &wrong), Catch::Contains("free parameters"));
}

TEST_CASE("identifiers: records start at BC and the Summary bookkeeping is consistent",
          "[calibration][identifier]") {
  ScenarioOptions so;
  so.num_poses = 60;
  const PaperScenario s = makeScenario(so);
  const Split d = split(s.measurements, 48);
  const CalibrationProblem p(s.trackerNominal(), d.train, d.test);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p.numParameters());
  int calls = 0;
  for (const std::string& name : methodNames()) {
    IdentifierOptions o = defaultOptions(name);
    std::visit([&](auto& m) { m.common.callback = [&](const IterationRecord&) { ++calls; }; }, o);
    Eigen::VectorXd x = zero;
    const Summary sum = solve(o, p, &x);
    INFO(sum.BriefReport());
    REQUIRE(!sum.records.empty());
    CHECK(sum.records.front().iteration == 0);
    CHECK(sum.records.front().train_rmse_m == Approx(p.cost(zero)));
    CHECK(sum.final_train_rmse_m == Approx(p.cost(x)));
    CHECK(sum.final_test_rmse_m == Approx(p.testRmse(x)));
    CHECK(sum.iterations_to_converge <= sum.iterations);
    CHECK(sum.evaluations > 0);
    CHECK(sum.time_s > 0.0);
  }
  CHECK(calls > 0);
}

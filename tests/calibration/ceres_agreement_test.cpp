// Our LM, ILM and CILM reach the same optimum as Ceres Solver on the identical problem (issue 9):
// same residuals and analytic Jacobian (bench/ceres_identification.hpp), same start, same data.
// The speed comparison lives in bench/ceres_bench.cpp; this is the correctness claim behind it.
#include "bench/ceres_identification.hpp"

#include "calibration/identifier.hpp"
#include "calibration/io/dataset_csv.hpp"
#include "calibration/registration.hpp"
#include "calibration/scenario.hpp"
#include "calibration/tracker_calibration.hpp"
#include "kinematics/robot_model.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace smoothsim;
using namespace smoothsim::calibration;

namespace {

// paper_tx200 (DH errors + compliance + gear errors + noise: a non-zero-residual optimum), the
// first 120 of 150 poses as the training set (the protocol's case size).
const CalibrationProblem& paperProblem() {
  static const CalibrationProblem p = [] {
    ScenarioOptions so;
    so.num_poses = 150;
    const PaperScenario s = makeScenario(so);
    return CalibrationProblem(s.trackerNominal(),
                              MeasurementSet(s.measurements.begin(), s.measurements.begin() + 120),
                              MeasurementSet{});
  }();
  return p;
}

// Real data: the committed IRB120 + FARO slice (reflector 1), registered, frames + DH (27 free):
// worse conditioned than paper_tx200 (base and reflector frames free).
const IdentificationProblem& realProblem() {
  static const IdentificationProblem p = [] {
    MeasurementSet data;
    for (const Measurement& m :
         calibration::io::readDataCsv(std::string(SMOOTHSIM_TEST_DATA_DIR) + "/irb120_faro_slice.csv").measurements) {
      if (m.reflector == 0) data.push_back(m);
    }
    const kinematics::RobotModel nominal = kinematics::irb120();
    return trackerProblem(nominal, registerFrames(nominal, data), data, {}, TermSet::kGeometric);
  }();
  return p;
}

double relativeDifference(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Tight Ceres (DENSE_QR, one block) from x = 0: the reference optimum, its solution in *x.
bench::CeresRun ceresReference(const IdentificationProblem& p, Eigen::VectorXd* x) {
  *x = Eigen::VectorXd::Zero(p.numParameters());
  const bench::CeresRun run = bench::solveWithCeres(
      p, bench::ceresOptions(ceres::DENSE_QR, bench::CeresTolerances::kTight),
      bench::CeresBlocks::kWhole, x);
  INFO(run.report);
  REQUIRE(run.usable);
  return run;
}

// Solves with `o` from x = 0, checks convergence and F within 1e-9 of Ceres' F; returns x.
Eigen::VectorXd checkSameCost(const IdentifierOptions& o, const IdentificationProblem& p,
                              double f_ceres) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
  const Summary sum = solve(o, p, &x);
  const double f = bench::halfSquaredNorm(p, x);
  INFO(sum.BriefReport() << "\nF ours " << f << ", F Ceres " << f_ceres);
  CHECK(sum.converged());
  CHECK(relativeDifference(f, f_ceres) < 1e-9);
  return x;
}

}  // namespace

TEST_CASE("Ceres agreement: LM, ILM, CILM and Ceres LM reach the same cost on paper_tx200",
          "[calibration][ceres]") {
  const CalibrationProblem& p = paperProblem();
  Eigen::VectorXd x_ceres;
  const bench::CeresRun ceres_run = ceresReference(p, &x_ceres);
  // The wrapper hands Ceres our objective: its final cost is ours at its solution.
  CHECK(relativeDifference(ceres_run.final_cost, bench::halfSquaredNorm(p, x_ceres)) < 1e-14);
  CHECK(ceres_run.final_cost < 0.5 * ceres_run.initial_cost);
  const Eigen::VectorXd& s = p.columnScales();
  for (const IdentifierOptions& o : {IdentifierOptions{LmOptions{}}, IdentifierOptions{IlmOptions{}},
                                     IdentifierOptions{CilmOptions{}}}) {
    const Eigen::VectorXd x = checkSameCost(o, p, ceres_run.final_cost);
    // The same point, not only the same cost: scaled variables (unit-RMS Jacobian columns).
    CHECK((x - x_ceres).cwiseQuotient(s).norm() < 1e-3 * x_ceres.cwiseQuotient(s).norm());
  }
}

TEST_CASE("Ceres agreement: LM, ILM and CILM (tight) reach Ceres' cost on real IRB120 data",
          "[calibration][ceres]") {
  const IdentificationProblem& p = realProblem();
  Eigen::VectorXd x_ceres;
  const bench::CeresRun ceres_run = ceresReference(p, &x_ceres);
  // CILM keeps the paper's constant damping and converges linearly on this problem: its default
  // stop (relative RMSE change 1e-9 per round) leaves it ~1e-8 above the optimum (BENCHMARKS.md),
  // so it is held to 1e-9 with its tolerances at the floor.
  for (const IdentifierOptions& o :
       {IdentifierOptions{LmOptions{}}, IdentifierOptions{IlmOptions{}},
        IdentifierOptions{bench::atTheFloor(CilmOptions{})}}) {
    checkSameCost(o, p, ceres_run.final_cost);
  }
}

TEST_CASE("Ceres agreement: one 3n block, per-pose blocks and the normal equations agree",
          "[calibration][ceres]") {
  const CalibrationProblem& p = paperProblem();
  double f_ref = 0.0;
  for (const auto& [solver, blocks] :
       {std::pair{ceres::DENSE_QR, bench::CeresBlocks::kWhole},
        std::pair{ceres::DENSE_QR, bench::CeresBlocks::kPerPose},
        std::pair{ceres::DENSE_NORMAL_CHOLESKY, bench::CeresBlocks::kWhole}}) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(p.numParameters());
    const bench::CeresRun r =
        bench::solveWithCeres(p, bench::ceresOptions(solver, bench::CeresTolerances::kTight), blocks, &x);
    INFO(r.report);
    REQUIRE(r.usable);
    if (f_ref == 0.0) f_ref = r.final_cost;
    CHECK(relativeDifference(r.final_cost, f_ref) < 1e-12);
  }
}

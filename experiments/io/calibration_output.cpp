#include "experiments/io/calibration_output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/io/h5_writer.hpp"
#include "metrology/io/plot.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

namespace cal = smoothsim::calibration;
namespace km = smoothsim::kinematics;
namespace fs = std::filesystem;

constexpr double kMmPerM = 1e3;

}  // namespace

double displayValue(double value, bool length) { return value * (length ? kMmPerM : 180.0 / M_PI); }

void writeCalibrationFigures(const fs::path& dir, const cal::ComparisonResult& r) {
  namespace mio = smoothsim::metrology::io;
  std::vector<std::string> names = {"BC"};
  for (const auto& m : r.methods) names.push_back(m.method);
  auto bars = [&](const char* file, const char* title, const char* y, auto pick, bool with_bc,
                  double unit) {
    mio::BarChart chart;
    chart.title = title;
    chart.x_label = "method";
    chart.y_label = y;
    mio::BarSeries s;
    s.label = "mean ± std over cases";
    if (with_bc) {
      chart.categories.push_back("BC");
      s.values.push_back(pick(r.before).mean * unit);
      s.errors.push_back(pick(r.before).std * unit);
    }
    for (const auto& m : r.methods) {
      chart.categories.push_back(m.method);
      s.values.push_back(pick(m).mean * unit);
      s.errors.push_back(pick(m).std * unit);
    }
    chart.series.push_back(s);
    mio::writeBarChart(chart, dir / file);
  };
  bars(
      "rmse_bars", "Test RMSE (paper Fig 4a)", "RMSE [mm]",
      [](const cal::MethodStats& s) { return s.rmse_m; }, true, kMmPerM);
  bars(
      "mean_bars", "Test mean error (paper Fig 4b)", "Mean [mm]",
      [](const cal::MethodStats& s) { return s.mean_m; }, true, kMmPerM);
  bars(
      "max_bars", "Test max error (paper Fig 4c)", "Max [mm]",
      [](const cal::MethodStats& s) { return s.max_m; }, true, kMmPerM);
  bars(
      "time_bars", "Identification time (paper Fig 4d)", "time [s]",
      [](const cal::MethodStats& s) { return s.time_s; }, false, 1.0);

  // Convergence curves of case 1 (paper Fig 6): train and test RMSE per iteration.
  for (const bool test : {false, true}) {
    mio::LinePlot plot;
    plot.title =
        fmt::format("{} RMSE per iteration, case 1 (paper Fig 6)", test ? "Test" : "Train");
    plot.x_label = "iteration";
    plot.y_label = "RMSE [mm]";
    plot.log_y = true;
    for (const auto& m : r.cases.front().methods) {
      mio::Series s;
      s.label = m.summary.method;
      for (const auto& rec : m.summary.records) {
        s.x.push_back(rec.iteration);
        s.y.push_back((test ? rec.test_rmse_m : rec.train_rmse_m) * kMmPerM);
      }
      plot.series.push_back(s);
    }
    mio::writeLinePlot(plot, dir / (test ? "convergence_test" : "convergence_train"));
  }

  // Per-test-point errors of case 1 (paper Fig 5).
  mio::LinePlot points;
  points.title = "Position error per test point, case 1 (paper Fig 5)";
  points.x_label = "test point";
  points.y_label = "error [mm]";
  auto pointSeries = [](const std::string& label, const std::vector<double>& e) {
    mio::Series s;
    s.label = label;
    s.style = mio::SeriesStyle::kLinePoints;
    for (std::size_t i = 0; i < e.size(); ++i) {
      s.x.push_back(static_cast<double>(i + 1));
      s.y.push_back(e[i] * kMmPerM);
    }
    return s;
  };
  points.series.push_back(pointSeries("BC", r.cases.front().before_point_errors_m));
  for (const auto& m : r.cases.front().methods) {
    points.series.push_back(pointSeries(m.summary.method, m.point_errors_m));
  }
  mio::writeLinePlot(points, dir / "point_errors");
}

void writeCalibrationH5(const fs::path& path,
                        const CalibrationRunSettings& st,
                        const cal::PaperScenario& scenario,
                        const cal::ComparisonResult& r,
                        const cal::CalibrationProblem& reference) {
  H5Writer h5(path);
  h5.attr("/", "git_revision", std::string(smoothsim::kGitRevision));
  h5.attr("/", "scenario", st.scenario);
  h5.attr("/", "scenario_seed", static_cast<std::uint64_t>(st.scenario_seed));
  h5.attr("/", "seed", static_cast<std::uint64_t>(st.seed));
  h5.attr("/", "cases", static_cast<std::uint64_t>(st.cases));
  h5.attr("/", "samples_per_case", static_cast<std::uint64_t>(st.samples_per_case));
  h5.attr("/", "units", std::string("lengths mm, angles deg, RMSE mm, time s"));
  // Parameters: names as one newline-separated attribute, true combinations per case.
  std::string names;
  for (const auto& n : r.cases.front().parameter_names) names += n + "\n";
  h5.attr("/parameters", "names", names);
  const auto n = static_cast<std::size_t>(reference.numParameters());
  std::vector<double> truth, layout_truth;
  for (const auto& c : r.cases) {
    for (std::size_t k = 0; k < n; ++k) {
      truth.push_back(displayValue(c.true_combinations[static_cast<Eigen::Index>(k)],
                                   reference.isLength(static_cast<int>(k))));
    }
  }
  h5.doubles("/parameters", "true_combinations", truth, r.cases.size(), n);
  const km::ParamVector x_true = scenario.paperTrueErrors();
  for (int i = 0; i < km::kNumParams; ++i) {
    layout_truth.push_back(displayValue(x_true[i], km::isLengthParameter(i)));
  }
  h5.doubles("/parameters", "true_errors_layout39", layout_truth, km::kNumParams);
  const auto& id = reference.identifiability();
  h5.doubles("/identifiability", "candidate_singular_values",
             std::vector<double>(
                 id.candidate_singular_values.data(),
                 id.candidate_singular_values.data() + id.candidate_singular_values.size()),
             static_cast<std::size_t>(id.candidate_singular_values.size()));
  h5.attr("/identifiability", "rank", static_cast<std::uint64_t>(id.rank));
  h5.attr("/identifiability", "free_condition_number", id.free_condition_number);

  std::vector<double> bc_points;
  for (const auto& c : r.cases) {
    for (double e : c.before_point_errors_m) bc_points.push_back(e * kMmPerM);
  }
  const auto n_test = static_cast<std::size_t>(r.cases.front().test_indices.size());
  h5.doubles("/bc", "test_point_errors_mm", bc_points, r.cases.size(), n_test);
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const std::string g = "/methods/" + r.methods[m].method;
    std::vector<double> x, points, rmse;
    for (std::size_t c = 0; c < r.cases.size(); ++c) {
      const auto& cm = r.cases[c].methods[m];
      for (std::size_t k = 0; k < n; ++k) {
        x.push_back(displayValue(cm.x[static_cast<Eigen::Index>(k)],
                                 reference.isLength(static_cast<int>(k))));
      }
      for (double e : cm.point_errors_m) points.push_back(e * kMmPerM);
      rmse.push_back(cm.test.rmse_m * kMmPerM);
      // Curves: columns iteration, train_rmse_mm, test_rmse_mm, evaluations, time_s.
      std::vector<double> curve;
      for (const auto& rec : cm.summary.records) {
        curve.insert(curve.end(),
                     {static_cast<double>(rec.iteration), rec.train_rmse_m * kMmPerM,
                      rec.test_rmse_m * kMmPerM, static_cast<double>(rec.evaluations), rec.time_s});
      }
      const std::string cg = fmt::format("{}/case_{}", g, c + 1);
      h5.doubles(cg, "curve", curve, cm.summary.records.size(), 5);
      h5.attr(cg, "columns",
              std::string("iteration,train_rmse_mm,test_rmse_mm,evaluations,time_s"));
      h5.attr(cg, "termination", std::string(cal::toString(cm.summary.termination)));
      h5.attr(cg, "time_s", cm.summary.time_s);
    }
    h5.doubles(g, "identified", x, r.cases.size(), n);
    h5.doubles(g, "test_point_errors_mm", points, r.cases.size(), n_test);
    h5.doubles(g, "test_rmse_mm", rmse, r.cases.size());
  }
  h5.commit();
}

}  // namespace smoothsim::experiments

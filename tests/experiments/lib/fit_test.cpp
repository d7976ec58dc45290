// The fit to the baseline (experiments/fit.hpp): option checks, recovery of a known Preston
// coefficient from targets the model itself produced, and the config write-back.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "experiments/lib/fit.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SMOOTHSIM_TEST_DATA_DIR) + "/../../experiments/configs";

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

using smoothsim::experiments::FitOptions;

TEST_CASE("fit: options are checked, naming the field") {
  FitOptions o;
  std::string why;
  CHECK(o.IsValid(&why));
  o.parameters = {"process.preston_m2_per_N", "tool.nominal_compression_mm", "process.passes"};
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("1 or 2") != std::string::npos);
  o.parameters = {"process.pitch_mm"};
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("process.pitch_mm") != std::string::npos);
  o = FitOptions{};
  o.max_evaluations = 2;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("max_evaluations") != std::string::npos);
}

TEST_CASE("fit: recovers the Preston coefficient that produced the BC targets") {
  // Targets made by the model itself at k_p = 9e-13 m²/N (Experiment III, --quick); the fit
  // starts from the config's value and must find k_p again. The band-passed rms falls
  // monotonically with k_p (the ripple decays as exp(−k_p v k_w T t)), so k_p is identifiable.
  using namespace smoothsim::experiments;
  ExperimentConfig config = loadExperimentConfig(kConfigs + "/exp3.toml");
  config.groups.resize(1);  // BC only
  RunOptions run;
  run.quick = true;
  const double k_true = 9e-13;
  const ExperimentConfig truth = withParameters(config, {"process.preston_m2_per_N"}, {k_true});
  const ExperimentSetup setup = prepareExperiment(truth, run);
  GroupResult bc = executeGroup(setup, 0);
  smoothGroup(setup, setup.config.removal.options, &bc);
  config.groups[0].paper.initial_pv_nm.reset();  // absolute targets (no final/initial ratios)
  config.groups[0].paper.initial_rms_nm.reset();
  config.groups[0].paper.final_pv_nm = bc.final_eval.statistics.pv_m * 1e9;
  config.groups[0].paper.final_rms_nm = bc.final_eval.statistics.rms_m * 1e9;
  // The ripple really is smoothed at the true value (else the test could not discriminate).
  REQUIRE(*config.groups[0].paper.final_rms_nm < 0.9 * bc.initial_eval.statistics.rms_m * 1e9);

  FitOptions options;
  options.parameters = {"process.preston_m2_per_N"};
  options.max_evaluations = 30;
  options.objective_target = 1e-8;
  options.objective_tolerance = 1e-10;  // converge on the parameter, not just a small misfit
  const FitResult fit = fitBaseline(config, run, options);
  INFO(fit.BriefReport());
  REQUIRE(fit.values.size() == 1);
  CHECK(fit.values[0] == Approx(k_true).epsilon(0.02));
  CHECK(fit.best.objective < 1e-4);
  CHECK(fit.history.size() <= 30);
  CHECK(fit.start[0] == config.removal.options.process.preston_m2_per_N);
}

TEST_CASE("fit: the result is written into the config, comments kept, [fit] replaced") {
  using namespace smoothsim::experiments;
  const std::string original = readText(kConfigs + "/exp1.toml");
  FitResult fit;
  fit.experiment_id = "I";
  fit.keys = {"process.preston_m2_per_N", "tool.nominal_compression_mm"};
  fit.start = {1.5e-12, 2.0};
  fit.values = {7.25e-13, 3.5};
  fit.target_pv_nm = 275.778;
  fit.target_rms_nm = 20.339;
  fit.best = {fit.values, 300.0, 106.0, 270.0, 21.0, 0.0025};
  const std::string once = configTextWithFit(original, fit, "2026-12-14", "abc123");
  const std::string twice = configTextWithFit(once, fit, "2026-12-15", "abc124");

  const fs::path file = fs::temp_directory_path() / "smoothsim_fit_test_exp1.toml";
  {
    std::ofstream out(file);
    out << twice;
  }
  // Same directory-relative meaning: the config loads, with the fitted values.
  const ExperimentConfig c = loadExperimentConfig(file.string());
  CHECK(c.removal.options.process.preston_m2_per_N == Approx(7.25e-13).epsilon(1e-12));
  CHECK(c.removal.options.tool.nominal_compression_m == Approx(3.5e-3).epsilon(1e-12));
  CHECK(c.fit.at("nominal.date") == "2026-12-15");
  CHECK(c.fit.count("nominal.achieved_final_rms_nm") == 1);
  // One [fit.nominal] table (the legacy [fit] replaced), the key lines marked with the latest
  // date and keeping their comments.
  auto tables = [](const std::string& text, const std::string& header) {
    std::size_t n = 0;
    for (std::size_t p = text.find(header); p != std::string::npos; p = text.find(header, p + 1)) ++n;
    return n;
  };
  CHECK(tables(twice, "\n[fit.nominal]") == 1);
  CHECK(tables(twice, "\n[fit]") == 0);
  // The nominal fit is the config's own (its key lines): no separate options for it.
  CHECK(c.removal_fitted.count(smoothsim::toolpath::HeightReference::kNominal) == 0);

  // A touch-off fit goes into [fit.touch_off] only; a run under touch_off uses its values.
  FitResult touch = fit;
  touch.height_reference = smoothsim::toolpath::HeightReference::kTouchOff;
  touch.config_reference = false;
  touch.values = {2.5e-12, 0.75};
  const std::string both = configTextWithFit(twice, touch, "2026-12-16", "abc125");
  CHECK(tables(both, "\n[fit.touch_off]") == 1);
  CHECK(tables(both, "\n[fit.nominal]") == 1);
  const ExperimentConfig cb = loadExperimentConfig(parseTomlText(both, file.string()), file.string());
  CHECK(cb.removal.options.process.preston_m2_per_N == Approx(7.25e-13).epsilon(1e-12));
  RunOptions under;
  under.height_reference = smoothsim::toolpath::HeightReference::kTouchOff;
  const ExperimentConfig touched = effectiveConfig(cb, under);
  CHECK(touched.removal.options.process.preston_m2_per_N == Approx(2.5e-12).epsilon(1e-12));
  CHECK(touched.removal.options.tool.nominal_compression_m == Approx(0.75e-3).epsilon(1e-12));
  CHECK(touched.removal.path.step_m == cb.removal.path.step_m);
  CHECK(twice.find("# FIT 2026-12-15: FIT candidate") != std::string::npos);
  CHECK(twice.find("FIT 2026-12-14") == std::string::npos);
  // Everything else is untouched: the [[group]] entries are still there.
  CHECK(c.groups.size() == 4);

  fit.keys = {"tool.no_such_key_mm"};
  CHECK_THROWS_AS(configTextWithFit(original, fit, "2026-12-14", "x"), std::invalid_argument);
}

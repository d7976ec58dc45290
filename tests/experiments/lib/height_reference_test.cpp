// The height reference through the experiment pipeline (experiments/lib/pipeline.hpp): a tool
// that is longer than the controller believes is a pure constant normal offset of the path; the
// touch-off finds it and takes it off, so the part comes out as with no path error at all —
// under both removal engines. Plus the config keys and their errors.

#include <catch2/catch.hpp>

#include <string>

#include "experiments/lib/pipeline.hpp"
#include "tests/experiments/lib/small_case.hpp"

namespace {

using namespace smoothsim::experiments;
namespace tp = smoothsim::toolpath;
namespace kin = smoothsim::kinematics;
using smoothsim::experiments::test::maxRelativeDifference;
using smoothsim::experiments::test::smallCase;

}  // namespace

TEST_CASE("touch-off: a constant normal offset gives the no-error surface, both engines",
          "[touch_off]") {
  for (const auto engine : {smoothsim::removal::EngineType::kFft,
                            smoothsim::removal::EngineType::kExact}) {
    ExperimentConfig config = smallCase();
    config.removal.options.engine.type = engine;
    config.height_reference = tp::HeightReference::kTouchOff;
    config.touch_off_xy_m = {0.01, -0.005};  // off centre: the offset is the same everywhere
    ExperimentSetup setup = prepareExperiment(config, {});
    // The true robot is the controller's model with a tool 0.3 mm longer along its axis (tool z
    // points into the part): e_n = −0.3 mm at every dwell point, nothing else wrong.
    const double extra_m = 0.3e-3;
    setup.truth = kin::exactRobot(setup.controller);
    setup.truth.geometric.flange_T_tool =
        setup.controller.flange_T_tool * Eigen::Translation3d(0, 0, extra_m);

    ExperimentSetup nominal_setup = setup;
    nominal_setup.config.height_reference = tp::HeightReference::kNominal;
    const GroupResult nominal = executeGroup(nominal_setup, 0);
    REQUIRE(nominal.path_errors.n_failed == 0);
    CHECK(nominal.path_errors.en_mean_m == Approx(-extra_m).epsilon(1e-9));
    CHECK(nominal.path_errors.en_std_m < 1e-12);

    GroupResult touched = executeGroup(setup, 0);  // the config's reference: touch_off
    REQUIRE(touched.touch_off);
    CHECK(touched.height_reference == tp::HeightReference::kTouchOff);
    CHECK(touched.touch_off->normal_error_m == Approx(-extra_m).epsilon(1e-9));
    CHECK(touched.path_errors.en_rms_m < 1e-12);
    smoothGroup(setup, setup.config.removal.options, &touched);

    GroupResult ideal;  // the same part along the same path with no error
    ideal.config = touched.config;
    ideal.errors.assign(setup.path.points.size(), tp::PathError{});
    smoothGroup(setup, setup.config.removal.options, &ideal);

    GroupResult offset = nominal;  // without the touch-off the offset does change the part
    smoothGroup(setup, setup.config.removal.options, &offset);

    INFO("engine " << (engine == smoothsim::removal::EngineType::kFft ? "fft" : "exact"));
    CHECK(maxRelativeDifference(touched.final_surface, ideal.final_surface) < 1e-12);
    CHECK(maxRelativeDifference(offset.final_surface, ideal.final_surface) > 1e-3);
  }
}

TEST_CASE("height reference keys: parsed from [process], outside-the-part point rejected",
          "[touch_off]") {
  auto load = [](const std::string& process) {
    const std::string text =
        "[experiment]\nid = \"III\"\n[[group]]\nname = \"BC\"\n[surface]\npreset = \"III\"\n"
        "part_diameter_mm = 80\n[process]\n" + process;
    return loadExperimentConfig(parseTomlText(text, "t.toml"), "t.toml");
  };
  const ExperimentConfig plain = load("");
  CHECK(plain.height_reference == tp::HeightReference::kNominal);
  CHECK(plain.touch_off_xy_m.isZero());
  const ExperimentConfig touched = load("height_reference = \"touch_off\"\ntouch_off_x_mm = 10\ntouch_off_y_mm = -20\n");
  CHECK(touched.height_reference == tp::HeightReference::kTouchOff);
  CHECK(touched.touch_off_xy_m.x() == Approx(0.010));
  CHECK(touched.touch_off_xy_m.y() == Approx(-0.020));
  CHECK_THROWS_WITH(load("height_reference = \"touch\"\n"),
                    Catch::Contains("key 'process.height_reference' (line 9)") &&
                        Catch::Contains("touch"));
  CHECK_THROWS_WITH(load("touch_off_x_mm = 30\ntouch_off_y_mm = 30\n"),
                    Catch::Contains("key 'process.touch_off_x_mm' (line 9)") &&
                        Catch::Contains("outside the part (radius 40 mm)"));
  CHECK_THROWS_WITH(load("touch_off_x_mm = [1]\n"), Catch::Contains("expected a number"));

  RunOptions run;
  run.height_reference = tp::HeightReference::kTouchOff;
  CHECK(effectiveConfig(plain, run).height_reference == tp::HeightReference::kTouchOff);
  CHECK(experimentLabel(effectiveConfig(plain, run)) == "III_touch_off");
  CHECK(experimentLabel(plain) == "III");
}

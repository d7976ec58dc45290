// End-to-end: Experiments I–III at --quick fidelity through the real command, then structure and
// physics sanity of summary.json, the regression check against the committed baseline, and the
// config / check error paths.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/cli/commands.hpp"
#include "experiments/io/summary.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SMOOTHSIM_TEST_DATA_DIR) + "/../../experiments/configs";
const std::string kBaseline = std::string(SMOOTHSIM_TEST_DATA_DIR) + "/baseline_quick.json";
// summary.json of `experiment run all` at default fidelity (regenerate with baseline_quick.json).
const std::string kDefaultBaseline = std::string(SMOOTHSIM_TEST_DATA_DIR) + "/baseline_default.json";

/// Runs `smoothsim <args>` in process (the commands registered as in main.cpp).
void runCli(const std::vector<std::string>& args) {
  CLI::App app;
  auto* experiment = app.add_subcommand("experiment");
  smoothsim::cli::addExperimentRunCommand(*experiment);
  smoothsim::cli::addCheckCommand(app);
  std::vector<const char*> argv{"smoothsim"};
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// `j` without its timing keys (time_s, *_time_s), which differ between any two runs.
nlohmann::json untimed(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k == "time_s" || (k.size() > 7 && k.compare(k.size() - 7, 7, "_time_s") == 0)) {
        it = j.erase(it);
      } else {
        *it = untimed(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) e = untimed(e);
  }
  return j;
}

}  // namespace

TEST_CASE("experiment run all --quick: structure and physics sanity, baseline check") {
  const fs::path out = fs::temp_directory_path() / "smoothsim_experiments_test";
  fs::remove_all(out);
  runCli({"experiment", "run", "all", "--quick", "--quiet", "--configs", kConfigs, "--out",
             out.string()});
  const fs::path summary_path = out / "summary.json";
  REQUIRE(fs::exists(summary_path));
  REQUIRE(fs::file_size(summary_path) > 0);
  const nlohmann::json s = readJson(summary_path);
  for (const fs::path& f : {out / "experiments.h5", out / "report" / "index.html"}) {
    INFO(f);
    REQUIRE(fs::exists(f));
    CHECK(fs::file_size(f) > 10000);
  }
  {
    std::ifstream in(out / "report" / "index.html");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string html = text.str();
    CHECK(html.find("data:image/png;base64,iVBORw0KGgo") != std::string::npos);  // PNG magic
    CHECK(html.find("src=\"http") == std::string::npos);  // self-contained: nothing loaded
    // The only links are the figures' own files (SVG, CSV, HDF5), relative and present.
    const std::regex href("href=\"([^\"]*)\"");
    int links = 0;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), href); it != std::sregex_iterator();
         ++it, ++links) {
      const std::string target = (*it)[1];
      INFO(target);
      CHECK(target.find(':') == std::string::npos);
      CHECK(target.front() != '/');
      CHECK(fs::exists(out / "report" / target));
    }
    CHECK(links >= 3 * 5 * 2);  // ≥ 5 plots per experiment, SVG and CSV each
    CHECK(html.find("Experiment III") != std::string::npos);
  }

  REQUIRE(s["experiments"].size() == 3);
  const std::vector<std::vector<std::string>> groups{
      {"BC", "M1", "M3", "M5"}, {"BC", "CILM"}, {"BC", "CILM"}};
  const std::vector<std::string> ids{"I", "II", "III"};
  for (std::size_t e = 0; e < 3; ++e) {
    const auto& ex = s["experiments"][e];
    CHECK(ex["id"] == ids[e]);
    REQUIRE(ex["groups"].size() == groups[e].size());
    const auto& bc = ex["groups"][0];
    for (std::size_t g = 0; g < groups[e].size(); ++g) {
      const auto& gr = ex["groups"][g];
      INFO("Experiment " << ids[e] << " group " << groups[e][g]);
      CHECK(gr["name"] == groups[e][g]);
      for (const std::string& m : smoothsim::experiments::checkedMetrics()) {
        REQUIRE(gr[m].is_number());
        CHECK(gr[m].get<double>() > 0.0);
      }
      // Physics sanity: smoothing lowers the band-passed rms in every group, even at --quick.
      CHECK(gr["final_rms_nm"].get<double>() < gr["initial_rms_nm"].get<double>());
      CHECK(gr["ik_failures"].get<int>() == 0);
      // Compensation: the identified model brings the normal path error below BC's.
      if (g > 0) {
        CHECK(gr["path_en_rms_mm"].get<double>() < bc["path_en_rms_mm"].get<double>());
        CHECK(gr["path_position_rms_mm"].get<double>() < bc["path_position_rms_mm"].get<double>());
        CHECK(gr["reduction_vs_bc"]["final_rms"].is_number());
      }
    }
    // The paper's values are carried where it gives them.
    CHECK(bc["paper"]["final_pv_nm"].is_number());
    CHECK(bc["reduction_vs_bc"]["final_pv"].get<double>() == 0.0);
  }
  CHECK(s["experiments"][0]["groups"][3]["reduction_vs_bc"]["paper_final_pv"].get<double>() ==
        Approx((275.778 - 232.472) / 275.778));

  // Regression: the committed quick baseline (`smoothsim experiment run all --quick`, regenerate
  // it when the configs or the model change on purpose). The run is bit-reproducible for its
  // seeds on one machine; 0.5 % leaves room for another CPU's FFTW codelets and the stochastic
  // identifiers' decisions there, and still catches any change of the model.
  if (!fs::exists(kBaseline)) {
    WARN("no " << kBaseline << " yet: baseline check skipped");
    fs::remove_all(out);
    return;
  }
  const auto deviations = smoothsim::experiments::compareSummaries(readJson(kBaseline), s, 5e-3, 1e-9);
  for (const auto& d : deviations) WARN(d.where << ": " << d.baseline << " -> " << d.run);
  CHECK(deviations.empty());
  CHECK_NOTHROW(runCli({"check", "--baseline", kBaseline, "--run", summary_path.string(),
                           "--rtol", "5e-3"}));

  // --quick keeps the physics regime (same passes and calibration poses, coarser grid and step
  // only): every areal reduction vs BC has the sign it has at default fidelity. (The one
  // profile's cross-section reductions of Exp III are not robust to the grid: +14.0 / +1.8 %
  // default, -4.5 / -3.1 % quick, measured 2026-12-17.)
  const nlohmann::json full = readJson(kDefaultBaseline);
  REQUIRE(full["fidelity"] == "default");
  for (std::size_t e = 0; e < 3; ++e) {
    const auto& quick_groups = s["experiments"][e]["groups"];
    const auto& full_groups = full["experiments"][e]["groups"];
    REQUIRE(quick_groups.size() == full_groups.size());
    for (std::size_t g = 1; g < quick_groups.size(); ++g) {
      for (const char* key : {"final_pv", "final_rms"}) {
        const double q = quick_groups[g]["reduction_vs_bc"][key].get<double>();
        const double d = full_groups[g]["reduction_vs_bc"][key].get<double>();
        INFO("Experiment " << ids[e] << " " << groups[e][g] << " " << key << ": --quick " << q
                           << ", default " << d);
        CHECK((q > 0) == (d > 0));
      }
    }
  }
  fs::remove_all(out);
}

TEST_CASE("experiment run --realisations 1 is the plain run bit for bit") {
  const fs::path out = fs::temp_directory_path() / "smoothsim_realisations_1_test";
  fs::remove_all(out);
  const std::vector<std::string> args{"experiment", "run", "III", "--quick", "--quiet",
                                      "--configs", kConfigs, "--out"};
  std::vector<std::string> plain = args, one = args;
  plain.push_back((out / "plain").string());
  one.insert(one.end(), {(out / "one").string(), "--realisations", "1"});
  runCli(plain);
  runCli(one);
  nlohmann::json p = readJson(out / "plain" / "summary.json");
  nlohmann::json r = readJson(out / "one" / "summary.json");
  REQUIRE(r["experiments"][0].contains("realisations"));
  const nlohmann::json block = r["experiments"][0]["realisations"];
  r["experiments"][0].erase("realisations");
  CHECK(untimed(r) == untimed(p));  // every number of the plain run, exactly
  CHECK(block["n"] == 1);
  const auto& cilm = block["groups"][1];
  const double plain_rms = p["experiments"][0]["groups"][1]["final_rms_nm"].get<double>();
  CHECK(cilm["final_rms_nm_mean"].get<double>() == plain_rms);
  CHECK(cilm["final_rms_nm_std"].get<double>() == 0.0);
  CHECK(cilm["final_rms_nm_ci95_low"].get<double>() == plain_rms);
  CHECK(cilm["final_rms_reduction_vs_bc_mean"].get<double>() ==
        p["experiments"][0]["groups"][1]["reduction_vs_bc"]["final_rms"].get<double>());
  fs::remove_all(out);
}

TEST_CASE("experiment run --realisations 1 --height-reference both is the plain `both` run") {
  const fs::path out = fs::temp_directory_path() / "smoothsim_realisations_both_test";
  fs::remove_all(out);
  const std::vector<std::string> args{"experiment", "run", "III", "--quick", "--quiet",
                                      "--height-reference", "both", "--configs", kConfigs, "--out"};
  std::vector<std::string> plain = args, one = args;
  plain.push_back((out / "plain").string());
  one.insert(one.end(), {(out / "one").string(), "--realisations", "1"});
  runCli(plain);
  runCli(one);
  nlohmann::json p = readJson(out / "plain" / "summary.json");
  nlohmann::json r = readJson(out / "one" / "summary.json");
  REQUIRE(r["experiments"].size() == 2);
  for (std::size_t e = 0; e < 2; ++e) {
    REQUIRE(r["experiments"][e].contains("realisations"));
    r["experiments"][e].erase("realisations");
  }
  CHECK(r["experiments"][1]["height_reference"] == "touch_off");
  CHECK(untimed(r) == untimed(p));  // each reference's numbers of the plain run, exactly
  fs::remove_all(out);
}

TEST_CASE("the real-inputs example (IRB120 from FARO data, MetroPro start surface) runs") {
  const fs::path out = fs::temp_directory_path() / "smoothsim_irb120_example_test";
  fs::remove_all(out);
  runCli({"experiment", "run", "--config", kConfigs + "/irb120_measured.toml", "--quiet",
          "--height-reference", "both", "--out", out.string()});
  const nlohmann::json j = readJson(out / "summary.json");
  REQUIRE(j["experiments"].size() == 2);
  for (const auto& e : j["experiments"]) {
    INFO(e["height_reference"]);
    CHECK(e["true_model"]["robot"] == "irb120");
    CHECK(e["true_model"]["terms"] == "geometric+compliance+gain");
    const auto& s = e["start_surface"];
    CHECK(s["format"] == "MetroPro .dat");
    CHECK(s["resample_method"] == "area");  // 0.25 mm over 0.118 mm map pixels
    // The map's dropouts inside the Φ38.4 clear aperture are filled, and few.
    CHECK(s["filled_in_clear_aperture_px"].get<double>() <=
          0.05 * s["clear_aperture_px"].get<double>());
    REQUIRE(e["groups"].size() == 3);
    // Every group starts from the same measured part.
    CHECK(e["groups"][1]["initial_rms_nm"] == e["groups"][0]["initial_rms_nm"]);
    CHECK(e["groups"][2]["initial_rms_nm"] == e["groups"][0]["initial_rms_nm"]);
    // Compensated with the true model itself: no path error.
    CHECK(e["groups"][2]["model_terms"] == "geometric+compliance+gain");
    CHECK(e["groups"][2]["path_en_rms_mm"].get<double>() < 1e-9);
    CHECK(e["groups"][2]["path_position_rms_mm"].get<double>() < 1e-9);
    // Without compensation the real IRB120 misses by a fraction of a mm to mm.
    CHECK(e["groups"][0]["path_position_rms_mm"].get<double>() > 0.1);
  }
  fs::remove_all(out);
}

TEST_CASE("check fails and lists a moved metric; a missing group is reported") {
  nlohmann::json base = {{"experiments",
                          {{{"id", "I"},
                            {"groups",
                             {{{"name", "BC"}, {"final_pv_nm", 100.0}, {"final_rms_nm", 10.0}},
                              {{"name", "M5"}, {"final_pv_nm", 90.0}}}}}}}};
  nlohmann::json run = base;
  run["experiments"][0]["groups"][0]["final_rms_nm"] = 10.5;  // +5 %
  run["experiments"][0]["groups"].erase(1);
  const auto d = smoothsim::experiments::compareSummaries(base, run, 0.02, 0.0);
  REQUIRE(d.size() == 2);
  CHECK(d[0].where == "Experiment I / BC / final_rms_nm");
  CHECK(d[0].run == 10.5);
  CHECK(d[1].reason == "missing in the run");
  CHECK(smoothsim::experiments::compareSummaries(base, run, 0.06, 0.0).size() == 1);

  const fs::path dir = fs::temp_directory_path() / "smoothsim_check_test";
  fs::create_directories(dir);
  std::ofstream(dir / "base.json") << base.dump();
  std::ofstream(dir / "run.json") << run.dump();
  CHECK_THROWS_AS(runCli({"check", "--baseline", (dir / "base.json").string(), "--run",
                             (dir / "run.json").string()}),
                  std::runtime_error);
  CHECK_THROWS_AS(smoothsim::experiments::compareSummaries(nlohmann::json::object(), run, 0.1, 0.0),
                  std::invalid_argument);
  fs::remove_all(dir);
}

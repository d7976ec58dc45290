// Unit tests of the sweep file (experiments/lib/sweep.hpp) and its result store
// (experiments/sweep_store.hpp): grid expansion, [[case]] lists, overrides applied at the TOML
// level, the one-line errors, case-id and inputs-hash determinism, the CSV table.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>

#include <unistd.h>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "experiments/lib/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using smoothsim::experiments::loadSweep;
using smoothsim::experiments::SweepSpec;

const fs::path kConfigs = fs::path(SMOOTHSIM_TEST_DATA_DIR) / "../../experiments/configs";

/// A scratch folder with a copy of exp3.toml, removed at the end.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("smoothsim_sweep_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(kConfigs / "exp3.toml", dir / "exp3.toml");
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

std::string errorOf(const std::string& path, bool quick = false) {
  try {
    loadSweep(path, quick);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kGrid = R"([sweep]
base = "exp3.toml"
[grid]
"process.pitch_mm" = [4.5, 5, 6]
"tool.pad_diameter_mm" = [24, 30]
)";

}  // namespace

TEST_CASE("A grid expands to the cartesian product, the first key slowest", "[sweep]") {
  Scratch s;
  const SweepSpec spec = loadSweep(s.write("grid.toml", kGrid), false);
  REQUIRE(spec.cases.size() == 6);
  REQUIRE(spec.keys == std::vector<std::string>{"process.pitch_mm", "tool.pad_diameter_mm"});
  CHECK(spec.group_names == std::vector<std::string>{"BC", "CILM"});
  const double pitch[] = {4.5, 4.5, 5, 5, 6, 6};
  const double pad[] = {24, 30, 24, 30, 24, 30};
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(spec.cases[i].index == i);
    CHECK(spec.cases[i].values[0].get<double>() == pitch[i]);
    CHECK(spec.cases[i].values[1].get<double>() == pad[i]);
  }
  // The overrides reach the experiment config (through its own parser, in SI).
  const auto c = smoothsim::experiments::sweepCaseConfig(spec, spec.cases[3]);
  CHECK(c.removal.path.pitch_m == Approx(5e-3));
  CHECK(c.removal.options.tool.pad_diameter_m == Approx(30e-3));
}

TEST_CASE("A key may be swept under either spelling: path.pitch_mm over a base with [process] pitch_mm",
          "[sweep]") {
  Scratch s;
  const SweepSpec spec = loadSweep(
      s.write("path.toml", "[sweep]\nbase = \"exp3.toml\"\n[grid]\n\"path.pitch_mm\" = [5]\n"
                           "\"path.pattern\" = [\"spiral\"]\n"),
      false);
  REQUIRE(spec.cases.size() == 1);
  const auto c = smoothsim::experiments::sweepCaseConfig(spec, spec.cases[0]);
  CHECK(c.removal.path.pitch_m == 5e-3);
  CHECK(c.removal.path.pattern == smoothsim::toolpath::PathPattern::kSpiral);
  // The base's value under its old spelling ([process] pitch_mm = 6) fills the column of a case
  // that does not set the key.
  const SweepSpec list = loadSweep(
      s.write("list.toml", "[sweep]\nbase = \"exp3.toml\"\n[[case]]\n\"path.pitch_mm\" = 5\n"
                           "[[case]]\n\"tool.spindle_rpm\" = 150\n"),
      false);
  REQUIRE(list.cases.size() == 2);
  CHECK(list.cases[1].values[0] == 6);
}

TEST_CASE("Case ids and inputs hashes are deterministic and follow the inputs", "[sweep]") {
  Scratch s;
  const std::string path = s.write("grid.toml", kGrid);
  const SweepSpec a = loadSweep(path, false), b = loadSweep(path, false);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    CHECK(a.cases[i].id == b.cases[i].id);
    CHECK(a.cases[i].inputs_hash == b.cases[i].inputs_hash);
    CHECK(a.cases[i].id.rfind(fmt::format("c{:04d}-", i), 0) == 0);
    ids.insert(a.cases[i].id);
  }
  CHECK(ids.size() == a.cases.size());
  // --quick changes every inputs hash but no id (the same values).
  const SweepSpec q = loadSweep(path, true);
  CHECK(q.cases[0].id == a.cases[0].id);
  CHECK(q.cases[0].inputs_hash != a.cases[0].inputs_hash);
  // An edit of the base config changes the inputs hash, not the id.
  std::string text;
  {
    std::ifstream in(kConfigs / "exp3.toml");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
  }
  s.write("exp3.toml", text + "\n[quick]\nstep_mm = 0.9\n");
  const std::string text_error = errorOf(path);  // [quick] given twice: not TOML any more
  CHECK_THAT(text_error, Catch::Contains("exp3.toml") && Catch::Contains("line"));
  std::string edited = text;
  edited.replace(edited.find("step_mm = 1.0"), 13, "step_mm = 0.9");
  s.write("exp3.toml", edited);
  const SweepSpec e = loadSweep(path, false);
  CHECK(e.cases[0].id == a.cases[0].id);
  CHECK(e.cases[0].inputs_hash != a.cases[0].inputs_hash);
  // Another value, another id.
  std::string other = kGrid;
  other.replace(other.find("4.5"), 3, "4.4");
  const SweepSpec o = loadSweep(s.write("other.toml", other), false);
  CHECK(o.cases[0].id != a.cases[0].id);
  CHECK(o.cases[2].id == a.cases[2].id);
}

TEST_CASE("A [[case]] list: any keys per case, group keys, base values in the other columns",
          "[sweep]") {
  Scratch s;
  const SweepSpec spec = loadSweep(s.write("list.toml", R"([sweep]
base = "exp3.toml"
groups = ["CILM", "BC"]
[[case]]
"group.CILM.method" = "LM"
[[case]]
tool.pad_diameter_mm = 24
"calibration.seed" = 7
)"),
                                   false);
  REQUIRE(spec.cases.size() == 2);
  CHECK(spec.group_names == std::vector<std::string>{"BC", "CILM"});  // config order
  REQUIRE(spec.keys == std::vector<std::string>{"group.CILM.method", "tool.pad_diameter_mm",
                                                "calibration.seed"});
  CHECK(spec.cases[0].values[0] == "LM");
  CHECK(spec.cases[0].values[1].get<double>() == 30);  // exp3.toml's value
  CHECK(spec.cases[1].values[0] == "CILM");
  CHECK(spec.cases[1].values[2].get<long>() == 7);
  const auto c0 = smoothsim::experiments::sweepCaseConfig(spec, spec.cases[0]);
  CHECK(c0.groups[1].method == "LM");
  CHECK(c0.groups[0].method == "none");
  const auto c1 = smoothsim::experiments::sweepCaseConfig(spec, spec.cases[1]);
  CHECK(c1.scenario_seed == 7);
  CHECK(c1.groups[1].method == "CILM");
}

TEST_CASE("Bad sweep files fail with one line naming the file, the key and its line", "[sweep]") {
  Scratch s;
  auto sweep = [&](const std::string& body) {
    return s.write("bad.toml", "[sweep]\nbase = \"exp3.toml\"\n" + body);
  };
  auto check = [&](const std::string& body, const std::string& expected, bool quick = false) {
    const std::string e = errorOf(sweep(body), quick);
    INFO(e);
    CHECK(e.find('\n') == std::string::npos);
    CHECK_THAT(e, Catch::Contains("bad.toml") && Catch::Contains(expected));
  };
  check("[grid]\n\"tool.pad_diamter_mm\" = [20]\n",
        "key 'tool.pad_diamter_mm' = 20 (line 4): unknown key");
  check("[grid]\n\"tool.pad_diameter_mm\" = [20, \"x\"]\n", "(line 4): expected a number");
  check("[grid]\n\"tool.pad_diameter_mm\" = [2000]\n", "outside");
  check("[grid]\n\"tool.pad_diameter_mm\" = 20\n",
        "key 'grid.tool.pad_diameter_mm' (line 4): expected a non-empty list");
  check("[grid]\n\"group.XX.method\" = [\"LM\"]\n", "no [[group]] named 'XX' (groups: BC, CILM)");
  check("[grid]\n\"group.CILM.method\" = [\"XYZ\"]\n",
        "'XYZ' is not one of none, ILM, IPSO, GA-MSAA, EKF-QIBAS, CILM, LM, true-geometry");
  check("[grid]\n\"nosection.key\" = [1]\n", "key 'nosection.key' = 1 (line 4): unknown key");
  check("[grid]\n\"errors.normal_mm\" = [0.1]\n", "unknown key");  // simulate only
  check("[grid]\n\"path.pattern\" = [\"zigzag\"]\n",
        "(line 4): 'zigzag' is not one of raster, spiral, pseudo_random");
  check("[grid]\n\"path.step_mm\" = [0.5]\n", "has no effect with --quick (its [quick] section "
        "replaces it; sweep quick.step_mm)", true);
  // A constraint between keys (pitch ≤ pad diameter): the case and its values are named.
  check("[grid]\n\"path.pitch_mm\" = [40]\n",
        "case c0000-");
  check("[grid]\n\"quick.step_mm\" = [0.9, 1.1]\n", "has no effect without --quick");
  check("[grid]\n\"tool.pad_diameter_mm\" = [20]\n[[case]]\n\"tool.pad_diameter_mm\" = 20\n",
        "either [grid] or [[case]]");
  check("", "nothing to sweep");
  check("[grid]\n\"tool.pad_diameter_mm\" = [20]\ntool.pad_diameter_mm = [30]\n",
        "[grid]: key 'tool.pad_diameter_mm' (line 5) is given twice");
  check("groups = [\"M9\"]\n[grid]\n\"tool.pad_diameter_mm\" = [20]\n",
        "'M9' is not a [[group]]");
  CHECK_THAT(errorOf(s.write("bad.toml", "[sweep]\nbase = \"exp3.toml\"\nbogus = 1\n")),
             Catch::Contains("key 'sweep.bogus' (line 3): unknown key"));
  CHECK_THAT(errorOf(s.write("bad.toml", "[sweep]\nbase = \"missing.toml\"\n")),
             Catch::Contains("missing.toml: cannot open"));
  CHECK_THAT(errorOf(s.write("bad.toml", "[sweeep]\n")), Catch::Contains("'sweeep' (line 1)"));
}

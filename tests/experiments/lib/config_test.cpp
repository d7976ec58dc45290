// Experiment configs (experiments/lib/pipeline.hpp loadExperimentConfig): the committed ones
// load; a TOML error and an unknown key fail naming the key and its line.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <algorithm>
#include <cmath>
#include <map>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "experiments/lib/config_keys.hpp"
#include "experiments/lib/pipeline.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(SMOOTHSIM_TEST_DATA_DIR) + "/../../experiments/configs";

}  // namespace

TEST_CASE("experiment configs load; bad keys name the key and line") {
  for (const char* f : {"exp1.toml", "exp2.toml", "exp3.toml"}) {
    const auto c = smoothsim::experiments::loadExperimentConfig(kConfigs + "/" + f);
    CHECK(c.groups.front().method == "none");
    CHECK(c.removal.surface.part_diameter_m == Approx(c.asphere.aperture_diameter_m));
  }
  const fs::path dir = fs::temp_directory_path() / "smoothsim_config_test";
  fs::create_directories(dir);
  std::ifstream in(kConfigs + "/exp1.toml");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::ofstream(dir / "bad.toml") << text << "\n[metrology]\n";  // duplicate table: TOML error
  CHECK_THROWS_AS(smoothsim::experiments::loadExperimentConfig((dir / "bad.toml").string()),
                  std::runtime_error);
  std::string typo = text;
  typo.replace(typo.find("aperture_fraction = 0.8"), 23, "aperture_fractio = 0.8");
  std::ofstream(dir / "typo.toml") << typo;
  try {
    smoothsim::experiments::loadExperimentConfig((dir / "typo.toml").string());
    FAIL("unknown key accepted");
  } catch (const std::invalid_argument& e) {
    CHECK_THAT(e.what(), Catch::Contains("metrology.aperture_fractio") && Catch::Contains("line"));
  }
  fs::remove_all(dir);
}

namespace {

namespace ex = smoothsim::experiments;

std::string errorOf(const std::string& text) {
  try {
    (void)ex::parseSimulateConfig(ex::parseTomlText(text, "t.toml"), "t.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// A TOML value of a settings_used entry.
std::string tomlValue(const nlohmann::json& v) {
  if (v.is_string()) return fmt::format("\"{}\"", v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  return v.dump();
}

/// The config that settings_used describes, as TOML.
std::string configFromSettings(const nlohmann::json& settings) {
  std::map<std::string, std::string> sections;
  for (const auto& [key, value] : settings.items()) {
    if (key == "group" || value.is_null()) continue;
    const std::size_t dot = key.find('.');
    sections[key.substr(0, dot)] += key.substr(dot + 1) + " = " + tomlValue(value) + "\n";
  }
  std::string text;
  for (const auto& [section, body] : sections) text += "[" + section + "]\n" + body;
  for (const auto& group : settings["group"]) {
    text += "[[group]]\n";
    for (const auto& [key, value] : group.items()) {
      if (!value.is_null()) text += key + " = " + tomlValue(value) + "\n";
    }
  }
  return text;
}

}  // namespace

TEST_CASE("settings_used holds every key: it reads back as the same config") {
  for (const char* f : {"exp1.toml", "exp2.toml", "exp3.toml"}) {
    const ex::ExperimentConfig c = ex::loadExperimentConfig(kConfigs + "/" + f);
    const nlohmann::json settings = ex::effectiveSettings(c);
    for (const ex::ConfigKey& key : ex::configKeys()) {
      if (key.section == "group" || key.section == "errors") continue;
      INFO(key.fullName());
      CHECK(settings.contains(key.fullName()));
    }
    const std::string text = configFromSettings(settings);
    INFO(text);
    const ex::ExperimentConfig back = ex::loadExperimentConfig(ex::parseTomlText(text, f), f);
    CHECK(ex::effectiveSettings(back) == settings);
    CHECK(back.removal.path.pitch_m == c.removal.path.pitch_m);
    CHECK(back.groups.size() == c.groups.size());
  }
}

TEST_CASE("Every key: default inside its range; a value outside names the key and its line") {
  for (const ex::ConfigKey& key : ex::configKeys()) {
    INFO(key.fullName());
    const ex::KeyValue d = ex::keyDefault(key);
    if (const double* v = std::get_if<double>(&d)) CHECK(key.range.contains(*v));
    // (an empty text: set by a preset key, e.g. experiment.asphere by experiment.id)
    if (key.kind == ex::KeyKind::kEnum && !std::get_if<std::monostate>(&d) &&
        !std::get<std::string>(d).empty()) {
      CHECK(std::find(key.choices.begin(), key.choices.end(), std::get<std::string>(d)) !=
            key.choices.end());
    }
    const bool simulate = std::holds_alternative<ex::KeyAccess<ex::SimulateConfig>>(key.access);
    if (!simulate || !(key.kind == ex::KeyKind::kNumber || key.kind == ex::KeyKind::kInteger) ||
        std::isinf(key.range.upper)) {
      continue;
    }
    const double beyond = key.range.upper + std::abs(key.range.upper) + 1.0;
    const std::string value = key.kind == ex::KeyKind::kInteger
                                  ? fmt::format("{}", static_cast<long long>(beyond))
                                  : fmt::format("{}", beyond);
    const std::string e = errorOf("[" + key.section + "]\n" + key.name + " = " + value + "\n");
    CHECK_THAT(e, Catch::Contains("t.toml: key '" + key.fullName() + "' (line 2): ") &&
                      Catch::Contains(" outside " + key.range.text()));
  }
}

TEST_CASE("Simulate config: issue 16 keys, old [process] spellings, constraints between keys") {
  const ex::SimulateConfig c = ex::parseSimulateConfig(
      ex::parseTomlText("[path]\npattern = \"pseudo_random\"\nseed = 7\n[process]\npitch_mm = 6\n"
                        "[tool]\npad_model = \"bonded_layer\"\npad_poisson_ratio = 0.49\n",
                        "t.toml"),
      "t.toml");
  CHECK(c.path.pattern == smoothsim::toolpath::PathPattern::kPseudoRandom);
  CHECK(c.path.seed == 7);
  CHECK(c.path.pitch_m == 6e-3);
  CHECK(c.options.tool.pad_model == smoothsim::removal::PadModel::kBondedLayer);
  CHECK(c.options.tool.pad_poisson_ratio == 0.49);
  CHECK(c.key_lines.at("path.pitch_mm") == 5);
  CHECK_THAT(errorOf("[process]\npitch_mm = 6\n[path]\npitch_mm = 5\n"),
             Catch::Contains("t.toml: key 'process.pitch_mm' (line 2): given twice, also as "
                             "'path.pitch_mm' (line 4): give one"));
  CHECK_THAT(errorOf("[tool]\npad_model = \"hertz\"\n"),
             Catch::Contains("key 'tool.pad_model' (line 2): 'hertz' is not one of winkler, "
                             "bonded_layer"));
  CHECK_THAT(errorOf("[tool]\npad_poisson_ratio = 0.5001\n"),
             Catch::Contains("key 'tool.pad_poisson_ratio' (line 2): 0.5001 outside [0, 0.5]"));
  CHECK_THAT(errorOf("[path]\nrotate_passes = 1\n"),
             Catch::Contains("key 'path.rotate_passes' (line 2): expected true or false"));
  CHECK_THAT(errorOf("[bogus]\nx = 1\n"), Catch::Contains("'bogus' (line 1) is not a known section"));
  // pitch ≤ pad diameter: a constraint of the core, reported with the keys involved.
  CHECK_THAT(errorOf("[tool]\npad_diameter_mm = 20\n[path]\npitch_mm = 30\n"),
             Catch::Contains("t.toml: pitch_m: 0.03 outside (0, pad diameter 0.02] (SI units; a "
                             "constraint between fields of [path], [tool], from the keys "
                             "'path.pitch_mm' (line 4), 'tool.pad_diameter_mm' (line 2), the "
                             "defaults)"));
}

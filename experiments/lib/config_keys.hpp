#pragma once
// The one registry of config keys (issue 14 item 3): every key of the experiment config
// (experiments/configs/exp*.toml) and of the simulate config (simulate_example.toml) once, with
// its section, name, kind, unit scale, range, default and the field it sets. Parsing (both
// configs), sweep overrides, `experiment fit`, --quick and summary.json's settings_used all go
// through it.
//
// A key's default is the in-class default of the struct its field lives in (read through the
// key's accessor from a default-constructed struct; never written here). Ranges are the
// per-field ranges of the core's IsValid in the key's unit, checked here for every key given, so
// the core's IsValid only sees constraints between fields (pitch ≤ pad diameter, spacing ≤ part
// diameter / 8, the nominal pressure, ...); those are reported as such, naming the section's keys.
//
// Adding a key: one entry in buildConfigKeys() (config_key_table.cpp) beside the keys of its section, e.g.
//   number<Sim>("process", "height_offset_mm", 1e-3, closed(-50, 50),
//               SMOOTHSIM_KEY_FIELD(path.height_offset_m)),
// plus the field (with its default and comment) in its struct and a row in experiments/README.md.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "experiments/lib/pipeline.hpp"
#include "experiments/lib/simulate_config.hpp"

namespace smoothsim::experiments {

enum class KeyKind { kNumber, kInteger, kBool, kString, kEnum };

/// A key's value in its config unit: null (an optional key that is not set), a number, an
/// integer (signed as read, unsigned for seeds), a bool or a text (string and enum keys).
using KeyValue = std::variant<std::monostate, double, std::int64_t, std::uint64_t, bool, std::string>;

/// An interval in the key's unit; every bound may be open. The default holds every finite number.
struct KeyRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false, upper_open = false;
  [[nodiscard]] bool contains(double v) const;
  [[nodiscard]] std::string text() const;  ///< "[1, 1000]", "(0, 200]", "[0, inf)"
};

/// The box `experiment fit` searches a key in (key's unit), on a log scale for positive rates.
struct FitBox {
  double lower = 0.0, upper = 0.0;
  bool log_scale = false;
};

/// How a key reads and writes its field in config units (the scale is applied here).
template <class Root>
struct KeyAccess {
  std::function<KeyValue(const Root&)> get;
  std::function<void(Root&, const KeyValue&)> set;
};

struct ConfigKey {
  std::string section;  ///< "tool", "group" (one [[group]] entry)
  std::string name;     ///< "pad_diameter_mm": the unit is in the name
  KeyKind kind = KeyKind::kNumber;
  /// Field value per config value: SI per config unit for SI fields (1e-3 for _mm into _m),
  /// 1 for unitless keys and fields kept in the key's unit.
  double scale = 1.0;
  KeyRange range;                    ///< number and integer keys, in the key's unit
  std::vector<std::string> choices;  ///< enum keys: the allowed names
  std::string field;                 ///< the field it sets, in its struct: "options.tool.pad_diameter_m"
  bool required = false;             ///< no default: the file must give it
  bool optional = false;             ///< may stay unset (null), e.g. a paper value not given, or
                                     ///< its default is a preset's (keyDefault: null)
  /// Other spellings accepted for the same key ("process.pitch_mm" for path.pitch_mm).
  std::vector<std::string> aliases;
  /// Under --quick the key takes this [quick] key's value ("quick.step_mm"); a sweep of the key
  /// then has no effect with --quick.
  std::string quick_key;
  std::optional<FitBox> fit;  ///< `experiment fit` may fit it in this box
  /// A string key naming a file: a relative path is taken relative to the directory of the file
  /// the key is written in (a sweep's override: the sweep file; else the config), so a config
  /// runs the same from any working directory.
  bool file_path = false;
  /// The struct the field lives in: SimulateConfig (the removal sections, also an experiment
  /// config's `removal`), ExperimentConfig, or one GroupConfig.
  std::variant<KeyAccess<SimulateConfig>, KeyAccess<ExperimentConfig>, KeyAccess<GroupConfig>> access;

  [[nodiscard]] std::string fullName() const { return section + "." + name; }
  /// fullName() and the aliases: every spelling a file may use.
  [[nodiscard]] std::vector<std::string> spellings() const;
  /// "one of a, b", "a number in (0, 200]", ...: what the key expects.
  [[nodiscard]] std::string expectation() const;
};

/// Every key, in the order a parse applies them (a preset key first in its section: it resets
/// the section's defaults the other keys then change).
const std::vector<ConfigKey>& configKeys();
/// The entries themselves (config_key_table.cpp); configKeys() builds them once.
std::vector<ConfigKey> buildConfigKeys();

/// The key spelled `dotted` ("tool.spindle_rpm", an alias such as "process.pitch_mm", or
/// "group.surface_seed"), or nullptr.
const ConfigKey* findConfigKey(const std::string& dotted);

/// The node's value checked against the key's kind, range and choices; std::invalid_argument
/// "<where>: <why>" otherwise ("expected a number", "must be a finite number", "-3 outside
/// [1, 1000]", "'x' is not one of a, b").
KeyValue checkedKeyValue(const ConfigKey& key, const toml::node& node, const std::string& where);

/// The key's value in a config, in the key's unit. Simulate keys of an experiment config read
/// its `removal`; group keys need the GroupConfig.
KeyValue keyValue(const ConfigKey& key, const SimulateConfig& config);
KeyValue keyValue(const ConfigKey& key, const ExperimentConfig& config);
KeyValue keyValue(const ConfigKey& key, const GroupConfig& group);
/// Sets the key's field from a value in the key's unit (simulate keys: config.removal).
void setKeyValue(const ConfigKey& key, ExperimentConfig& config, const KeyValue& value);
/// The in-class default of the key's field (null for a required or optional key).
KeyValue keyDefault(const ConfigKey& key);

nlohmann::json keyValueJson(const KeyValue& value);

/// The one parse of both configs: every key of `root` through the registry into `config`.
/// Throws std::invalid_argument naming `file`, the key and its line for an unknown section or
/// key, a wrong type, a value out of range or not among the choices, a key given twice (under two
/// spellings) or a required key missing. Records each key's line in key_lines (simulate file:
/// config.key_lines; experiment file: config.removal.key_lines; group keys as "group[i].name").
/// A simulate file has [surface], [tool], [process], [path], [errors], [engine]; an experiment
/// file those but [errors], plus [experiment], [robot], [calibration], [metrology], [quick],
/// [[group]] and the [fit] record (read by the caller, not keys). Constraints between keys are
/// the caller's.
void parseConfigKeys(const toml::table& root, const std::string& file, SimulateConfig& config);
void parseConfigKeys(const toml::table& root, const std::string& file, ExperimentConfig& config);

/// The keys with a [quick] replacement take its value (effectiveConfig under --quick).
void applyQuickKeys(ExperimentConfig& config);

/// Every key's effective value under its name ("tool.spindle_rpm": 200), in config units; the
/// group keys as one object per group under "group". summary.json's settings_used.
nlohmann::json effectiveSettings(const ExperimentConfig& config);

/// std::invalid_argument for a constraint between fields that the core's IsValid reports
/// (`error`, SI units), naming the keys of `sections` the file gave (with their lines) or saying
/// that all of them are defaults.
[[noreturn]] void throwCrossKeyError(const std::string& file,
                                     const std::vector<std::string>& sections,
                                     const std::map<std::string, int>& key_lines,
                                     const std::string& error);

}  // namespace smoothsim::experiments

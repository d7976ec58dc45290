#include "experiments/lib/config_keys.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>


namespace smoothsim::experiments {
namespace {

std::string listed(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// The sections of each file, in the order messages list them.
const std::vector<std::string> kSimulateSections{"surface", "tool", "process", "path", "errors", "engine"};
const std::vector<std::string> kExperimentSections{
    "experiment", "robot", "calibration", "part", "metrology", "quick", "group", "fit",
    "surface",    "tool",  "process",     "path", "engine"};

std::string where(const std::string& file, const std::string& key, const toml::node& node) {
  return fmt::format("{}: key '{}' (line {})", file, key, node.source().begin.line);
}

/// The node of `key` in `table` (its section's table) under any of its spellings, with the
/// spelling; two spellings at once are an error.
std::pair<const toml::node*, std::string> nodeOf(const ConfigKey& key, const toml::table& root,
                                                 const std::string& file) {
  std::pair<const toml::node*, std::string> found{nullptr, ""};
  for (const std::string& s : key.spellings()) {
    const std::size_t dot = s.find('.');
    const toml::table* section = root.get_as<toml::table>(s.substr(0, dot));
    const toml::node* node = section ? section->get(s.substr(dot + 1)) : nullptr;
    if (!node) continue;
    if (found.first) {
      throw std::invalid_argument(fmt::format("{}: given twice, also as '{}' (line {}): give one",
                                              where(file, s, *node), found.second,
                                              found.first->source().begin.line));
    }
    found = {node, s};
  }
  return found;
}

/// Sections and keys of `root` that the registry does not know (for this file).
void rejectUnknown(const toml::table& root, const std::string& file,
                   const std::vector<std::string>& sections) {
  for (auto&& [name, node] : root) {
    const std::string section(name.str());
    if (std::find(sections.begin(), sections.end(), section) == sections.end()) {
      throw std::invalid_argument(fmt::format("{}: '{}' (line {}) is not a known section ({})",
                                              file, section, node.source().begin.line,
                                              listed(sections)));
    }
    if (section == "fit") continue;  // the record `experiment fit` writes, not keys
    auto check = [&](const toml::table& table, const std::string& label) {
      for (auto&& [k, value] : table) {
        const std::string key = section + "." + std::string(k.str());
        if (!findConfigKey(key)) {
          throw std::invalid_argument(
              where(file, label + "." + std::string(k.str()), value) + ": unknown key");
        }
      }
    };
    if (section == "group") {
      const toml::array* groups = node.as_array();
      if (!groups || !groups->is_array_of_tables()) {
        throw std::invalid_argument(fmt::format(
            "{}: 'group' (line {}) must be a list of [[group]] tables", file, node.source().begin.line));
      }
      for (std::size_t i = 0; i < groups->size(); ++i) {
        check(*groups->get(i)->as_table(), fmt::format("group[{}]", i));
      }
    } else if (const toml::table* table = node.as_table()) {
      check(*table, section);
    } else {
      throw std::invalid_argument(fmt::format("{}: '{}' (line {}) is not a section [{}]", file,
                                              section, node.source().begin.line, section));
    }
  }
}

/// Applies every key of scope Root in `sections` from `root` to `target`.
template <class Root>
void applyKeys(const toml::table& root, const std::string& file,
               const std::vector<std::string>& sections, Root& target,
               std::map<std::string, int>& lines) {
  for (const ConfigKey& key : configKeys()) {
    const auto* access = std::get_if<KeyAccess<Root>>(&key.access);
    if (!access || std::find(sections.begin(), sections.end(), key.section) == sections.end()) {
      continue;
    }
    const auto [node, spelling] = nodeOf(key, root, file);
    if (!node) {
      if (key.required) {
        throw std::invalid_argument(fmt::format("{}: key '{}': missing; expected {}", file,
                                                key.fullName(), key.expectation()));
      }
      continue;
    }
    access->set(target, checkedKeyValue(key, *node, where(file, spelling, *node)));
    lines[key.fullName()] = static_cast<int>(node->source().begin.line);
  }
}

void applyGroups(const toml::table& root, const std::string& file, ExperimentConfig& c,
                 std::map<std::string, int>& lines) {
  const toml::array* groups = root.get_as<toml::array>("group");
  if (!groups) return;
  for (std::size_t i = 0; i < groups->size(); ++i) {
    const toml::table& table = *groups->get(i)->as_table();
    const std::string label = fmt::format("group[{}]", i);
    GroupConfig g;
    g.surface_seed = 1 + i;  // each group its own part, unless the config says
    for (const ConfigKey& key : configKeys()) {
      if (key.section != "group") continue;
      const toml::node* node = table.get(key.name);
      if (!node) {
        if (key.required) {
          throw std::invalid_argument(fmt::format("{}: key '{}.{}': missing; expected {}", file,
                                                  label, key.name, key.expectation()));
        }
        continue;
      }
      const std::string at = where(file, label + "." + key.name, *node);
      std::get<KeyAccess<GroupConfig>>(key.access).set(g, checkedKeyValue(key, *node, at));
      lines[label + "." + key.name] = static_cast<int>(node->source().begin.line);
    }
    c.groups.push_back(std::move(g));
  }
}

/// `file` relative to the directory of the file `node` was read from (unchanged if absolute, or
/// if the node has no source file).
std::string resolvedFilePath(const std::string& file, const toml::node& node) {
  const std::filesystem::path p(file);
  const auto& source = node.source().path;
  if (p.is_absolute() || !source) return file;
  return (std::filesystem::path(*source).parent_path() / p).lexically_normal().string();
}

}  // namespace

bool KeyRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lower_open ? v > lower : v >= lower;
  const bool below = upper_open ? v < upper : v <= upper;
  return above && below;
}

std::string KeyRange::text() const {
  return fmt::format("{}{}, {}{}", lower_open || std::isinf(lower) ? "(" : "[", lower, upper,
                     upper_open || std::isinf(upper) ? ")" : "]");
}

std::vector<std::string> ConfigKey::spellings() const {
  std::vector<std::string> out{fullName()};
  out.insert(out.end(), aliases.begin(), aliases.end());
  return out;
}

std::string ConfigKey::expectation() const {
  switch (kind) {
    case KeyKind::kNumber: return "a number in " + range.text();
    case KeyKind::kInteger: return "an integer in " + range.text();
    case KeyKind::kBool: return "true or false";
    case KeyKind::kString: return "a string";
    case KeyKind::kEnum: return "one of " + listed(choices);
  }
  return "";
}

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> kKeys = buildConfigKeys();
  return kKeys;
}

const ConfigKey* findConfigKey(const std::string& dotted) {
  for (const ConfigKey& k : configKeys()) {
    if (k.fullName() == dotted ||
        std::find(k.aliases.begin(), k.aliases.end(), dotted) != k.aliases.end()) {
      return &k;
    }
  }
  return nullptr;
}

KeyValue checkedKeyValue(const ConfigKey& key, const toml::node& node, const std::string& at) {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(at + ": " + why); };
  switch (key.kind) {
    case KeyKind::kNumber: {
      if (!node.is_number()) fail("expected a number");
      const double v = *node.value<double>();
      if (!std::isfinite(v)) fail("must be a finite number");
      if (!key.range.contains(v)) fail(fmt::format("{} outside {}", v, key.range.text()));
      return v;
    }
    case KeyKind::kInteger: {
      if (!node.is_integer()) fail("expected an integer");
      const std::int64_t v = *node.value<std::int64_t>();
      if (!key.range.contains(static_cast<double>(v))) {
        fail(fmt::format("{} outside {}", v, key.range.text()));
      }
      return v;
    }
    case KeyKind::kBool:
      if (!node.is_boolean()) fail("expected true or false");
      return *node.value<bool>();
    case KeyKind::kString:
    case KeyKind::kEnum: {
      if (!node.is_string()) fail("expected " + key.expectation());
      const std::string v = *node.value<std::string>();
      if (key.kind == KeyKind::kEnum &&
          std::find(key.choices.begin(), key.choices.end(), v) == key.choices.end()) {
        fail(fmt::format("'{}' is not one of {}", v, listed(key.choices)));
      }
      if (key.file_path && !v.empty()) return resolvedFilePath(v, node);
      return v;
    }
  }
  return {};
}

KeyValue keyValue(const ConfigKey& key, const SimulateConfig& c) {
  return std::get<KeyAccess<SimulateConfig>>(key.access).get(c);
}

KeyValue keyValue(const ConfigKey& key, const ExperimentConfig& c) {
  if (const auto* sim = std::get_if<KeyAccess<SimulateConfig>>(&key.access)) return sim->get(c.removal);
  return std::get<KeyAccess<ExperimentConfig>>(key.access).get(c);
}

KeyValue keyValue(const ConfigKey& key, const GroupConfig& g) {
  return std::get<KeyAccess<GroupConfig>>(key.access).get(g);
}

void setKeyValue(const ConfigKey& key, ExperimentConfig& c, const KeyValue& value) {
  if (const auto* sim = std::get_if<KeyAccess<SimulateConfig>>(&key.access)) {
    sim->set(c.removal, value);
  } else {
    std::get<KeyAccess<ExperimentConfig>>(key.access).set(c, value);
  }
}

KeyValue keyDefault(const ConfigKey& key) {
  if (key.required || key.optional) return {};
  return std::visit(
      [](const auto& access) -> KeyValue {
        using A = std::remove_cvref_t<decltype(access)>;
        // Static defaults, not temporaries (GCC 12 -O3 misreads a temporary's strings as
        // maybe-uninitialized).
        static const SimulateConfig kSimulate;
        static const ExperimentConfig kExperiment;
        static const GroupConfig kGroup;
        if constexpr (std::is_same_v<A, KeyAccess<SimulateConfig>>) return access.get(kSimulate);
        else if constexpr (std::is_same_v<A, KeyAccess<ExperimentConfig>>) return access.get(kExperiment);
        else return access.get(kGroup);
      },
      key.access);
}

nlohmann::json keyValueJson(const KeyValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::json {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(v)>, std::monostate>) return nullptr;
        else return v;
      },
      value);
}

void parseConfigKeys(const toml::table& root, const std::string& file, SimulateConfig& config) {
  rejectUnknown(root, file, kSimulateSections);
  applyKeys(root, file, kSimulateSections, config, config.key_lines);
}

void parseConfigKeys(const toml::table& root, const std::string& file, ExperimentConfig& config) {
  rejectUnknown(root, file, kExperimentSections);
  std::map<std::string, int>& lines = config.removal.key_lines;
  applyKeys(root, file, kExperimentSections, config, lines);
  applyKeys(root, file, kExperimentSections, config.removal, lines);
  applyGroups(root, file, config, lines);
}

void applyQuickKeys(ExperimentConfig& config) {
  for (const ConfigKey& key : configKeys()) {
    if (key.quick_key.empty()) continue;
    setKeyValue(key, config, keyValue(*findConfigKey(key.quick_key), config));
  }
}

nlohmann::json effectiveSettings(const ExperimentConfig& config) {
  nlohmann::json out = nlohmann::json::object();
  nlohmann::json groups = nlohmann::json::array();
  for (const GroupConfig& g : config.groups) {
    nlohmann::json j = nlohmann::json::object();
    for (const ConfigKey& key : configKeys()) {
      if (key.section == "group") j[key.name] = keyValueJson(keyValue(key, g));
    }
    groups.push_back(j);
  }
  for (const ConfigKey& key : configKeys()) {
    if (key.section == "group" ||
        std::find(kExperimentSections.begin(), kExperimentSections.end(), key.section) ==
            kExperimentSections.end()) {
      continue;
    }
    out[key.fullName()] = keyValueJson(keyValue(key, config));
  }
  out["group"] = groups;
  return out;
}

void throwCrossKeyError(const std::string& file, const std::vector<std::string>& sections,
                        const std::map<std::string, int>& key_lines, const std::string& error) {
  std::string given;
  for (const auto& [key, line] : key_lines) {
    const std::string section = key.substr(0, key.find('.'));
    if (std::find(sections.begin(), sections.end(), section) == sections.end()) continue;
    given += fmt::format("'{}' (line {}), ", key, line);
  }
  std::string scope;
  for (const std::string& s : sections) scope += (scope.empty() ? "[" : ", [") + s + "]";
  throw std::invalid_argument(fmt::format(
      "{}: {} (SI units; a constraint between fields of {}, from {}the defaults)", file, error,
      scope, given.empty() ? "" : "the keys " + given));  // given ends in ", "
}

}  // namespace smoothsim::experiments

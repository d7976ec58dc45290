#include "experiments/lib/sweep.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "experiments/lib/config_keys.hpp"
#include "experiments/lib/simulate_config.hpp"

namespace smoothsim::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// More cases than this is surely a mistake in the sweep file (and would not fit the table).
constexpr std::size_t kMaxCases = 100000;

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

/// The leaves of a table as dotted keys (quoted "a.b" keys and nested a.b tables alike).
void flatten(toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, toml::node*>>* out) {
  for (auto&& [k, node] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (toml::table* sub = node.as_table()) flatten(*sub, key, out);
    else out->emplace_back(key, &node);
  }
}

/// flatten() in the order of the sweep file (source line), not toml++'s key order. A key given
/// twice ("a.b" quoted and a.b nested) is an error naming `where`.
std::vector<std::pair<std::string, toml::node*>> leavesInFileOrder(toml::table& table,
                                                                   const std::string& where) {
  std::vector<std::pair<std::string, toml::node*>> leaves;
  flatten(table, "", &leaves);
  std::stable_sort(leaves.begin(), leaves.end(), [](const auto& a, const auto& b) {
    return a.second->source().begin.line < b.second->source().begin.line;
  });
  std::set<std::string> seen;
  for (const auto& [key, node] : leaves) {
    if (!seen.insert(key).second) {
      throw std::invalid_argument(fmt::format("{}: key '{}' (line {}) is given twice", where, key,
                                              node->source().begin.line));
    }
  }
  return leaves;
}

std::string tomlText(const toml::node& node) {
  std::ostringstream s;
  node.visit([&](const auto& v) { s << v; });
  return s.str();
}

json toJson(const toml::node& node) {
  if (const auto* v = node.as_integer()) return v->get();
  if (const auto* v = node.as_floating_point()) return v->get();
  if (const auto* v = node.as_boolean()) return v->get();
  if (const auto* v = node.as_string()) return v->get();
  if (const auto* a = node.as_array()) {
    json out = json::array();
    for (const toml::node& e : *a) out.push_back(toJson(e));
    return out;
  }
  return tomlText(node);  // dates, times, tables
}

/// Moves (or, with copy, copies) `value` into table[key]. Moving keeps the node's source, so the
/// config parser's messages give the line of the value in the sweep file.
void assign(toml::table& table, const std::string& key, toml::node& value, bool copy) {
  value.visit([&](auto& v) {
    if (copy) table.insert_or_assign(key, v);
    else table.insert_or_assign(key, std::move(v));
  });
}

/// Sets the dotted `key` of an experiment config table to `value` ("section.key",
/// "group.<name>.<key>" or "group.<key>" for every group). The caller says where the key is from.
void applyOverride(toml::table& root, const std::string& key, toml::node& value) {
  const std::vector<std::string> parts = splitKey(key);
  for (const std::string& p : parts) {
    if (p.empty()) throw std::invalid_argument("empty part in the dotted key");
  }
  if (parts.size() < 2) {
    throw std::invalid_argument(
        "expected a dotted key section.key (e.g. tool.pad_diameter_mm, group.CILM.method)");
  }
  if (parts[0] == "group") {
    toml::array* groups = root.get_as<toml::array>("group");
    if (!groups) throw std::invalid_argument("the base config has no [[group]]");
    if (parts.size() == 2) {  // every group
      for (toml::node& g : *groups) {
        if (toml::table* t = g.as_table()) assign(*t, parts[1], value, true);
      }
      return;
    }
    std::string names;
    for (toml::node& g : *groups) {
      toml::table* t = g.as_table();
      const toml::value<std::string>* name = t ? t->get_as<std::string>("name") : nullptr;
      if (!name) continue;
      if (name->get() == parts[1] && parts.size() == 3) {
        assign(*t, parts[2], value, false);
        return;
      }
      names += (names.empty() ? "" : ", ") + name->get();
    }
    throw std::invalid_argument(
        parts.size() == 3
            ? fmt::format("the base config has no [[group]] named '{}' (groups: {})", parts[1], names)
            : std::string("expected group.<key> or group.<name>.<key>"));
  }
  // The key under another spelling (an alias such as process.pitch_mm for path.pitch_mm) gives
  // way to the override.
  const ConfigKey& entry = *findConfigKey(key);
  for (const std::string& s : entry.spellings()) {
    const std::size_t dot = s.find('.');
    if (toml::table* section = root.get_as<toml::table>(s.substr(0, dot)); section && s != key) {
      section->erase(s.substr(dot + 1));
    }
  }
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!t->contains(parts[i])) t->insert(parts[i], toml::table{});
    t = t->get(parts[i])->as_table();
    if (!t) {
      throw std::invalid_argument(fmt::format("'{}' is not a section of the config", parts[i]));
    }
  }
  assign(*t, parts.back(), value, false);
}

/// The value of the dotted key in a config table (group.<key>: the first group's), or null.
json valueAt(const toml::table& root, const std::string& key) {
  const std::vector<std::string> parts = splitKey(key);
  if (parts[0] == "group") {
    const toml::array* groups = root.get_as<toml::array>("group");
    if (!groups) return nullptr;
    for (const toml::node& g : *groups) {
      const toml::table* t = g.as_table();
      if (!t) continue;
      if (parts.size() == 2) return t->get(parts[1]) ? toJson(*t->get(parts[1])) : json(nullptr);
      const auto* name = t->get_as<std::string>("name");
      if (name && name->get() == parts[1]) {
        return t->get(parts[2]) ? toJson(*t->get(parts[2])) : json(nullptr);
      }
    }
    return nullptr;
  }
  const ConfigKey& entry = *findConfigKey(key);
  for (const std::string& s : entry.spellings()) {
    if (const toml::node* n = root.at_path(s).node()) return toJson(*n);
  }
  return nullptr;
}

/// Where one override's value sits in the sweep file, found again in a fresh parse.
/// The overrides were read from this very text, so each is found; a miss is a bug (logic_error).
toml::node& overrideNode(toml::table& sweep, const SweepOverride& o) {
  const auto missing = [&]() -> toml::node& {
    throw std::logic_error("sweep: override " + o.key + " not found again in the sweep file");
  };
  std::vector<std::pair<std::string, toml::node*>> leaves;
  toml::table* from = nullptr;
  if (o.grid) {
    from = sweep.get_as<toml::table>("grid");
  } else if (toml::array* cases = sweep.get_as<toml::array>("case")) {
    toml::node* entry = cases->get(o.entry);
    from = entry ? entry->as_table() : nullptr;
  }
  if (!from) return missing();
  flatten(*from, "", &leaves);
  const auto it = std::find_if(leaves.begin(), leaves.end(),
                               [&](const auto& l) { return l.first == o.key; });
  if (it == leaves.end() || !it->second) return missing();
  if (!o.grid) return *it->second;
  toml::array* values = it->second->as_array();
  toml::node* element = values ? values->get(o.element) : nullptr;
  return element ? *element : missing();
}

/// The registry's key of an override ("group.<name>.<key>" and "group.<key>" are group keys), or
/// std::invalid_argument naming its place in the sweep file.
const ConfigKey& sweptKey(const SweepOverride& o) {
  std::vector<std::string> parts = splitKey(o.key);
  std::string dotted = o.key;
  if (parts[0] == "group" && parts.size() == 3) dotted = "group." + parts[2];
  const ConfigKey* key = parts.size() >= 2 ? findConfigKey(dotted) : nullptr;
  if (!key || key->section == "errors" || (parts[0] == "group") != (key->section == "group") ||
      (parts[0] != "group" && parts.size() != 2) || parts.size() > 3) {
    throw std::invalid_argument(
        o.where + ": unknown key (a key of the experiment config: section.key, group.<key> or "
                  "group.<name>.<key>)");
  }
  return *key;
}

/// The base config table with the overrides applied (both files parsed afresh from their text,
/// so every node keeps its source line).
toml::table caseTable(const SweepSpec& spec, const std::vector<SweepOverride>& overrides) {
  toml::table root = parseTomlText(spec.base_text, spec.base_path);
  toml::table sweep = parseTomlText(spec.sweep_text, spec.path);
  for (const SweepOverride& o : overrides) {
    applyOverride(root, o.key, overrideNode(sweep, o));
  }
  return root;
}

std::string caseSource(const SweepSpec& spec, const std::string& id) {
  return fmt::format("{} [sweep case {}]", spec.base_path, id);
}

}  // namespace

std::string fnv1a64Hex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string sweepCell(const json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) return fmt::format("{}", value.get<double>());
  return value.dump();
}

SweepSpec loadSweep(const std::string& path, bool quick) {
  SweepSpec spec;
  spec.path = path;
  spec.quick = quick;
  spec.sweep_text = readConfigText(path);
  toml::table root = parseTomlText(spec.sweep_text, path);
  for (auto&& [k, node] : root) {
    const std::string name(k.str());
    if (name != "sweep" && name != "grid" && name != "case") {
      throw std::invalid_argument(fmt::format(
          "{}: '{}' (line {}) is not a known section (sweep, grid, case)", path, name,
          node.source().begin.line));
    }
  }
  auto at = [&](const std::string& key, const toml::node& n) {
    return fmt::format("{}: key '{}' (line {})", path, key, n.source().begin.line);
  };

  // [sweep]
  const toml::table* head = root.get_as<toml::table>("sweep");
  if (!head) throw std::invalid_argument(path + ": no [sweep] section (with base = \"exp.toml\")");
  std::vector<std::string> group_filter;
  bool has_base = false;
  for (auto&& [k, node] : *head) {
    const std::string key(k.str());
    if (key == "base") {
      if (!node.is_string()) throw std::invalid_argument(at("sweep.base", node) + ": expected a string");
      const fs::path base(node.as_string()->get());
      spec.base_path = (base.is_absolute() ? base : fs::path(path).parent_path() / base).lexically_normal().string();
      has_base = true;
    } else if (key == "groups") {
      const toml::array* a = node.as_array();
      if (!a || a->empty()) {
        throw std::invalid_argument(at("sweep.groups", node) + ": expected a list of group names");
      }
      for (const toml::node& g : *a) {
        if (!g.is_string()) throw std::invalid_argument(at("sweep.groups", node) + ": expected strings");
        group_filter.push_back(g.as_string()->get());
      }
    } else {
      throw std::invalid_argument(at("sweep." + key, node) + ": unknown key (sweep.base, sweep.groups)");
    }
  }
  if (!has_base) throw std::invalid_argument(path + ": [sweep] needs base = \"<experiment config>\"");
  spec.base_text = readConfigText(spec.base_path);
  const ExperimentConfig base = loadExperimentConfig(parseTomlText(spec.base_text, spec.base_path),
                                                     spec.base_path);
  for (std::size_t g = 0; g < base.groups.size(); ++g) {
    if (group_filter.empty() ||
        std::find(group_filter.begin(), group_filter.end(), base.groups[g].name) != group_filter.end()) {
      spec.groups.push_back(g);
      spec.group_names.push_back(base.groups[g].name);
    }
  }
  for (const std::string& name : group_filter) {
    if (std::find(spec.group_names.begin(), spec.group_names.end(), name) == spec.group_names.end()) {
      std::string known;
      for (const GroupConfig& g : base.groups) known += (known.empty() ? "" : ", ") + g.name;
      throw std::invalid_argument(fmt::format("{}: key 'sweep.groups': '{}' is not a [[group]] of {} ({})",
                                              path, name, spec.base_path, known));
    }
  }

  // The overrides: [grid] (cartesian product) or [[case]] (a list).
  toml::table* grid = root.get_as<toml::table>("grid");
  toml::array* list = root.get_as<toml::array>("case");
  if (root.contains("grid") && !grid) throw std::invalid_argument(path + ": 'grid' must be a table [grid]");
  if (root.contains("case") && !list) throw std::invalid_argument(path + ": 'case' must be a list [[case]]");
  if (grid && list) throw std::invalid_argument(path + ": give either [grid] or [[case]], not both");
  if (!grid && !list) throw std::invalid_argument(path + ": no [grid] and no [[case]]: nothing to sweep");

  // Per case, the overrides (key, where the value is) in key order.
  std::vector<std::vector<SweepOverride>> per_case;
  auto describe = [&](const std::string& section, const std::string& key, const toml::node& n) {
    return fmt::format("{}: {} key '{}' = {} (line {})", path, section, key, tomlText(n),
                       n.source().begin.line);
  };
  if (grid) {
    const std::vector<std::pair<std::string, toml::node*>> leaves =
        leavesInFileOrder(*grid, path + ": [grid]");
    std::vector<std::size_t> sizes;
    for (const auto& [key, node] : leaves) {
      const toml::array* values = node->as_array();
      if (!values || values->empty()) {
        throw std::invalid_argument(at("grid." + key, *node) + ": expected a non-empty list of values");
      }
      spec.keys.push_back(key);
      sizes.push_back(values->size());
    }
    if (leaves.empty()) throw std::invalid_argument(path + ": [grid] is empty");
    std::size_t n = 1;
    for (const std::size_t s : sizes) {
      if (n > kMaxCases / s) {
        throw std::invalid_argument(fmt::format("{}: [grid] has more than {} cases", path, kMaxCases));
      }
      n *= s;
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<SweepOverride> o;
      std::size_t rest = i;
      std::vector<std::size_t> digit(leaves.size());
      for (std::size_t k = leaves.size(); k-- > 0;) {  // the last key varies fastest
        digit[k] = rest % sizes[k];
        rest /= sizes[k];
      }
      for (std::size_t k = 0; k < leaves.size(); ++k) {
        const toml::node& v = *leaves[k].second->as_array()->get(digit[k]);
        o.push_back({leaves[k].first, true, 0, digit[k], describe("[grid]", leaves[k].first, v),
                     tomlText(v), static_cast<int>(v.source().begin.line)});
      }
      per_case.push_back(std::move(o));
    }
  } else {
    for (std::size_t e = 0; e < list->size(); ++e) {
      toml::table* t = list->get(e)->as_table();
      if (!t) throw std::invalid_argument(fmt::format("{}: [[case]] {} is not a table", path, e + 1));
      const std::vector<std::pair<std::string, toml::node*>> leaves =
          leavesInFileOrder(*t, fmt::format("{}: [[case]] {}", path, e + 1));
      if (leaves.empty()) throw std::invalid_argument(fmt::format("{}: [[case]] {} sets no key", path, e + 1));
      std::vector<SweepOverride> o;
      for (const auto& [key, node] : leaves) {
        if (std::find(spec.keys.begin(), spec.keys.end(), key) == spec.keys.end()) spec.keys.push_back(key);
        o.push_back({key, false, e, 0, describe(fmt::format("[[case]] {}", e + 1), key, *node),
                     tomlText(*node), static_cast<int>(node->source().begin.line)});
      }
      per_case.push_back(std::move(o));
    }
  }

  // Each value against its key's kind, range and --quick rule (the registry), so a bad one is
  // named by its place in the sweep file; constraints between keys are checked per case below.
  std::set<std::string> checked;
  for (const std::vector<SweepOverride>& overrides : per_case) {
    for (const SweepOverride& o : overrides) {
      if (!checked.insert(o.where).second) continue;
      const ConfigKey& key = sweptKey(o);
      if (quick && !key.quick_key.empty()) {
        throw std::invalid_argument(fmt::format(
            "{}: has no effect with --quick (its [quick] section replaces it; sweep {})", o.where,
            key.quick_key));
      }
      if (!quick && key.section == "quick") {
        throw std::invalid_argument(o.where + ": has no effect without --quick");
      }
      (void)checkedKeyValue(key, overrideNode(root, o), o.where);
      try {
        (void)caseTable(spec, {o});  // a group name the base config does not have
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(o.where + ": " + e.what());
      }
    }
  }

  // The cases: ids, values, inputs hashes, and their configs as a whole.
  std::string groups_text;
  for (const std::string& g : spec.group_names) groups_text += g + ",";
  for (std::size_t i = 0; i < per_case.size(); ++i) {
    SweepCase c;
    c.index = i;
    c.overrides = std::move(per_case[i]);
    std::string values_text;
    for (const SweepOverride& o : c.overrides) values_text += o.key + "=" + o.text + "\n";
    c.id = fmt::format("c{:04d}-{}", i, fnv1a64Hex(values_text).substr(8));
    const toml::table table = caseTable(spec, c.overrides);
    for (const std::string& key : spec.keys) c.values.push_back(valueAt(table, key));
    std::ostringstream inputs;
    inputs << "smoothsim sweep case inputs 1\n" << table << "\nquick=" << quick << "\ngroups="
           << groups_text << "\n";
    c.inputs_hash = fnv1a64Hex(inputs.str());
    try {
      loadExperimentConfig(table, caseSource(spec, c.id));
    } catch (const std::exception& e) {
      std::string values;
      for (const SweepOverride& o : c.overrides) values += (values.empty() ? "" : ", ") + o.key + " = " + o.text;
      throw std::invalid_argument(fmt::format("{}: case {} ({}): {}", path, c.id, values, e.what()));
    }
    spec.cases.push_back(std::move(c));
  }
  return spec;
}

ExperimentConfig sweepCaseConfig(const SweepSpec& spec, const SweepCase& c) {
  return loadExperimentConfig(caseTable(spec, c.overrides), caseSource(spec, c.id));
}

}  // namespace smoothsim::experiments

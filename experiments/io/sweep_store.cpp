#include "experiments/io/sweep_store.hpp"
#include "experiments/io/h5_writer.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json readCaseFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the case result");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not a case result (" + e.what() + ")");
  }
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

void writeH5(const SweepSpec& spec, const SweepTable& table, const fs::path& file) {
  H5Writer h5(file);
  h5.attr("/", "sweep_file", spec.path);
  h5.attr("/", "sweep_toml", spec.sweep_text);
  h5.attr("/", "base_config", spec.base_path);
  h5.attr("/", "git_revision", std::string(kGitRevision));
  h5.attr("/", "fidelity", std::string(spec.quick ? "quick" : "default"));
  h5.attr("/", "conventions",
          std::string("one row per case and group; columns as in results.csv; PV/rms over the "
                      "aperture after piston/tilt removal and the FFT band-pass (rms about the "
                      "mean); reductions (BC - group)/BC of the same case; NaN = empty"));
  const std::size_t n = table.rows.size();
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    bool numeric = true;
    for (const auto& row : table.rows) numeric = numeric && (row[c].is_number() || row[c].is_null());
    if (numeric) {
      std::vector<double> v(n);
      for (std::size_t r = 0; r < n; ++r) {
        v[r] = table.rows[r][c].is_null() ? std::numeric_limits<double>::quiet_NaN()
                                          : table.rows[r][c].get<double>();
      }
      h5.doubles("/results", table.columns[c], v, n);
    } else {
      std::vector<std::string> text(n);
      for (std::size_t r = 0; r < n; ++r) text[r] = sweepCell(table.rows[r][c]);
      h5.strings("/results", table.columns[c], text);
    }
  }
  h5.commit();
}

}  // namespace

const std::vector<std::string>& sweepGroupColumns() {
  static const std::vector<std::string> k{
      "group",          "method",           "surface_seed",    "calibration_test_rmse_mm",
      "path_en_rms_mm", "initial_pv_nm",    "initial_rms_nm",  "final_pv_nm",
      "final_rms_nm",   "final_pv_reduction_vs_bc", "final_rms_reduction_vs_bc", "time_s"};
  return k;
}

fs::path sweepCasePath(const fs::path& dir, const SweepCase& c) {
  return dir / "cases" / (c.id + ".json");
}

SweepCaseState sweepCaseState(const fs::path& dir, const SweepCase& c) {
  const fs::path file = sweepCasePath(dir, c);
  if (!fs::exists(file)) return SweepCaseState::kMissing;
  const json record = readCaseFile(file);
  if (!record.is_object() || record.value("case_id", std::string()) != c.id) {
    throw std::runtime_error(file.string() + ": not the result of case " + c.id);
  }
  return record.value("inputs_hash", std::string()) == c.inputs_hash ? SweepCaseState::kDone
                                                                      : SweepCaseState::kStale;
}

void writeSweepCase(const fs::path& dir, const SweepCase& c, const json& record) {
  fs::create_directories(dir / "cases");
  io::writeTextAtomically(sweepCasePath(dir, c), record.dump(2) + "\n");
}

SweepTable assembleSweepTable(const SweepSpec& spec, const fs::path& dir) {
  SweepTable t;
  t.columns = {"case_id", "case_index"};
  t.columns.insert(t.columns.end(), spec.keys.begin(), spec.keys.end());
  t.columns.insert(t.columns.end(), sweepGroupColumns().begin(), sweepGroupColumns().end());
  std::vector<std::string> missing;
  for (const SweepCase& c : spec.cases) {
    const SweepCaseState state = sweepCaseState(dir, c);
    if (state != SweepCaseState::kDone) {
      missing.push_back(c.id + (state == SweepCaseState::kStale ? " (stale)" : ""));
      continue;
    }
    const json record = readCaseFile(sweepCasePath(dir, c));
    ++t.case_revisions[record.value("git_revision", std::string())];
    for (const json& g : record.at("groups")) {
      std::vector<json> row{c.id, c.index};
      row.insert(row.end(), c.values.begin(), c.values.end());
      for (const std::string& col : sweepGroupColumns()) row.push_back(g.value(col, json(nullptr)));
      t.rows.push_back(std::move(row));
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    throw std::runtime_error(fmt::format("{}: {} of {} cases have no current result ({}{}); run the "
                                         "sweep (without --assemble) first",
                                         (dir / "cases").string(), missing.size(),
                                         spec.cases.size(), list, missing.size() > 5 ? ", ..." : ""));
  }
  return t;
}

std::string sweepCsv(const SweepTable& table) {
  std::ostringstream out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << csvField(table.columns[c]);
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csvField(sweepCell(row[c]));
    out << "\n";
  }
  return out.str();
}

std::vector<fs::path> writeSweepTable(const SweepSpec& spec, const SweepTable& table,
                                      const fs::path& dir) {
  const fs::path csv = dir / "results.csv", h5 = dir / "results.h5";
  io::writeTextAtomically(csv, sweepCsv(table));
  writeH5(spec, table, h5);
  return {csv, h5};
}

}  // namespace smoothsim::experiments

#include "experiments/lib/path_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "toolpath/smoothing_path.hpp"

namespace smoothsim::experiments {
namespace {

enum Column { kX, kY, kZ, kDwell, kFeed, kPass, kLine, kColumnCount };
constexpr std::array<std::string_view, kColumnCount> kNames{"x_mm",          "y_mm", "z_mm",
                                                            "dwell_s",       "feed_mm_per_s",
                                                            "pass",          "line"};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> cells(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trimmed(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

PathFile readPathFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot open the path file");
  PathFile out;
  out.file = file;
  std::array<int, kColumnCount> index;
  index.fill(-1);
  std::size_t ncols = 0, row = 0;
  bool header = false;
  std::string text;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("{}:{}: {}", file, row, what));
  };
  while (std::getline(in, text)) {
    ++row;
    std::string_view line = text;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trimmed(line);
    if (line.empty()) continue;
    for (const char ch : line) {
      if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') fail("a control byte: not a text CSV file");
    }
    const std::vector<std::string_view> c = cells(line);
    if (!header) {
      for (std::size_t i = 0; i < c.size(); ++i) {
        std::size_t k = 0;
        while (k < kColumnCount && kNames[k] != c[i]) ++k;
        if (k == kColumnCount) {
          fail(fmt::format("unknown column '{}' (expected x_mm, y_mm and optionally z_mm, dwell_s, "
                           "feed_mm_per_s, pass, line)", c[i]));
        }
        if (index[k] >= 0) fail(fmt::format("column '{}' given twice", c[i]));
        index[k] = static_cast<int>(i);
      }
      if (index[kX] < 0 || index[kY] < 0) fail("the header must name the columns x_mm and y_mm");
      if (index[kDwell] >= 0 && index[kFeed] >= 0) fail("give dwell_s or feed_mm_per_s, not both");
      ncols = c.size();
      out.has_pass = index[kPass] >= 0;
      header = true;
      continue;
    }
    if (c.size() != ncols) fail(fmt::format("{} cells, the header has {}", c.size(), ncols));
    if (out.samples.size() == kMaxPathFileRows) fail(fmt::format("more than {} dwell points", kMaxPathFileRows));
    auto number = [&](Column k) -> std::optional<double> {
      if (index[k] < 0) return std::nullopt;
      const std::string cell(c[static_cast<std::size_t>(index[k])]);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v)) {
        fail(fmt::format("{} = '{}' is not a finite number", kNames[k], cell));
      }
      return v;
    };
    auto integer = [&](Column k) -> std::optional<int> {
      const std::optional<double> v = number(k);
      if (!v) return std::nullopt;
      if (*v != std::floor(*v) || *v < 0 || *v > 1e6) {
        fail(fmt::format("{} = {} is not an integer in [0, 1000000]", kNames[k], *v));
      }
      return static_cast<int>(*v);
    };
    toolpath::PathSample s;
    s.xy_m = Eigen::Vector2d(*number(kX), *number(kY)) * 1e-3;
    if (const auto z = number(kZ)) s.z_m = *z * 1e-3;
    if (const auto d = number(kDwell)) {
      if (*d < 0) fail(fmt::format("dwell_s = {} is negative", *d));
      s.dwell_s = *d;
    }
    if (const auto f = number(kFeed)) {
      if (!(*f > 0)) fail(fmt::format("feed_mm_per_s = {} must be > 0", *f));
      s.feed_m_per_s = *f * 1e-3;
    }
    s.pass = integer(kPass).value_or(0);
    s.line = integer(kLine);
    if (!out.samples.empty() && s.pass < out.samples.back().pass) {
      fail(fmt::format("pass {} after pass {}: passes must not decrease", s.pass, out.samples.back().pass));
    }
    if (!out.samples.empty() && s.pass != out.samples.back().pass) ++out.passes;
    out.samples.push_back(s);
    out.rows.push_back(row);
  }
  if (in.bad()) throw std::runtime_error(file + ": read error");
  if (!header) throw std::invalid_argument(file + ": empty: expected a header line (x_mm,y_mm,...)");
  if (out.samples.empty()) throw std::invalid_argument(file + ": no dwell points after the header");
  return out;
}

std::string describeSampleError(const PathFile& file, const toolpath::PathSampleError& e) {
  const std::size_t row = e.index() < file.rows.size() ? file.rows[e.index()] : 0;
  return fmt::format("{}:{}: {}", file.file, row, e.what());
}

toolpath::Path runPath(const std::string& file, const toolpath::PathOptions& options,
                       const toolpath::Asphere* asphere, double part_diameter_m) {
  if (file.empty()) {
    return asphere ? toolpath::smoothingPath(*asphere, options)
                   : toolpath::planarPath(part_diameter_m, options);
  }
  const PathFile pf = readPathFile(file);
  toolpath::ImportedPathOptions o;
  o.feed_m_per_s = options.feed_m_per_s;
  o.repeat = pf.has_pass ? 1 : options.passes;
  const double diameter = asphere ? asphere->aperture_diameter_m : part_diameter_m;
  o.line_length_m = diameter + 2.0 * options.overrun_m;  // 2 R_o, as the generated patterns
  o.pitch_m = options.pitch_m;
  try {
    return asphere ? toolpath::importedPath(*asphere, pf.samples, o)
                   : toolpath::importedPlanarPath(part_diameter_m, pf.samples, o);
  } catch (const toolpath::PathSampleError& e) {
    throw std::invalid_argument(describeSampleError(pf, e));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
}

}  // namespace smoothsim::experiments

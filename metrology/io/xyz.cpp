// CSV/xyz point lists on a regular grid.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "metrology/io/binary_reader.hpp"
#include "metrology/io/surface_io.hpp"

namespace smoothsim::metrology::io {
namespace {

using detail::fail;

struct Point {
  double x, y, z;
  bool valid;
};

/// Splits on commas, semicolons, tabs and blanks (runs of separators count once).
std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t pos = 0;
  while (pos < line.size()) {
    const std::size_t start = line.find_first_not_of(" \t,;\r", pos);
    if (start == std::string_view::npos) break;
    const std::size_t end = std::min(line.find_first_of(" \t,;\r", start), line.size());
    cells.push_back(line.substr(start, end - start));
    pos = end;
  }
  return cells;
}

std::optional<double> parseCell(std::string_view cell) {
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (ec != std::errc() || ptr != cell.data() + cell.size()) return std::nullopt;
  return value;
}

bool isMissingToken(std::string_view cell) {
  std::string lower(cell);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower == "no" || lower == "nodata" || lower == "na";
}

/// A cell quoted in an error: at most 32 characters (a binary file has no line breaks).
std::string quoted(std::string_view cell) {
  return cell.size() <= 32 ? std::string(cell) : fmt::format("{}...", cell.substr(0, 32));
}

/// The unit suffix of a header cell ("x_mm" → mm); nullopt without one.
std::optional<LengthUnit> headerUnit(const std::filesystem::path& path, std::string_view cell,
                                     std::size_t line_number) {
  const std::size_t underscore = cell.rfind('_');
  if (underscore == std::string_view::npos) return std::nullopt;
  const std::string_view suffix = cell.substr(underscore + 1);
  try {
    return parseLengthUnit(suffix, "header");
  } catch (const std::invalid_argument&) {
    fail(path, fmt::format("line {}: header column '{}' has unit '{}' (expected m, mm, um or nm)",
                           line_number, quoted(cell), quoted(suffix)));
  }
}

/// The unit of a column: the caller's, the header's, or m; an error when both are given and
/// differ.
LengthUnit resolveUnit(const std::filesystem::path& path, const char* columns,
                       std::optional<LengthUnit> option, std::optional<LengthUnit> header) {
  if (option && header && *option != *header) {
    fail(path, fmt::format("the header gives {} in {} but the unit option says {}", columns,
                           unitName(*header), unitName(*option)));
  }
  return option ? *option : header.value_or(LengthUnit::kMeter);
}

/// One grid axis fitted to the coordinates: the spacing is the smallest gap between distinct
/// values; every value must lie on origin + k·spacing to 1e-6 of the spacing.
struct Axis {
  double origin = 0.0, spacing = 0.0;
  Eigen::Index count = 0;
};

Axis fitAxis(std::vector<double> values, const std::filesystem::path& path, const char* name) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  Axis axis;
  axis.origin = values.front();
  if (values.size() == 1) {
    fail(path, fmt::format("a single distinct {} value: not a 2-D grid", name));
  }
  const double range = values.back() - values.front();
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < values.size(); ++i) {
    const double gap = values[i] - values[i - 1];
    if (gap > 1e-9 * range) spacing = std::min(spacing, gap);
  }
  axis.spacing = spacing;
  const double steps = range / spacing;
  if (steps > 1e6) fail(path, fmt::format("{} spacing {} over a range {}: grid too large", name,
                                          spacing, range));
  axis.count = static_cast<Eigen::Index>(std::llround(steps)) + 1;
  for (const double v : values) {
    const double k = (v - axis.origin) / spacing;
    if (std::abs(k - std::round(k)) > 1e-6) {
      fail(path, fmt::format("not a regular grid: {} = {} is not on {} + k·{}", name, v,
                             axis.origin, spacing));
    }
  }
  return axis;
}

}  // namespace

std::string_view unitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMeter: return "m";
    case LengthUnit::kMillimeter: return "mm";
    case LengthUnit::kMicrometer: return "um";
    case LengthUnit::kNanometer: return "nm";
  }
  return "?";
}

double metersPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMeter: return 1.0;
    case LengthUnit::kMillimeter: return 1e-3;
    case LengthUnit::kMicrometer: return 1e-6;
    case LengthUnit::kNanometer: return 1e-9;
  }
  return 1.0;
}

LengthUnit parseLengthUnit(std::string_view text, std::string_view where) {
  if (text == "m") return LengthUnit::kMeter;
  if (text == "mm") return LengthUnit::kMillimeter;
  if (text == "um" || text == "µm") return LengthUnit::kMicrometer;
  if (text == "nm") return LengthUnit::kNanometer;
  throw std::invalid_argument(
      fmt::format("{}: unknown length unit '{}' (expected m, mm, um or nm)", where, text));
}

Surface readXyz(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "cannot open: no such regular file");
  std::ifstream in(path);
  if (!in) fail(path, "cannot open for reading");
  double lateral = metersPer(resolveUnit(path, "x, y", options.lateral_unit, std::nullopt));
  double height = metersPer(resolveUnit(path, "z", options.height_unit, std::nullopt));

  std::vector<Point> points;
  std::string line;
  std::size_t line_number = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view view(line);
    if (const auto bad = std::find_if(view.begin(), view.end(), [](char c) {
          const auto u = static_cast<unsigned char>(c);
          return (u < 0x20 && c != '\t' && c != '\r') || u == 0x7f;
        }); bad != view.end()) {
      fail(path, fmt::format("line {}: byte 0x{:02x} at column {} is not text (a binary file?)",
                             line_number, static_cast<unsigned char>(*bad), bad - view.begin() + 1));
    }
    const auto cells = splitCells(view);
    if (cells.empty() || cells.front().front() == '#') continue;
    if (cells.size() != 3) {
      fail(path, fmt::format("line {}: expected 3 columns x, y, z, got {}", line_number,
                             cells.size()));
    }
    const auto x = parseCell(cells[0]);
    const auto y = parseCell(cells[1]);
    const auto z = parseCell(cells[2]);
    if (!x || !y) {
      if (header_allowed) {  // one header line such as "x,y,z" or "x_mm y_mm z_nm"
        header_allowed = false;
        const auto x_unit = headerUnit(path, cells[0], line_number);
        const auto y_unit = headerUnit(path, cells[1], line_number);
        if (x_unit != y_unit) {
          fail(path, fmt::format("line {}: header columns '{}' and '{}' give x and y different "
                                 "units", line_number, quoted(cells[0]), quoted(cells[1])));
        }
        lateral = metersPer(resolveUnit(path, "x, y", options.lateral_unit, x_unit));
        height = metersPer(resolveUnit(path, "z", options.height_unit,
                                       headerUnit(path, cells[2], line_number)));
        continue;
      }
      fail(path, fmt::format("line {}: x '{}' or y '{}' is not a number", line_number,
                             quoted(cells[0]), quoted(cells[1])));
    }
    header_allowed = false;
    if (!std::isfinite(*x) || !std::isfinite(*y)) {
      fail(path, fmt::format("line {}: x and y must be finite", line_number));
    }
    if (z && !std::isfinite(*z)) {
      fail(path, fmt::format("line {}: z = {} is not finite (a missing pixel is written NoData or "
                             "left out)", line_number, quoted(cells[2])));
    }
    const bool z_ok = z.has_value();
    if (!z_ok && !isMissingToken(cells[2])) {
      fail(path, fmt::format("line {}: z '{}' is not a number", line_number, quoted(cells[2])));
    }
    if (points.size() >= options.max_pixels) {
      fail(path, fmt::format("line {}: more points than the grid limit of {} pixels", line_number,
                             options.max_pixels));
    }
    points.push_back({*x * lateral, *y * lateral, z_ok ? *z * height : 0.0, z_ok});
  }
  if (in.bad()) fail(path, "read error");
  if (points.size() < 4) fail(path, fmt::format("{} points: too few for a grid", points.size()));

  std::vector<double> xs, ys;
  xs.reserve(points.size());
  ys.reserve(points.size());
  for (const auto& p : points) {
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  const Axis ax = fitAxis(std::move(xs), path, "x");
  const Axis ay = fitAxis(std::move(ys), path, "y");
  if (static_cast<double>(ax.count) * static_cast<double>(ay.count) >
      std::min(static_cast<double>(options.max_pixels),
               std::max(1e4, 100.0 * static_cast<double>(points.size())))) {
    fail(path, fmt::format("{} points span a {} × {} grid: too sparse to be a regular grid",
                           points.size(), ax.count, ay.count));
  }
  Surface s;
  s.dx_m = ax.spacing;
  s.dy_m = ay.spacing;
  s.x0_m = ax.origin;
  s.y0_m = ay.origin;
  s.height_m = Grid::Zero(ay.count, ax.count);
  s.valid = Mask::Constant(ay.count, ax.count, false);
  Mask seen = Mask::Constant(ay.count, ax.count, false);
  for (const auto& p : points) {
    const auto ix = static_cast<Eigen::Index>(std::llround((p.x - ax.origin) / ax.spacing));
    const auto iy = static_cast<Eigen::Index>(std::llround((p.y - ay.origin) / ay.spacing));
    if (seen(iy, ix)) {
      fail(path, fmt::format("duplicate point at x = {} m, y = {} m", p.x, p.y));
    }
    seen(iy, ix) = true;
    s.valid(iy, ix) = p.valid;
    s.height_m(iy, ix) = p.z;
  }
  return s;
}

}  // namespace smoothsim::metrology::io

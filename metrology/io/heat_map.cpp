// The heat map of plot.hpp (writeHeatMap): a grid of categories coloured by value (viridis,
// as the surface maps), a colour bar, each cell's value where it fits; PNG + SVG + CSV.

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "metrology/io/figure_csv.hpp"
#include "metrology/io/figure_style.hpp"
#include "metrology/io/plot.hpp"
#include "metrology/io/plot_stream.hpp"

namespace smoothsim::metrology::io {
namespace {

using namespace detail;

/// The validated heat map: the colour range (exactly the values' extent, widened when they are
/// all equal) and the colour bar's ticks over it.
struct PreparedHeatMap {
  double lo = 0.0, hi = 1.0;
  AxisTicks ticks;
};

PreparedHeatMap prepare(const HeatMap& map) {
  checkSize(map.width_px, map.height_px);
  const std::size_t nx = map.x_categories.size(), ny = map.y_categories.size();
  if (nx == 0 || ny == 0) throw std::invalid_argument("writeHeatMap: needs x and y categories");
  if (map.values.size() != nx * ny) {
    throw std::invalid_argument(
        fmt::format("writeHeatMap: {} values for {} × {} cells", map.values.size(), nx, ny));
  }
  Range r;
  for (std::size_t i = 0; i < map.values.size(); ++i) {
    if (!map.values[i]) continue;
    if (!std::isfinite(*map.values[i])) {
      throw std::invalid_argument(fmt::format("writeHeatMap: cell ({}, {}) = {} is not finite",
                                              map.x_categories[i % nx], map.y_categories[i / nx],
                                              *map.values[i]));
    }
    r.add(*map.values[i]);
  }
  if (!(r.lo <= r.hi)) throw std::invalid_argument("writeHeatMap: no cell has a value");
  for (const auto& [ix, iy] : map.marked) {
    if (ix >= nx || iy >= ny) {
      throw std::invalid_argument(
          fmt::format("writeHeatMap: marked cell ({}, {}) outside {} × {}", ix, iy, nx, ny));
    }
  }
  PreparedHeatMap out;
  out.lo = r.lo;
  out.hi = r.hi;
  if (out.hi - out.lo <= 1e-12 * std::max(std::abs(out.lo), std::abs(out.hi)) + 1e-300) {
    const double pad = out.lo == 0.0 ? 1.0 : 0.05 * std::abs(out.lo);
    out.lo -= pad;
    out.hi += pad;
  }
  out.ticks = axisTicks(out.lo, out.hi, false);
  return out;
}

/// Colour map 1 = viridis (the surface maps' colours, OpenCV's COLORMAP_VIRIDIS), linear between
/// nine anchors.
void setViridis() {
  constexpr std::array<std::array<double, 3>, 9> k = {{{68, 1, 84},
                                                       {71, 44, 122},
                                                       {59, 81, 139},
                                                       {44, 113, 142},
                                                       {33, 144, 141},
                                                       {39, 173, 129},
                                                       {92, 200, 99},
                                                       {170, 220, 50},
                                                       {253, 231, 37}}};
  std::array<PLFLT, 9> pos{}, red{}, green{}, blue{};
  for (std::size_t i = 0; i < k.size(); ++i) {
    pos[i] = static_cast<double>(i) / static_cast<double>(k.size() - 1);
    red[i] = k[i][0] / 255.0;
    green[i] = k[i][1] / 255.0;
    blue[i] = k[i][2] / 255.0;
  }
  plscmap1n(256);
  plscmap1l(1, static_cast<PLINT>(k.size()), pos.data(), red.data(), green.data(), blue.data(),
            nullptr);
}

void drawHeatMap(const HeatMap& map, const PreparedHeatMap& prepared) {
  setViridis();
  const std::size_t nx = map.x_categories.size(), ny = map.y_categories.size();
  PLFLT default_mm = 0.0, char_mm = 0.0, px0 = 0.0, px1 = 0.0, py0 = 0.0, py1 = 0.0;
  plgchr(&default_mm, &char_mm);
  plgspa(&px0, &px1, &py0, &py1);
  const double page_w = px1 - px0, page_h = py1 - py0;
  // Margins in character heights: y categories and label (left); the colour bar, its tick
  // labels and label (right); x categories and label (bottom); the title (top).
  const double y_label_disp = 0.7 + widestLabel(map.y_categories) + 1.1;
  const double left = (y_label_disp + 0.8) * char_mm / page_w;
  const double bar_gap = 1.5, bar_width = 1.6;
  const double bar_label_disp = 0.7 + widestLabel(prepared.ticks.labels) + 1.1;
  const double right = (bar_gap + bar_width + bar_label_disp + 0.9) * char_mm / page_w;
  const double top = 3.0 * char_mm / page_h;
  const double x_label = map.x_label.empty() ? 0.4 : 2.4;
  CategoryLayout layout = categoryLayout(
      map.x_categories, (1.0 - left - right) * page_w / static_cast<double>(nx), char_mm);
  const double bottom = (layout.depth_chars + x_label) * char_mm / page_h;
  plvpor(left, 1.0 - right, bottom, 1.0 - top);
  plwind(0.0, static_cast<double>(nx), 0.0, static_cast<double>(ny));
  const double cell_w_mm = (1.0 - left - right) * page_w / static_cast<double>(nx);

  const auto t_of = [&](double v) { return (v - prepared.lo) / (prepared.hi - prepared.lo); };
  const auto rect = [](double x0, double y0, double x1, double y1) {
    return std::pair<std::array<PLFLT, 5>, std::array<PLFLT, 5>>{{x0, x1, x1, x0, x0},
                                                                 {y0, y0, y1, y1, y0}};
  };
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const std::optional<double>& v = map.values[iy * nx + ix];
      const auto x = static_cast<double>(ix), y = static_cast<double>(iy);
      auto [xs, ys] = rect(x, y, x + 1.0, y + 1.0);
      const double t = v ? std::clamp(t_of(*v), 0.0, 1.0) : 0.0;
      if (v) {
        plcol1(t);
      } else {
        plcol0(kGrid);
      }
      plfill(4, xs.data(), ys.data());
      plcol0(kBackground);  // white lines between the cells
      plwidth(1.0);
      plline(5, xs.data(), ys.data());
      // The value, white on the dark half of the scale, black on the light half; shrunk to fit,
      // left out where even 45 % of the font does not fit the cell (the CSV has every value).
      const std::string text = v ? fmt::format("{:.4g}", *v) : std::string("n/a");
      const double fit = 0.85 * cell_w_mm / (textWidthChars(text) * char_mm);
      if (fit >= 0.45) {
        plschr(0.0, 1.1 * std::min(fit, 1.0));
        plcol0(v && t < 0.55 ? kBackground : kForeground);
        plptex(x + 0.5, y + 0.5, 1.0, 0.0, 0.5, text.c_str());
        plschr(0.0, 1.1);
      }
    }
  }
  for (const auto& [ix, iy] : map.marked) {
    const auto x = static_cast<double>(ix), y = static_cast<double>(iy);
    const double in = 0.04;
    auto [xs, ys] = rect(x + in, y + in, x + 1.0 - in, y + 1.0 - in);
    plcol0(kForeground);
    plwidth(4.0);
    plline(5, xs.data(), ys.data());
    plcol0(kBackground);
    plwidth(1.5);
    plline(5, xs.data(), ys.data());
  }
  plwidth(1.0);
  plcol0(kForeground);
  plbox("bc", 0.0, 0, "bc", 0.0, 0);
  plschr(0.0, 1.1 * layout.scale);
  for (std::size_t ix = 0; ix < nx; ++ix) {
    const double pos = (static_cast<double>(ix) + 0.5) / static_cast<double>(nx);
    if (layout.vertical) {
      plmtex("bv", 0.6, pos, 1.0, map.x_categories[ix].c_str());
    } else {
      plmtex("b", 1.3, pos, 0.5, map.x_categories[ix].c_str());
    }
  }
  plschr(0.0, 1.1);
  for (std::size_t iy = 0; iy < ny; ++iy) {
    plmtex("lv", 0.7, (static_cast<double>(iy) + 0.5) / static_cast<double>(ny), 1.0,
           map.y_categories[iy].c_str());
  }
  if (!map.x_label.empty()) plmtex("b", layout.depth_chars + 1.2, 0.5, 0.5, map.x_label.c_str());
  plmtex("l", y_label_disp, 0.5, 0.5, map.y_label.c_str());
  plmtex("t", 1.2, 0.5, 0.5, map.title.c_str());

  // The colour bar: a strip over [lo, hi] with the linear axis's ticks and labels on its right.
  const double bar_x0 = 1.0 - right + bar_gap * char_mm / page_w;
  plvpor(bar_x0, bar_x0 + bar_width * char_mm / page_w, bottom, 1.0 - top);
  plwind(0.0, 1.0, prepared.lo, prepared.hi);
  constexpr int kStrips = 128;
  for (int i = 0; i < kStrips; ++i) {
    const double a = prepared.lo + (prepared.hi - prepared.lo) * i / kStrips;
    const double b = prepared.lo + (prepared.hi - prepared.lo) * (i + 1) / kStrips;
    auto [xs, ys] = rect(0.0, a, 1.0, b);
    plcol1((i + 0.5) / kStrips);
    plfill(4, xs.data(), ys.data());
  }
  plcol0(kForeground);
  plbox("bc", 0.0, 0, "bc", 0.0, 0);
  for (std::size_t i = 0; i < prepared.ticks.major.size(); ++i) {
    const double v = prepared.ticks.major[i];
    pljoin(0.7, v, 1.0, v);
    plmtex("rv", 0.7, (v - prepared.lo) / (prepared.hi - prepared.lo), 0.0,
           prepared.ticks.labels[i].c_str());
  }
  plmtex("r", bar_label_disp, 0.5, 0.5, map.value_label.c_str());
}

}  // namespace

FigureFiles writeHeatMap(const HeatMap& map, const fs::path& stem) {
  const PreparedHeatMap prepared = prepare(map);  // validates before the CSV is formatted
  return writeFigureFiles(map, prepared, stem, &drawHeatMap, heatMapCsv(map));
}

}  // namespace smoothsim::metrology::io

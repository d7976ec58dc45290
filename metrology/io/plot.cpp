#include "metrology/io/plot.hpp"

#include <plplot/plplot.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <tuple>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "metrology/io/figure_csv.hpp"
#include "metrology/io/figure_style.hpp"
#include "metrology/io/plot_stream.hpp"

namespace smoothsim::metrology::io {
namespace {

namespace fs = std::filesystem;
using namespace detail;  // the stream, colours and helpers shared with heat_map.cpp



/// One axis as drawn: its range in data units, whether it is logarithmic, its ticks.
struct Axis {
  double lo = 0.0, hi = 1.0;  // data units
  AxisTicks ticks;
  double world(double v) const { return ticks.log ? std::log10(v) : v; }
  double w0() const { return world(lo); }
  double w1() const { return world(hi); }
};

/// The axis over the data range `r`: a 3 % margin (in decades) on log axes, 5 % on linear ones;
/// a degenerate range is widened so PLplot gets a non-empty window. `fixed` overrides the data.
Axis makeAxis(Range r, bool log_axis, const std::optional<std::pair<double, double>>& fixed) {
  Axis a;
  if (fixed) {
    if (log_axis && (fixed->first <= 0.0 || fixed->second <= 0.0)) {
      throw std::invalid_argument("plot range on a log axis must be > 0");
    }
    if (!(fixed->first < fixed->second)) throw std::invalid_argument("plot range must be lo < hi");
    std::tie(a.lo, a.hi) = *fixed;
  } else if (log_axis) {
    const double span = std::log10(r.hi / r.lo);
    const double margin = span < 1e-9 ? 0.5 : 0.03 * span;
    a.lo = r.lo * std::pow(10.0, -margin);
    a.hi = r.hi * std::pow(10.0, margin);
  } else if (r.hi - r.lo <= 1e-300 + 1e-12 * std::max(std::abs(r.lo), std::abs(r.hi))) {
    const double pad = r.lo == 0.0 ? 1.0 : 0.1 * std::abs(r.lo);
    a.lo = r.lo - pad;
    a.hi = r.hi + pad;
  } else {
    const double margin = 0.05 * (r.hi - r.lo);
    a.lo = r.lo - margin;
    a.hi = r.hi + margin;
  }
  a.ticks = axisTicks(a.lo, a.hi, log_axis);
  return a;
}


/// Sets the viewport so the title, the y tick labels and axis label (left), the x tick labels
/// or `bottom_chars` of category labels and the x label fit: every margin in character heights
/// of the current font, converted with the page size PLplot reports. Returns the y label's
/// distance from the axis [character heights].
double fitViewport(const Axis& y, double x_end_label_chars, double bottom_chars, bool x_label) {
  PLFLT default_mm = 0.0, char_mm = 0.0, x0_mm = 0.0, x1_mm = 0.0, y0_mm = 0.0, y1_mm = 0.0;
  plgchr(&default_mm, &char_mm);
  plgspa(&x0_mm, &x1_mm, &y0_mm, &y1_mm);
  const double y_label_disp = 0.7 + widestLabel(y.ticks.labels) + 1.1;
  const double left = (y_label_disp + 0.8) * char_mm / (x1_mm - x0_mm);
  const double right = (1.0 + 0.5 * x_end_label_chars) * char_mm / (x1_mm - x0_mm);
  const double bottom = (bottom_chars + (x_label ? 2.4 : 0.4)) * char_mm / (y1_mm - y0_mm);
  const double top = 3.0 * char_mm / (y1_mm - y0_mm);
  plvpor(left, 1.0 - right, bottom, 1.0 - top);
  return y_label_disp;
}

/// Grid (light grey) at the labelled ticks, then the box, ticks on all four sides, tick labels
/// (left and bottom; the bottom ones only when `x` is given), axis labels and title (black).
void drawAxes(const Axis* x, const Axis& y, double y_label_disp, double x_label_disp,
              const std::string& title, const std::string& x_label, const std::string& y_label) {
  PLFLT wx0 = 0, wx1 = 0, wy0 = 0, wy1 = 0;
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  const double major_x = 0.012 * (wy1 - wy0), major_y = 0.008 * (wx1 - wx0);
  const auto along = [](const Axis& a, double v) { return (a.world(v) - a.w0()) / (a.w1() - a.w0()); };
  plcol0(kGrid);
  plwidth(0.5);
  if (x) for (double v : x->ticks.major) pljoin(x->world(v), wy0, x->world(v), wy1);
  for (double v : y.ticks.major) pljoin(wx0, y.world(v), wx1, y.world(v));
  plcol0(kForeground);
  plwidth(1.0);
  plbox("bc", 0.0, 0, "bc", 0.0, 0);
  const auto ticks_x = [&](const std::vector<double>& at, double len) {
    for (double v : at) {
      pljoin(x->world(v), wy0, x->world(v), wy0 + len);
      pljoin(x->world(v), wy1, x->world(v), wy1 - len);
    }
  };
  const auto ticks_y = [&](const std::vector<double>& at, double len) {
    for (double v : at) {
      pljoin(wx0, y.world(v), wx0 + len, y.world(v));
      pljoin(wx1, y.world(v), wx1 - len, y.world(v));
    }
  };
  if (x) {
    ticks_x(x->ticks.major, major_x);
    ticks_x(x->ticks.minor, 0.5 * major_x);
    for (std::size_t i = 0; i < x->ticks.major.size(); ++i) {
      plmtex("b", 1.5, along(*x, x->ticks.major[i]), 0.5, x->ticks.labels[i].c_str());
    }
  }
  ticks_y(y.ticks.major, major_y);
  ticks_y(y.ticks.minor, 0.5 * major_y);
  for (std::size_t i = 0; i < y.ticks.major.size(); ++i) {
    plmtex("lv", 0.7, along(y, y.ticks.major[i]), 1.0, y.ticks.labels[i].c_str());
  }
  if (!x_label.empty()) plmtex("b", x_label_disp, 0.5, 0.5, x_label.c_str());
  plmtex("l", y_label_disp, 0.5, 0.5, y_label.c_str());
  plmtex("t", 1.2, 0.5, 0.5, title.c_str());
}

constexpr const char* kDot = "#(728)";  // the default point symbol (a filled dot)

/// A legend in the upper right inside the viewport, for the entries with a label.
void drawLegend(const std::vector<std::string>& labels, const std::vector<PLINT>& opts,
                const std::vector<PLINT>& colours,
                const std::vector<std::pair<std::string, double>>& marks = {}) {
  std::vector<const char*> text;
  std::vector<PLINT> opt_array, text_colours, line_colours, line_styles, box_colours, box_patterns,
      symbol_colours, symbol_numbers;
  std::vector<PLFLT> line_widths, box_scales, box_line_widths, symbol_scales;
  std::vector<const char*> symbols;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) continue;
    text.push_back(labels[i].c_str());
    opt_array.push_back(opts[i]);
    text_colours.push_back(kForeground);
    line_colours.push_back(colours[i]);
    line_styles.push_back(1);
    line_widths.push_back(2.0);
    box_colours.push_back(colours[i]);
    box_patterns.push_back(0);
    box_scales.push_back(0.8);
    box_line_widths.push_back(1.0);
    symbol_colours.push_back(colours[i]);
    const bool own = i < marks.size() && !marks[i].first.empty();
    symbol_scales.push_back(i < marks.size() ? marks[i].second : 1.0);
    symbol_numbers.push_back(own ? 1 : 3);
    symbols.push_back(own ? marks[i].first.c_str() : kDot);
  }
  if (text.empty()) return;
  PLFLT width = 0.0, height = 0.0;
  plcol0(kForeground);
  pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.02, 0.02, 0.08, kBackground,
           kForeground, 1, 0, 0, static_cast<PLINT>(text.size()), opt_array.data(), 1.0, 0.9, 2.0,
           0.0, text_colours.data(), text.data(), box_colours.data(), box_patterns.data(),
           box_scales.data(), box_line_widths.data(), line_colours.data(), line_styles.data(),
           line_widths.data(), symbol_colours.data(), symbol_scales.data(), symbol_numbers.data(),
           symbols.data());
}

/// The validated line plot: per series the plottable points in data units, and both axes.
struct PreparedPlot {
  struct Points {
    std::vector<double> x, y, y_lo, y_hi;
  };
  std::vector<Points> series;
  Axis x, y;
};

PreparedPlot prepare(const LinePlot& plot) {
  checkSize(plot.width_px, plot.height_px);
  if (plot.series.empty()) throw std::invalid_argument("writeLinePlot: no series");
  PreparedPlot out;
  Range xr, yr;
  for (const Series& s : plot.series) {
    const std::string name = s.label.empty() ? "(unlabelled)" : s.label;
    if (s.x.size() != s.y.size() || (!s.y_error.empty() && s.y_error.size() != s.y.size())) {
      throw std::invalid_argument(fmt::format(
          "plot series '{}': x has {} values, y {}, y_error {} (must match; y_error may be empty)",
          name, s.x.size(), s.y.size(), s.y_error.size()));
    }
    PreparedPlot::Points p;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.y_error.empty() ? 0.0 : std::abs(s.y_error[i]);
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(e)) {
        throw std::invalid_argument(
            fmt::format("plot series '{}': point {} is not finite ({}, {} ± {})", name, i, s.x[i],
                        s.y[i], e));
      }
      if ((plot.log_x && s.x[i] <= 0.0) || (plot.log_y && s.y[i] <= 0.0)) continue;
      p.x.push_back(s.x[i]);
      p.y.push_back(s.y[i]);
      p.y_lo.push_back(plot.log_y && s.y[i] - e <= 0.0 ? s.y[i] : s.y[i] - e);
      p.y_hi.push_back(s.y[i] + e);
      xr.add(s.x[i]);
      yr.add(p.y_lo.back());
      yr.add(p.y_hi.back());
    }
    if (p.x.empty()) {
      throw std::invalid_argument(fmt::format(
          "plot series '{}': no plottable point (empty, or all non-positive on a log axis)", name));
    }
    out.series.push_back(std::move(p));
  }
  out.x = makeAxis(xr, plot.log_x, plot.x_range);
  out.y = makeAxis(yr, plot.log_y, plot.y_range);
  return out;
}

void drawLinePlot(const LinePlot& plot, const PreparedPlot& prepared) {
  const double x_end = prepared.x.ticks.labels.empty() ? 0.0
                                                       : textWidthChars(prepared.x.ticks.labels.back());
  const double y_label_disp = fitViewport(prepared.y, x_end, 2.2, !plot.x_label.empty());
  plwind(prepared.x.w0(), prepared.x.w1(), prepared.y.w0(), prepared.y.w1());
  drawAxes(&prepared.x, prepared.y, y_label_disp, 3.4, plot.title, plot.x_label, plot.y_label);

  std::vector<std::string> labels;
  std::vector<PLINT> opts, colours;
  std::vector<std::pair<std::string, double>> marks;
  const auto world = [](const Axis& a, const std::vector<double>& v) {
    std::vector<PLFLT> w;
    for (double d : v) w.push_back(a.world(d));
    return w;
  };
  for (std::size_t i = 0; i < prepared.series.size(); ++i) {
    const Series& s = plot.series[i];
    const PreparedPlot::Points& p = prepared.series[i];
    const std::vector<PLFLT> x = world(prepared.x, p.x), y = world(prepared.y, p.y);
    const auto n = static_cast<PLINT>(x.size());
    plcol0(seriesColour(i));
    plwidth(2.0);
    if (s.style != SeriesStyle::kPoints && n > 1) plline(n, x.data(), y.data());
    if (s.style != SeriesStyle::kLine || n == 1) {
      plschr(0.0, 1.1 * s.symbol_scale);
      plstring(n, x.data(), y.data(), s.symbol.empty() ? kDot : s.symbol.c_str());
      plschr(0.0, 1.1);
    }
    if (!s.y_error.empty()) {
      std::vector<PLFLT> lo = world(prepared.y, p.y_lo), hi = world(prepared.y, p.y_hi);
      plwidth(1.0);
      plerry(n, x.data(), lo.data(), hi.data());
    }
    labels.push_back(s.label);
    opts.push_back(s.style == SeriesStyle::kPoints       ? PL_LEGEND_SYMBOL
                   : s.style == SeriesStyle::kLinePoints ? PL_LEGEND_LINE | PL_LEGEND_SYMBOL
                                                         : PL_LEGEND_LINE);
    colours.push_back(seriesColour(i));
    marks.emplace_back(s.symbol, s.symbol_scale);
  }
  plwidth(1.0);
  drawLegend(labels, opts, colours, marks);
}

/// The validated bar chart: the y axis and the legend entries.
struct PreparedChart {
  Axis y;
  std::vector<std::string> legend;  // series labels, "… (n/a = not given)" where values miss
};

PreparedChart prepare(const BarChart& chart) {
  checkSize(chart.width_px, chart.height_px);
  const std::size_t n_cat = chart.categories.size();
  if (n_cat == 0 || chart.series.empty()) {
    throw std::invalid_argument("writeBarChart: needs at least one category and one series");
  }
  PreparedChart out;
  Range yr;
  for (const BarSeries& s : chart.series) {
    if (s.values.size() != n_cat || (!s.errors.empty() && s.errors.size() != n_cat)) {
      throw std::invalid_argument(fmt::format(
          "bar series '{}': {} values and {} errors for {} categories (errors may be empty)",
          s.label, s.values.size(), s.errors.size(), n_cat));
    }
    bool missing = false;
    for (std::size_t c = 0; c < n_cat; ++c) {
      if (!s.values[c]) {
        missing = true;
        continue;
      }
      const double v = *s.values[c];
      const double e = s.errors.empty() ? 0.0 : s.errors[c];
      if (!std::isfinite(v) || !std::isfinite(e) || e < 0.0 || (chart.log_y && v <= 0.0)) {
        throw std::invalid_argument(fmt::format(
            "bar series '{}', category '{}': value {} ± {} (finite, error ≥ 0{})", s.label,
            chart.categories[c], v, e, chart.log_y ? ", value > 0 on a log axis" : ""));
      }
      yr.add(chart.log_y && v - e <= 0.0 ? v : v - e);
      yr.add(v + e);
    }
    out.legend.push_back(missing ? s.label + " (n/a = not given)" : s.label);
  }
  if (!(yr.lo <= yr.hi)) {
    throw std::invalid_argument("writeBarChart: no series has a value (all not given)");
  }
  // Bars start at 0 on a linear axis (so 0 is always shown), at the bottom of a log axis.
  if (!chart.log_y) {
    yr.add(0.0);
  } else {
    yr.lo /= 2.0;
  }
  // Headroom above the bars for the legend (top right, inside the box): a quarter of the span.
  if (chart.log_y) {
    yr.add(yr.hi * std::pow(yr.hi / yr.lo, 0.25));
  } else {
    yr.add(yr.hi + 0.25 * (yr.hi - yr.lo));
  }
  out.y = makeAxis(yr, chart.log_y, std::nullopt);
  if (!chart.log_y && yr.lo >= 0.0) {
    out.y.lo = 0.0;
    out.y.ticks = axisTicks(out.y.lo, out.y.hi, false);
  }
  return out;
}

void drawBarChart(const BarChart& chart, const PreparedChart& prepared) {
  const std::size_t n_cat = chart.categories.size();
  const double x0 = 0.4, x1 = static_cast<double>(n_cat) + 0.6;
  const Axis& y = prepared.y;

  // The category slot width in mm decides the label layout, which decides the bottom margin:
  // lay out on the full page width first, then again on the viewport that margin leaves.
  PLFLT default_mm = 0.0, char_mm = 0.0, px0 = 0.0, px1 = 0.0, py0 = 0.0, py1 = 0.0;
  plgchr(&default_mm, &char_mm);
  plgspa(&px0, &px1, &py0, &py1);
  CategoryLayout layout = categoryLayout(chart.categories, (px1 - px0) / (x1 - x0), char_mm);
  const double y_label_disp = fitViewport(y, 0.0, layout.depth_chars, !chart.x_label.empty());
  PLFLT vx0 = 0.0, vx1 = 0.0, vy0 = 0.0, vy1 = 0.0;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  layout = categoryLayout(chart.categories, (vx1 - vx0) * (px1 - px0) / (x1 - x0), char_mm);
  fitViewport(y, 0.0, layout.depth_chars, !chart.x_label.empty());
  plwind(x0, x1, y.w0(), y.w1());
  drawAxes(nullptr, y, y_label_disp, layout.depth_chars + 1.2, chart.title, chart.x_label,
           chart.y_label);
  plcol0(kForeground);
  plschr(0.0, 1.1 * layout.scale);
  for (std::size_t c = 0; c < n_cat; ++c) {
    const double pos = (static_cast<double>(c + 1) - x0) / (x1 - x0);
    if (layout.vertical) {
      plmtex("bv", 0.6, pos, 1.0, chart.categories[c].c_str());
    } else {
      plmtex("b", 1.3, pos, 0.5, chart.categories[c].c_str());
    }
  }
  plschr(0.0, 1.1);

  const double group = 0.8;
  const double width = group / static_cast<double>(chart.series.size());
  const double base = chart.log_y ? y.w0() : 0.0;
  std::vector<PLINT> opts, colours;
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const BarSeries& bars = chart.series[s];
    for (std::size_t c = 0; c < n_cat; ++c) {
      const double left = static_cast<double>(c + 1) - 0.5 * group + static_cast<double>(s) * width;
      if (!bars.values[c]) {  // no value: an empty slot marked "n/a", reading upwards
        plcol0(seriesColour(s));
        plschr(0.0, 1.0);
        plptex(left + 0.5 * width, base + 0.02 * (y.w1() - y.w0()), 0.0, 1.0, 0.0, "n/a");
        plschr(0.0, 1.1);
        continue;
      }
      const double v = *bars.values[c];
      std::array<PLFLT, 5> xs = {left, left + width, left + width, left, left};
      std::array<PLFLT, 5> ys = {base, base, y.world(v), y.world(v), base};
      plcol0(seriesColour(s));
      plfill(4, xs.data(), ys.data());
      plcol0(kForeground);
      plline(5, xs.data(), ys.data());
      if (!bars.errors.empty() && bars.errors[c] > 0.0) {
        const double e = bars.errors[c];
        PLFLT xc = left + 0.5 * width;
        PLFLT lo = y.world(chart.log_y && v - e <= 0.0 ? v : v - e);
        PLFLT hi = y.world(v + e);
        plwidth(1.5);
        plerry(1, &xc, &lo, &hi);
        plwidth(1.0);
      }
    }
    opts.push_back(PL_LEGEND_COLOR_BOX);
    colours.push_back(seriesColour(s));
  }
  drawLegend(prepared.legend, opts, colours);
}


}  // namespace

void writeLinePlotPng(const LinePlot& plot, const fs::path& png_path) {
  render(Device::kPng, png_path, plot, prepare(plot), &drawLinePlot);
}

void writeLinePlotSvg(const LinePlot& plot, const fs::path& svg_path) {
  render(Device::kSvg, svg_path, plot, prepare(plot), &drawLinePlot);
}

void writeBarChartPng(const BarChart& chart, const fs::path& png_path) {
  render(Device::kPng, png_path, chart, prepare(chart), &drawBarChart);
}

FigureFiles writeLinePlot(const LinePlot& plot, const fs::path& stem) {
  const PreparedPlot prepared = prepare(plot);  // validates before the CSV is formatted
  return writeFigureFiles(plot, prepared, stem, &drawLinePlot, linePlotCsv(plot));
}

FigureFiles writeBarChart(const BarChart& chart, const fs::path& stem) {
  const PreparedChart prepared = prepare(chart);  // validates before the CSV is formatted
  return writeFigureFiles(chart, prepared, stem, &drawBarChart, barChartCsv(chart));
}


std::string xmlEscaped(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

}  // namespace smoothsim::metrology::io

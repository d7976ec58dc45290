#pragma once
// Small reusable plotting API over PLplot's cairo devices: line/point plots with optional log axes
// and error bars (PSD curves, convergence curves), and grouped bar charts with error bars (metric
// comparisons). One figure style (figure_style.hpp): white background, black axes, a tick label
// on every decade (and at 2 and 5 on short log axes, linear under one decade), category labels
// that never overlap, margins sized to the labels, a fixed colour cycle, a legend when series have
// labels. Each figure is written as PNG (memcairo), SVG (svgcairo, vector; the title and axis
// labels also as its <title>/<desc>) and CSV of the plotted values (figure_csv.hpp). Used by
// `smoothsim measure`, `toolpath` and the calibration/experiment reports.
//
// Text is UTF-8 (cairo renders "nm²·mm", "µm", "Δ"). PLplot keeps global state: these functions
// are not thread-safe (call them from one thread); each call opens and closes its own stream.
// Errors: invalid input throws std::invalid_argument naming the series/field; an unwritable output
// path throws std::runtime_error naming the path (checked before PLplot is started).

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smoothsim::metrology::io {

enum class SeriesStyle { kLine, kPoints, kLinePoints };

/// One curve. On a log axis, points with a non-positive coordinate are skipped (e.g. f = 0 of a
/// PSD); a series needs at least one plottable point.
struct Series {
  std::string label;             ///< legend entry ("" = not in the legend)
  std::vector<double> x;         ///< abscissae, finite
  std::vector<double> y;         ///< ordinates, finite, same size as x
  std::vector<double> y_error;   ///< optional symmetric error bars (±), empty or same size as y
  SeriesStyle style = SeriesStyle::kLine;
  /// The point symbol (PLplot text, UTF-8; also in the legend); "" = a filled dot.
  std::string symbol{};
  double symbol_scale = 1.0;  ///< its size relative to the default
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;  ///< logarithmic x axis (decades labelled 10^k)
  bool log_y = false;  ///< logarithmic y axis
  std::vector<Series> series;
  /// Axis ranges in data units; nullopt = the data's extent (with 5 % margin on linear axes).
  std::optional<std::pair<double, double>> x_range;
  std::optional<std::pair<double, double>> y_range;
  int width_px = 960;   ///< PNG width [px], 200..4000
  int height_px = 640;  ///< PNG height [px], 150..4000
};

/// One bar per category per series (grouped side by side), with optional ± error bars.
struct BarSeries {
  std::string label;  ///< legend entry
  /// One per category, finite (> 0 on a log axis); nullopt = no value (e.g. the paper gives
  /// none): its slot stays empty with an "n/a" mark, and the legend entry says so.
  std::vector<std::optional<double>> values;
  std::vector<double> errors;  ///< empty or one per category, ≥ 0 (ignored where no value)
};

struct BarChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<std::string> categories;  ///< labels under the bar groups (turned 90° if too wide)
  std::vector<BarSeries> series;
  bool log_y = false;
  int width_px = 960;
  int height_px = 640;
};

/// A grid of values over two category axes (e.g. the values of two swept keys): one cell per
/// (x, y) pair, coloured on the viridis scale of the surface maps (map_png.hpp) with a labelled
/// colour bar beside it; each cell shows its value (4 significant digits, unless the cell is too
/// narrow for it even in a smaller font); cells without a value are grey with "n/a"; marked
/// cells are outlined (thick black, thin white inside).
struct HeatMap {
  std::string title;
  std::string x_label;      ///< under the x categories (with the unit)
  std::string y_label;      ///< beside the y categories (with the unit)
  std::string value_label;  ///< the colour bar's label, with the unit ("final rms [nm]")
  std::vector<std::string> x_categories;  ///< left to right, at least one
  std::vector<std::string> y_categories;  ///< bottom to top, at least one
  /// values[iy * x_categories.size() + ix], finite; nullopt = no value. At least one value.
  std::vector<std::optional<double>> values;
  std::vector<std::pair<std::size_t, std::size_t>> marked;  ///< (ix, iy) of the outlined cells
  int width_px = 720;
  int height_px = 520;
};

/// The files of one figure.
struct FigureFiles {
  std::filesystem::path png;  ///< raster, width_px × height_px
  std::filesystem::path svg;  ///< vector, the same drawing (width_px × height_px pt)
  std::filesystem::path csv;  ///< the plotted values, units in the header (figure_csv.hpp)
};

/// Writes <stem>.png, <stem>.svg and <stem>.csv (parent directory must exist), each atomically.
FigureFiles writeLinePlot(const LinePlot& plot, const std::filesystem::path& stem);
/// Writes <stem>.png, <stem>.svg and <stem>.csv (parent directory must exist), each atomically.
FigureFiles writeBarChart(const BarChart& chart, const std::filesystem::path& stem);

/// Writes <stem>.png, <stem>.svg and <stem>.csv (the grid, figure_csv.hpp; parent directory
/// must exist), each atomically.
FigureFiles writeHeatMap(const HeatMap& map, const std::filesystem::path& stem);

/// Writes the plot to `png_path` only (parent directory must exist).
void writeLinePlotPng(const LinePlot& plot, const std::filesystem::path& png_path);
/// Writes the plot to `svg_path` only (parent directory must exist).
void writeLinePlotSvg(const LinePlot& plot, const std::filesystem::path& svg_path);

/// `s` with <, > and & escaped for XML/HTML text and attribute values in double quotes.
std::string xmlEscaped(const std::string& s);
/// Writes the bar chart to `png_path` only (parent directory must exist).
void writeBarChartPng(const BarChart& chart, const std::filesystem::path& png_path);

}  // namespace smoothsim::metrology::io

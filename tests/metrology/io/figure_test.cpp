// The figure style (figure_style.hpp) and the figure files (plot.hpp writeLinePlot/writeBarChart/
// writeHeatMap):
// tick rules, category labels measured on the PNG (they never overlap, also for the longest
// method names), margins that keep every label inside the image, SVG that parses as XML and
// names the title and axis labels, CSV that holds the plotted values exactly.
#include <catch2/catch.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "metrology/io/figure_csv.hpp"
#include "metrology/io/figure_style.hpp"
#include "metrology/io/plot.hpp"
#include "tests/metrology/io/test_util.hpp"

namespace {

using namespace smoothsim::metrology::io;
using namespace smoothsim::metrology::io::test;
namespace fs = std::filesystem;

const std::vector<std::string> kMethods = {"BC",      "LM",        "ILM", "IPSO",
                                           "GA-MSAA", "EKF-QIBAS", "CILM"};

/// python3's XML parser accepts the file.
bool parsesAsXml(const fs::path& p) {
  const std::string cmd = "python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' '" +
                          p.string() + "' 2>/dev/null";
  return std::system(cmd.c_str()) == 0;
}

std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) row.push_back(cell);
    if (!line.empty() && line.back() == ',') row.emplace_back();
    rows.push_back(row);
  }
  return rows;
}

/// Ink: every pixel clearly off white (text, lines, the antialiased axis, filled bars).
cv::Mat darkMask(const cv::Mat& image) {
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  return gray < 200;
}

/// Column runs of ink in rows [r0, r1), columns [c0, c1) (gaps under `gap` px merged).
std::vector<std::pair<int, int>> inkRuns(const cv::Mat& dark, int r0, int r1, int c0, int c1,
                                         int gap) {
  std::vector<std::pair<int, int>> runs;
  for (int c = c0; c < c1; ++c) {
    if (cv::countNonZero(dark(cv::Range(r0, r1), cv::Range(c, c + 1))) == 0) continue;
    if (!runs.empty() && c - runs.back().second <= gap) {
      runs.back().second = c;
    } else {
      runs.emplace_back(c, c);
    }
  }
  return runs;
}

/// The longest ink run of row `r`.
std::pair<int, int> longestRun(const cv::Mat& dark, int r) {
  std::pair<int, int> best{0, -1};
  for (const auto& run : inkRuns(dark, r, r + 1, 0, dark.cols, 1)) {
    if (run.second - run.first > best.second - best.first) best = run;
  }
  return best;
}

/// The bar chart's bottom axis: the lowest row with one unbroken line over half the width (the
/// bars' outlines end there too, the y tick label at 0 crosses it left of the box). Returns the
/// row and the box's left and right columns.
std::tuple<int, int, int> bottomAxis(const cv::Mat& dark) {
  for (int r = dark.rows - 1; r >= 0; --r) {
    const auto [left, right] = longestRun(dark, r);
    if (right - left > dark.cols / 2) return {r, left, right};
  }
  return {-1, 0, 0};
}

BarChart methodChart(int width_px) {
  BarChart chart;
  chart.title = "Test RMSE";
  chart.y_label = "RMSE [mm]";
  chart.categories = kMethods;
  BarSeries s{"mean", {}, {}};
  for (std::size_t i = 0; i < kMethods.size(); ++i) s.values.push_back(0.3 + 0.1 * double(i));
  chart.series = {s};
  chart.width_px = width_px;
  return chart;
}

}  // namespace

TEST_CASE("log axis ticks: every decade, 2 and 5 on short axes, linear under one decade") {
  const AxisTicks wide = axisTicks(1e-3, 2e2, true);
  REQUIRE(wide.log);
  CHECK(wide.major == std::vector<double>{1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0});
  CHECK(wide.labels == std::vector<std::string>{"0.001", "0.01", "0.1", "1", "10", "100"});
  CHECK(wide.minor.size() == 5 * 8 + 1);  // 2..9 in five decades, and 200

  const AxisTicks powers = axisTicks(0.5, 3e5, true);
  CHECK(powers.labels.front() == "10#u0#d");
  CHECK(powers.labels.back() == "10#u5#d");

  const AxisTicks short_log = axisTicks(0.04, 3.0, true);  // 1.9 decades
  REQUIRE(short_log.log);
  CHECK(short_log.labels == std::vector<std::string>{"0.05", "0.1", "0.2", "0.5", "1", "2"});

  const AxisTicks under_decade = axisTicks(0.3, 1.05, true);  // a convergence curve
  CHECK_FALSE(under_decade.log);
  CHECK(under_decade.major.size() >= 4);
  CHECK(under_decade.major.size() <= 8);
  CHECK_FALSE(drawnLog(0.3, 1.05));
  CHECK(drawnLog(0.1, 1.0));
}

TEST_CASE("linear axis ticks: a 1/2/5 step, every tick inside the range, labels to the step") {
  for (const auto& [lo, hi] : {std::pair{0.0, 1.05}, {-0.69, 0.13}, {-1234.5, 5678.9}, {3e-6, 7e-6}}) {
    const AxisTicks t = axisTicks(lo, hi, false);
    INFO(lo << " .. " << hi);
    REQUIRE(t.major.size() >= 4);
    CHECK(t.major.size() <= 8);
    CHECK(t.labels.size() == t.major.size());
    const double step = t.major[1] - t.major[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    CHECK((std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
           std::abs(mantissa - 5) < 1e-9));
    for (double v : t.major) {
      CHECK(v >= lo - 1e-9 * (hi - lo));
      CHECK(v <= hi + 1e-9 * (hi - lo));
    }
  }
  CHECK(axisTicks(0.0, 1.05, false).labels[1] == "0.2");
  const std::vector<std::string> around_zero = axisTicks(-0.69, 0.13, false).labels;
  CHECK(std::count(around_zero.begin(), around_zero.end(), "0.0") == 1);  // and no "-0.0"
  CHECK(std::count(around_zero.begin(), around_zero.end(), "-0.0") == 0);
}

TEST_CASE("category layout: horizontal when the widest label fits, turned when not") {
  CHECK(textWidthChars("10#u-3#d") == Approx(textWidthChars("10-3")));
  CHECK(textWidthChars("EKF-QIBAS") > textWidthChars("BC"));
  const CategoryLayout wide = categoryLayout(kMethods, 80.0, 4.0);
  CHECK_FALSE(wide.vertical);
  const CategoryLayout narrow = categoryLayout(kMethods, 20.0, 4.0);
  CHECK(narrow.vertical);
  CHECK(narrow.scale == 1.0);
  CHECK(narrow.depth_chars > textWidthChars("EKF-QIBAS"));
  const CategoryLayout tiny = categoryLayout(kMethods, 3.0, 4.0);
  CHECK(tiny.vertical);
  CHECK(tiny.scale < 1.0);
}

TEST_CASE("bar chart category labels never overlap (longest method names, measured on the PNG)") {
  const auto dir = scratchDir("figure_labels");
  for (const int width : {400, 640, 960, 2400}) {
    INFO("width " << width << " px");
    const fs::path png = dir / ("bars_" + std::to_string(width) + ".png");
    writeBarChartPng(methodChart(width), png);
    const cv::Mat dark = darkMask(cv::imread(png.string()));
    const auto [axis, left, right] = bottomAxis(dark);
    REQUIRE(axis > 0);
    // Below the axis, between the box's sides, only the category labels are drawn (no x label;
    // the y tick label at 0 sits left of the box): one ink run per label. Letter gaps scale
    // with the font: gaps under 0.4 × the label band's ink height (at most 16 px) are merged,
    // so neighbouring labels are at least that far apart.
    std::vector<cv::Point> ink;
    cv::findNonZero(dark(cv::Range(axis + 3, dark.rows), cv::Range(left + 2, right - 1)), ink);
    REQUIRE(!ink.empty());
    int top = dark.rows, bottom = 0;
    for (const cv::Point& p : ink) {
      top = std::min(top, p.y);
      bottom = std::max(bottom, p.y);
    }
    const int gap = std::clamp(static_cast<int>(0.4 * (bottom - top + 1)), 3, 16);
    const std::vector<std::pair<int, int>> runs =
        inkRuns(dark, axis + 3, dark.rows, left + 2, right - 1, gap);
    REQUIRE(runs.size() == kMethods.size());

  }
}

TEST_CASE("margins fit the labels: no ink at the image border, long y tick labels included") {
  LinePlot plot;
  plot.title = "Exp I: dwell points near the vertex (true scale)";
  plot.x_label = "x [mm]";
  plot.y_label = "y [mm]";
  Series s;
  s.label = "theoretical";
  for (int i = 0; i <= 20; ++i) {
    s.x.push_back(-1234.5 + 345.6 * i);
    s.y.push_back(-98765.4 + 9876.5 * i);
  }
  plot.series = {s};
  const auto dir = scratchDir("figure_margins");
  for (const auto& [w, h] : {std::pair{900, 900}, {640, 420}}) {
    plot.width_px = w;
    plot.height_px = h;
    const fs::path png = dir / "m.png";
    writeLinePlotPng(plot, png);
    const cv::Mat dark = darkMask(cv::imread(png.string()));
    const int b = 2;
    CHECK(cv::countNonZero(dark(cv::Range::all(), cv::Range(0, b))) == 0);
    CHECK(cv::countNonZero(dark(cv::Range::all(), cv::Range(w - b, w))) == 0);
    CHECK(cv::countNonZero(dark(cv::Range(0, b), cv::Range::all())) == 0);
    CHECK(cv::countNonZero(dark(cv::Range(h - b, h), cv::Range::all())) == 0);
  }
}

TEST_CASE("line plot files: SVG parses and names title and axes, CSV holds the plotted values") {
  LinePlot plot;
  plot.title = "Exp I — PSD, after smoothing";
  plot.x_label = "spatial frequency [1/mm]";
  plot.y_label = "PSD [nm²·mm]";
  plot.log_x = plot.log_y = true;
  Series a, b;
  a.label = "BC";
  b.label = "M5, compensated";  // a comma: the field is quoted
  for (int i = 1; i <= 30; ++i) {
    a.x.push_back(0.01 * i);
    a.y.push_back(1.0 / (3.0 * i + 0.1));
    b.x.push_back(0.01 * i);
    b.y.push_back(std::exp(-0.1 * i) * 123.456789);
  }
  plot.series = {a, b};
  const auto dir = scratchDir("figure_line");
  const FigureFiles f = writeLinePlot(plot, dir / "psd");
  CHECK(f.png == dir / "psd.png");
  CHECK(cv::imread(f.png.string()).cols == plot.width_px);
  REQUIRE(parsesAsXml(f.svg));
  const std::string svg = readText(f.svg);
  CHECK(svg.find("<title>Exp I — PSD, after smoothing</title>") != std::string::npos);
  CHECK(svg.find("spatial frequency [1/mm]") != std::string::npos);
  CHECK(svg.find("PSD [nm²·mm]") != std::string::npos);
  CHECK(svg.find("<path") != std::string::npos);  // vector drawing, not an embedded raster

  const auto rows = csvRows(readText(f.csv));
  REQUIRE(rows.size() == 1 + a.x.size() + b.x.size());
  CHECK(rows[0] == std::vector<std::string>{"series", "spatial frequency [1/mm]", "PSD [nm²·mm]"});
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    CHECK(rows[1 + i][0] == "BC");
    CHECK(std::stod(rows[1 + i][1]) == a.x[i]);  // 17 digits: exact
    CHECK(std::stod(rows[1 + i][2]) == a.y[i]);
  }
  CHECK(rows[1 + a.x.size()][0] == "\"M5");  // quoted field (split naively here)
  CHECK(linePlotCsv(plot).find("\"M5, compensated\",0.01,") != std::string::npos);
}

TEST_CASE("bar chart files: a missing value is an empty slot and an empty CSV cell, not 0") {
  BarChart chart;
  chart.title = "Exp I — rms after smoothing";
  chart.y_label = "rms [nm]";
  chart.categories = {"BC", "M1", "M3", "M5"};
  chart.series = {{"smoothsim", {28.06, 41.45, 38.77, 41.41}, {}},
                  {"paper", {20.339, std::nullopt, std::nullopt, 13.49}, {}}};
  const auto dir = scratchDir("figure_bars");
  const FigureFiles f = writeBarChart(chart, dir / "bars");
  REQUIRE(parsesAsXml(f.svg));
  const std::string svg = readText(f.svg);
  CHECK(svg.find("<title>Exp I — rms after smoothing</title>") != std::string::npos);
  CHECK(svg.find("rms [nm]") != std::string::npos);
  CHECK(readText(f.csv) ==
        "category,smoothsim: rms [nm],paper: rms [nm]\n"
        "BC,28.059999999999999,20.338999999999999\n"
        "M1,41.450000000000003,\n"
        "M3,38.770000000000003,\n"
        "M5,41.409999999999997,13.49\n");

  // The paper's bars: filled in BC and M5 only (orange, the second series colour, BGR), tested
  // on a strip at each paper slot's centre (world x = c + 1.2 of [0.4, n + 0.6]) just above the
  // axis; the "n/a" marks there are thin text.
  const cv::Mat image = cv::imread(f.png.string());
  const cv::Mat dark = darkMask(image);
  const auto [axis, left, right] = bottomAxis(dark);
  REQUIRE(axis > 40);
  cv::Mat orange;
  cv::inRange(image, cv::Scalar(0, 94, 213), cv::Scalar(0, 94, 213), orange);
  std::vector<bool> filled;
  for (int c = 0; c < 4; ++c) {
    const int x = left + static_cast<int>((c + 1.2 - 0.4) / 4.2 * (right - left));
    const cv::Mat strip = orange(cv::Range(axis - 30, axis - 3), cv::Range(x - 6, x + 6));
    filled.push_back(cv::countNonZero(strip) > 0.8 * static_cast<double>(strip.total()));
  }
  CHECK(filled == std::vector<bool>{true, false, false, true});

  BarChart none = chart;
  none.series = {{"paper", {std::nullopt, std::nullopt, std::nullopt, std::nullopt}, {}}};
  CHECK_THROWS_AS(writeBarChart(none, dir / "none"), std::invalid_argument);
  CHECK_THROWS_AS(writeBarChart(chart, dir / "missing" / "bars"), std::runtime_error);
}

TEST_CASE("heat map files: viridis cells, a grey n/a cell, the grid as CSV, labels inside") {
  HeatMap map;
  map.title = "CILM: final rms";
  map.x_label = "process.pitch_mm [mm]";
  map.y_label = "tool.pad_diameter_mm [mm]";
  map.value_label = "final rms [nm]";
  map.x_categories = {"4.5", "6", "7.5"};
  map.y_categories = {"24", "30"};
  map.values = {20.0, 21.5, std::nullopt, 18.0, 19.25, 30.0};  // row 24, then row 30
  map.marked = {{0, 1}};
  const auto dir = scratchDir("figure_heat");
  const FigureFiles f = writeHeatMap(map, dir / "heat");
  CHECK(f.csv == dir / "heat.csv");
  CHECK(readText(f.csv) ==
        "tool.pad_diameter_mm [mm] \\ process.pitch_mm [mm]: final rms [nm],4.5,6,7.5\n"
        "24,20,21.5,\n"
        "30,18,19.25,30\n");
  REQUIRE(parsesAsXml(f.svg));
  const std::string svg = readText(f.svg);
  CHECK(svg.find("<title>CILM: final rms</title>") != std::string::npos);
  CHECK(svg.find("process.pitch_mm [mm]") != std::string::npos);

  const cv::Mat image = cv::imread(f.png.string());
  REQUIRE(image.cols == map.width_px);
  REQUIRE(image.rows == map.height_px);
  // The lowest value is viridis' first colour, the highest its last (BGR), each over at least a
  // sizeable part of its cell; the cell without a value is the grid grey.
  const auto area = [&](cv::Scalar bgr) {
    cv::Mat m;
    cv::inRange(image, bgr - cv::Scalar(2, 2, 2), bgr + cv::Scalar(2, 2, 2), m);
    return cv::countNonZero(m);
  };
  const int cell = (map.width_px / 4) * (map.height_px / 4);  // well under one cell's area
  CHECK(area(cv::Scalar(84, 1, 68)) > cell / 2);
  CHECK(area(cv::Scalar(37, 231, 253)) > cell / 2);
  CHECK(area(cv::Scalar(215, 215, 215)) > cell / 2);
  // Margins fit the category, colour bar and axis labels: no ink at the border.
  const cv::Mat dark = darkMask(image);
  const int b = 2;
  CHECK(cv::countNonZero(dark(cv::Range::all(), cv::Range(0, b))) == 0);
  CHECK(cv::countNonZero(dark(cv::Range::all(), cv::Range(image.cols - b, image.cols))) == 0);
  CHECK(cv::countNonZero(dark(cv::Range(0, b), cv::Range::all())) == 0);
  CHECK(cv::countNonZero(dark(cv::Range(image.rows - b, image.rows), cv::Range::all())) == 0);

  // All equal values still give a colour range; bad input names what is wrong.
  HeatMap flat = map;
  flat.values = {5.0, 5.0, 5.0, 5.0, 5.0, 5.0};
  CHECK_NOTHROW(writeHeatMap(flat, dir / "flat"));
  HeatMap bad = map;
  bad.values.pop_back();
  CHECK_THROWS_WITH(writeHeatMap(bad, dir / "bad"), Catch::Contains("5 values for 3 × 2 cells"));
  bad = map;
  bad.marked = {{3, 0}};
  CHECK_THROWS_WITH(writeHeatMap(bad, dir / "bad"), Catch::Contains("marked cell (3, 0) outside"));
  bad = map;
  bad.values.assign(6, std::nullopt);
  CHECK_THROWS_WITH(writeHeatMap(bad, dir / "bad"), Catch::Contains("no cell has a value"));
}

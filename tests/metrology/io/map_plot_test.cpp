// PNG output: false-colour maps (OpenCV) and PLplot line/bar plots, read back with OpenCV.
#include <catch2/catch.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "metrology/io/map_png.hpp"
#include "metrology/io/plot.hpp"
#include "tests/metrology/io/test_util.hpp"

namespace {

using namespace smoothsim::metrology;
using namespace smoothsim::metrology::io;
using namespace smoothsim::metrology::io::test;

/// Number of pixels of exactly this BGR colour.
int countColour(const cv::Mat& image, const cv::Vec3b& colour) {
  cv::Mat hit;
  cv::inRange(image, cv::Scalar(colour[0], colour[1], colour[2]),
              cv::Scalar(colour[0], colour[1], colour[2]), hit);
  return cv::countNonZero(hit);
}

/// Pixels darker than 60 in every channel (axes, text).
int countDark(const cv::Mat& image) {
  cv::Mat hit;
  cv::inRange(image, cv::Scalar(0, 0, 0), cv::Scalar(60, 60, 60), hit);
  return cv::countNonZero(hit);
}

cv::Vec3b viridis(std::uint8_t index) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(index)), out;
  cv::applyColorMap(one, out, cv::COLORMAP_VIRIDIS);
  return out.at<cv::Vec3b>(0, 0);
}

}  // namespace

TEST_CASE("Map PNG: size from the layout, invalid pixels grey, extremes at the colour-map ends, "
          "annotations drawn") {
  // 100 × 60 tilted plane from −50 to +49 nm along x, a 10 × 10 block of invalid pixels.
  Surface s = makeCenteredSurface(100, 60, 1e-4, 1e-4);
  for (Eigen::Index iy = 0; iy < s.ny(); ++iy)
    for (Eigen::Index ix = 0; ix < s.nx(); ++ix) s.height_m(iy, ix) = (static_cast<double>(ix) - 50) * 1e-9;
  for (int iy = 20; iy < 30; ++iy)
    for (int ix = 40; ix < 50; ++ix) {
      s.valid(iy, ix) = false;
      s.height_m(iy, ix) = 0.0;
    }
  const auto dir = scratchDir("map");
  const auto path = dir / "map.png";
  MapPngOptions options;
  options.title = "tilted plane";
  const MapPngLayout layout = writeMapPng(s, path, options);
  CHECK(layout.magnification == 6);  // ceil(512 / 100)
  REQUIRE(std::filesystem::file_size(path) > 1000);
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(image.empty());
  CHECK(image.cols == layout.width_px);
  CHECK(image.rows == layout.height_px);
  CHECK(image.cols > 600);  // map + colour bar + labels
  const auto at = [&](int ix, int iy) {
    return image.at<cv::Vec3b>(layout.map_top_px + iy * layout.magnification + 2,
                               layout.map_left_px + ix * layout.magnification + 2);
  };
  CHECK(at(45, 25) == cv::Vec3b(kInvalidGrey, kInvalidGrey, kInvalidGrey));
  CHECK(at(0, 0) == viridis(0));
  CHECK(at(99, 59) == viridis(255));
  CHECK(at(45, 5) != at(45, 25));
  // Inside the map exactly the invalid block (10 × 10 surface pixels) is grey.
  const cv::Rect map_rect(layout.map_left_px, layout.map_top_px, 100 * layout.magnification,
                          60 * layout.magnification);
  CHECK(countColour(image(map_rect), cv::Vec3b(kInvalidGrey, kInvalidGrey, kInvalidGrey)) ==
        100 * layout.magnification * layout.magnification);
  // Text, ticks, frames and the scale bar are black on white, above and below the map.
  CHECK(countDark(image(cv::Rect(0, 0, image.cols, layout.map_top_px - 2))) > 200);
  CHECK(countDark(image(cv::Rect(0, layout.map_top_px + 60 * layout.magnification + 2, image.cols,
                                 image.rows - layout.map_top_px - 60 * layout.magnification - 2))) > 200);
  CHECK(image.at<cv::Vec3b>(image.rows - 1, image.cols - 1) == cv::Vec3b(255, 255, 255));

  Surface none = s;
  none.valid.setConstant(false);
  CHECK_THROWS_AS(writeMapPng(none, path), std::invalid_argument);
  CHECK_THROWS_AS(writeMapPng(s, dir / "no_such_dir" / "m.png"), std::runtime_error);
}

TEST_CASE("PLplot line plot: log axes, two series with error bars, white background, black "
          "axes, series colours present") {
  LinePlot plot;
  plot.title = "PSD";
  plot.x_label = "spatial frequency [cycles/mm]";
  plot.y_label = "PSD [nm²·mm]";
  plot.log_x = true;
  plot.log_y = true;
  Series a{"initial", {}, {}, {}, SeriesStyle::kLine};
  Series b{"after", {}, {}, {}, SeriesStyle::kLinePoints};
  for (int k = 0; k <= 200; ++k) {  // k = 0 (f = 0) is skipped on the log axis
    const double f = 0.01 * k;
    a.x.push_back(f);
    a.y.push_back(f > 0 ? 1e3 / (f * f + 0.01) : 0.0);
  }
  for (int k = 1; k <= 10; ++k) {
    b.x.push_back(0.2 * k);
    b.y.push_back(50.0 / k);
    b.y_error.push_back(5.0 / k);
  }
  plot.series = {a, b};
  const auto dir = scratchDir("plot");
  const auto path = dir / "psd.png";
  writeLinePlotPng(plot, path);
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(image.empty());
  CHECK(image.cols == plot.width_px);
  CHECK(image.rows == plot.height_px);
  CHECK(image.at<cv::Vec3b>(2, 2) == cv::Vec3b(255, 255, 255));  // white background
  CHECK(countDark(image) > 2000);                                 // axes, ticks, labels
  // First series colour (0, 114, 178) RGB → BGR (178, 114, 0): anti-aliased, so count near hits.
  cv::Mat blue;
  cv::inRange(image, cv::Scalar(150, 90, 0), cv::Scalar(200, 140, 40), blue);
  CHECK(cv::countNonZero(blue) > 300);
  cv::Mat orange;  // second series (213, 94, 0) → BGR (0, 94, 213)
  cv::inRange(image, cv::Scalar(0, 70, 180), cv::Scalar(40, 120, 240), orange);
  CHECK(cv::countNonZero(orange) > 50);

  LinePlot bad = plot;
  bad.series[1].y_error.pop_back();
  CHECK_THROWS_AS(writeLinePlotPng(bad, path), std::invalid_argument);
  LinePlot all_zero = plot;
  all_zero.series = {Series{"zeros", {1, 2}, {0, 0}, {}, SeriesStyle::kLine}};
  CHECK_THROWS_AS(writeLinePlotPng(all_zero, path), std::invalid_argument);
  CHECK_THROWS_AS(writeLinePlotPng(plot, dir / "missing" / "p.png"),
                  std::runtime_error);
}

TEST_CASE("PLplot bar chart with error bars") {
  BarChart chart;
  chart.title = "test RMSE per identifier";
  chart.y_label = "RMSE [mm]";
  chart.categories = {"BC", "LM", "CILM"};
  chart.series = {{"mean ± std over cases", {0.98, 0.40, 0.33}, {0.05, 0.03, 0.02}},
                  {"max", {1.9, 0.9, 0.7}, {}}};
  const auto path = scratchDir("bars") / "bars.png";
  writeBarChartPng(chart, path);
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  REQUIRE_FALSE(image.empty());
  CHECK(image.cols == chart.width_px);
  CHECK(image.rows == chart.height_px);
  CHECK(image.at<cv::Vec3b>(2, 2) == cv::Vec3b(255, 255, 255));
  CHECK(countDark(image) > 1500);
  // Bars are filled: many pixels of the first two series colours.
  CHECK(countColour(image, cv::Vec3b(178, 114, 0)) > 5000);
  CHECK(countColour(image, cv::Vec3b(0, 94, 213)) > 5000);
  chart.series[1].values.pop_back();
  CHECK_THROWS_AS(writeBarChartPng(chart, path), std::invalid_argument);
}

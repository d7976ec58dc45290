#pragma once
// Internal to metrology/io (not part of the public API): the PLplot stream and the helpers that
// the line plots and bar charts (plot.cpp) and the heat map (heat_map.cpp) share — one figure
// style (figure_style.hpp), one way to write PNG and SVG atomically.

#include <plplot/plplot.h>

#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "metrology/io/figure_style.hpp"
#include "metrology/io/plot.hpp"
#include "metrology/io/png_file.hpp"

namespace smoothsim::metrology::io::detail {

namespace fs = std::filesystem;

// Colour map 0: index 0 = background (white), 1 = axes/text (black), 2 = grid (light grey),
// 3.. = series colours (a colour-blind-friendly cycle, Okabe & Ito 2008, plus extras).
constexpr int kBackground = 0, kForeground = 1, kGrid = 2, kFirstSeries = 3;
constexpr std::array<std::array<int, 3>, 10> kSeriesColours = {{{0, 114, 178},
                                                                 {213, 94, 0},
                                                                 {0, 158, 115},
                                                                 {204, 121, 167},
                                                                 {230, 159, 0},
                                                                 {86, 180, 233},
                                                                 {120, 120, 120},
                                                                 {240, 228, 66},
                                                                 {0, 0, 0},
                                                                 {153, 0, 0}}};

inline int seriesColour(std::size_t i) {
  return kFirstSeries + static_cast<int>(i % kSeriesColours.size());
}

inline void checkSize(int width, int height) {
  if (width < 200 || width > 4000 || height < 150 || height > 4000) {
    throw std::invalid_argument(fmt::format(
        "plot size {} × {} px out of range (width 200..4000, height 150..4000)", width, height));
  }
}

enum class Device { kPng, kSvg };


/// What the figure shows in words: the SVG's <title> and <desc> (cairo draws text as glyph
/// outlines, so without them the file holds no searchable text).
struct Caption {
  std::string title;
  std::string x_label;
  std::string y_label;
};

/// One PLplot stream. PNG: the memcairo device draws into an RGB buffer in memory (PLplot writes
/// no file); finish() encodes it and writes it atomically (writePngAtomically). SVG: svgcairo
/// writes a temporary file beside the destination (created here first, so PLplot never fails
/// to open it); finish() adds the caption and writes the final file atomically. Closed without
/// finish() (an exception while drawing), nothing is written. The previous stream is restored
/// either way. Sets the white/black colour map before plinit so axes show.
class PlotStream {
 public:
  PlotStream(Device device, fs::path path, int width, int height)
      : device_(device), path_(std::move(path)), width_(width), height_(height) {
    plgstrm(&previous_);
    plmkstrm(&stream_);
    if (device_ == Device::kPng) {
      rgb_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3, 255);
      plsdev("memcairo");
      plsmem(width, height, rgb_.data());
    } else {
      temp_.emplace(path_);
      if (!std::ofstream(temp_->path())) smoothsim::io::throwOutputError(path_, "open", errno);
      plsdev("svgcairo");
      plsfnam(temp_->path().c_str());
      plspage(0.0, 0.0, width, height, 0, 0);
    }
    plscmap0n(kFirstSeries + static_cast<int>(kSeriesColours.size()));
    plscol0(kBackground, 255, 255, 255);
    plscol0(kForeground, 0, 0, 0);
    plscol0(kGrid, 215, 215, 215);
    for (std::size_t i = 0; i < kSeriesColours.size(); ++i) {
      plscol0(seriesColour(i), kSeriesColours[i][0], kSeriesColours[i][1], kSeriesColours[i][2]);
    }
    plinit();
    pladv(0);
    plschr(0.0, 1.1);
  }
  PlotStream(const PlotStream&) = delete;
  PlotStream& operator=(const PlotStream&) = delete;
  ~PlotStream() { close(); }

  /// Ends the plot and publishes the file under its final name.
  void finish(const Caption& caption) {
    close();
    if (device_ == Device::kPng) {
      const cv::Mat rgb(height_, width_, CV_8UC3, rgb_.data());
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      writePngAtomically(bgr, path_);
      return;
    }
    std::ifstream in(temp_->path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    std::string svg = text.str();
    const std::size_t root = svg.find("<svg");
    const std::size_t root_end = root == std::string::npos ? root : svg.find('>', root);
    if (root_end == std::string::npos) {
      throw std::runtime_error(path_.string() + ": svgcairo wrote no <svg> element");
    }
    svg.insert(root_end + 1, fmt::format("\n<title>{}</title>\n<desc>x: {}; y: {}</desc>",
                                         xmlEscaped(caption.title), xmlEscaped(caption.x_label),
                                         xmlEscaped(caption.y_label)));
    smoothsim::io::writeTextAtomically(path_, svg);
  }

 private:
  void close() {
    if (open_) {
      plend1();
      plsstrm(previous_);
      open_ = false;
    }
  }

  Device device_;
  fs::path path_;
  int width_ = 0;
  int height_ = 0;
  std::vector<unsigned char> rgb_;                 // PNG: width × height RGB, row-major
  std::optional<smoothsim::io::AtomicFile> temp_;  // SVG: svgcairo's file, removed at the end
  PLINT previous_ = 0;
  PLINT stream_ = 0;
  bool open_ = true;
};

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

inline double widestLabel(const std::vector<std::string>& labels) {
  double w = 0.0;
  for (const std::string& l : labels) w = std::max(w, textWidthChars(l));
  return w;
}

template <class Figure, class Prepared>
void render(Device device, const fs::path& path, const Figure& figure, const Prepared& prepared,
            void (*draw)(const Figure&, const Prepared&)) {
  PlotStream stream(device, path, figure.width_px, figure.height_px);
  draw(figure, prepared);
  stream.finish({figure.title, figure.x_label, figure.y_label});
}

inline fs::path withExtension(const fs::path& stem, const char* extension) {
  fs::path p = stem;
  p += extension;
  return p;
}

/// The three files of a figure under `stem`: PNG and SVG drawn by `draw` from one preparation,
/// and `csv` (the plotted values).
template <class Figure, class Prepared>
FigureFiles writeFigureFiles(const Figure& figure, const Prepared& prepared, const fs::path& stem,
                             void (*draw)(const Figure&, const Prepared&), const std::string& csv) {
  FigureFiles f{withExtension(stem, ".png"), withExtension(stem, ".svg"),
                withExtension(stem, ".csv")};
  render(Device::kPng, f.png, figure, prepared, draw);
  render(Device::kSvg, f.svg, figure, prepared, draw);
  smoothsim::io::writeTextAtomically(f.csv, csv);
  return f;
}

}  // namespace smoothsim::metrology::io::detail

#include "experiments/io/toolpath_figures.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "experiments/lib/groups.hpp"
#include "metrology/io/plot.hpp"
#include "metrology/io/png_file.hpp"

namespace smoothsim::experiments {
namespace {

namespace kin = smoothsim::kinematics;
namespace tp = smoothsim::toolpath;
namespace fs = std::filesystem;

// Actual contact positions in the part frame [m], one per point.
std::vector<Eigen::Vector3d> partPositions(const GroupResult& run, const kin::Pose& world_T_part) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(run.execution.points.size());
  const kin::Pose part_T_world = world_T_part.inverse();
  for (const tp::ExecutedPoint& e : run.execution.points) {
    out.push_back(part_T_world * e.world_T_actual.translation());
  }
  return out;
}

std::string groupLabel(const GroupResult& run) {
  if (run.config.baseline()) return fmt::format("uncompensated ({})", run.config.name);
  if (run.config.method == kMethodTrueGeometry) return "compensated, true geometry";
  return fmt::format("compensated, {} ({})", run.config.name,
                     run.config.model_file ? "model " + run.config.model_file->term_set
                                           : run.config.method);
}

// The legend sits in the top-right corner of the plot: extend the y range above the data by
// `headroom` (fraction of the data's y span) so it covers no curve.
void leaveRoomForLegend(metrology::io::LinePlot& plot, double headroom) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const metrology::io::Series& s : plot.series) {
    for (double y : s.y) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  if (!(hi > lo)) return;
  const double span = hi - lo;
  plot.y_range = std::make_pair(lo - 0.05 * span, hi + headroom * span);
}

// Fig 7: top view of the serpentine path and the profile of the central line, the deviation of
// every executed path from the theoretical one multiplied by `k`.
void writeFig7(const fs::path& dir, const tp::Path& path, const std::vector<GroupResult>& runs,
               const kin::Pose& world_T_part, double k, const std::string& experiment) {
  metrology::io::LinePlot top;
  top.title = fmt::format("Exp {}: smoothing path, top view (deviations x{:g})", experiment, k);
  top.x_label = "x [mm]";
  top.y_label = "y [mm]";
  top.width_px = 900;
  top.height_px = 900;
  metrology::io::LinePlot profile;
  profile.title = fmt::format("Exp {}: central line profile (deviations x{:g})", experiment, k);
  profile.x_label = "position along the line [mm]";
  profile.y_label = "z [mm]";
  // The central line of the first pass.
  int n_lines = 0;
  for (const tp::DwellPoint& p : path.points) if (p.pass == 0) n_lines = std::max(n_lines, p.line + 1);
  const int centre_line = n_lines / 2;
  const auto add = [&](const std::string& label, const std::vector<Eigen::Vector3d>& actual) {
    metrology::io::Series s_top, s_prof;
    s_top.label = s_prof.label = label;
    for (std::size_t i = 0; i < path.points.size(); ++i) {
      const tp::DwellPoint& p = path.points[i];
      if (p.pass != 0) continue;
      const Eigen::Vector3d shown = p.position_m + k * (actual[i] - p.position_m);
      s_top.x.push_back(shown.x() * 1e3);
      s_top.y.push_back(shown.y() * 1e3);
      if (p.line == centre_line) {
        s_prof.x.push_back(p.position_m.head<2>().dot(p.feed_direction.head<2>().normalized()) *
                               (p.line % 2 == 0 ? 1e3 : -1e3));
        s_prof.y.push_back(shown.z() * 1e3);
      }
    }
    top.series.push_back(std::move(s_top));
    profile.series.push_back(std::move(s_prof));
  };
  std::vector<Eigen::Vector3d> theory;
  for (const tp::DwellPoint& p : path.points) theory.push_back(p.position_m);
  add("theoretical", theory);
  for (const GroupResult& run : runs) add(groupLabel(run), partPositions(run, world_T_part));
  leaveRoomForLegend(top, 0.6);
  leaveRoomForLegend(profile, 0.9);
  metrology::io::writeLinePlot(top, dir / "fig7_path_top");
  metrology::io::writeLinePlot(profile, dir / "fig7_path_profile");
}

// Fig 8: dwell points near the part centre at true scale.
void writeFig8(const fs::path& dir, const tp::Path& path, const std::vector<GroupResult>& runs,
               const kin::Pose& world_T_part, const std::string& experiment) {
  const double half = 2.0 * path.pitch_m;  // a window of 4 × 4 pitches around the vertex
  metrology::io::LinePlot plot;
  plot.title = fmt::format("Exp {}: dwell points near the vertex (true scale)", experiment);
  plot.x_label = "x [mm]";
  plot.y_label = "y [mm]";
  plot.width_px = 900;
  plot.height_px = 900;
  plot.x_range = std::make_pair(-half * 1e3, half * 1e3);
  plot.y_range = std::make_pair(-half * 1e3, half * 1e3);
  const auto add = [&](const std::string& label, const std::vector<Eigen::Vector3d>& actual) {
    metrology::io::Series s;
    s.label = label;
    s.style = metrology::io::SeriesStyle::kPoints;
    for (std::size_t i = 0; i < path.points.size(); ++i) {
      const Eigen::Vector3d& a = actual[i];
      if (path.points[i].pass != 0 || std::abs(a.x()) > half || std::abs(a.y()) > half) continue;
      s.x.push_back(a.x() * 1e3);
      s.y.push_back(a.y() * 1e3);
    }
    if (!s.x.empty()) plot.series.push_back(std::move(s));
  };
  std::vector<Eigen::Vector3d> theory;
  for (const tp::DwellPoint& p : path.points) theory.push_back(p.position_m);
  add("theoretical", theory);
  for (const GroupResult& run : runs) add(groupLabel(run), partPositions(run, world_T_part));
  metrology::io::writeLinePlot(plot, dir / "fig8_dwell_points");
}

// Fig 9: a map of one error quantity over the part: every in-aperture dwell point of pass 0 fills
// its raster cell (step × pitch), viridis colours over [lo, hi] (SI), a colour bar labelled in
// `unit` (value × unit_per_si). <stem>.png, and <stem>.csv with the mapped values (x, y of the
// planned dwell point in mm, the value in `unit`).
void writeErrorMap(const fs::path& stem, const tp::Path& path, const std::vector<double>& value_m,
                   double lo_m, double hi_m, const std::string& title, const char* label,
                   double unit_per_si, const char* unit) {
  const int map_px = 720, margin = 50, bar_w = 24, width = map_px + 2 * margin + 140;
  const int height = map_px + 2 * margin;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat ramp(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(i) = static_cast<unsigned char>(i);
  cv::Mat lut;
  cv::applyColorMap(ramp, lut, cv::COLORMAP_VIRIDIS);
  double r_max = 0.0;
  for (const tp::DwellPoint& p : path.points) if (p.in_aperture) r_max = std::max(r_max, p.position_m.head<2>().norm());
  const double scale = map_px / (2.0 * (r_max + path.pitch_m));  // px per m
  const double span = hi_m > lo_m ? hi_m - lo_m : 1.0;
  const auto colour = [&](double v) {
    const int idx = std::clamp(static_cast<int>(std::lround((v - lo_m) / span * 255.0)), 0, 255);
    const cv::Vec3b c = lut.at<cv::Vec3b>(idx);
    return cv::Scalar(c[0], c[1], c[2]);
  };
  const cv::Point2d centre(margin + map_px / 2.0, margin + map_px / 2.0);
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const tp::DwellPoint& p = path.points[i];
    if (!p.in_aperture || p.pass != 0) continue;
    const Eigen::Vector2d u = p.feed_direction.head<2>().normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    const Eigen::Vector2d c = p.position_m.head<2>();
    std::vector<cv::Point> cell;
    for (const auto& [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const Eigen::Vector2d corner = c + 0.5 * su * path.step_m * u + 0.5 * sv * path.pitch_m * v;
      cell.emplace_back(static_cast<int>(std::lround(centre.x + corner.x() * scale)),
                        static_cast<int>(std::lround(centre.y - corner.y() * scale)));  // y up
    }
    cv::fillConvexPoly(image, cell, colour(value_m[i]), cv::LINE_AA);
  }
  cv::circle(image, centre, static_cast<int>(std::lround(r_max * scale)), cv::Scalar(0, 0, 0), 1,
             cv::LINE_AA);
  cv::putText(image, title, {margin, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  // Colour bar with five ticks in µm.
  const int bar_x = margin + map_px + 40, bar_top = margin, bar_h = map_px;
  for (int y = 0; y < bar_h; ++y) {
    const double v = hi_m - (hi_m - lo_m) * y / (bar_h - 1.0);
    cv::line(image, {bar_x, bar_top + y}, {bar_x + bar_w, bar_top + y}, colour(v));
  }
  cv::rectangle(image, {bar_x, bar_top}, {bar_x + bar_w, bar_top + bar_h}, cv::Scalar(0, 0, 0));
  for (int t = 0; t <= 4; ++t) {
    const double v = hi_m - (hi_m - lo_m) * t / 4.0;
    const int y = bar_top + static_cast<int>(std::lround((bar_h - 1.0) * t / 4.0));
    cv::line(image, {bar_x + bar_w, y}, {bar_x + bar_w + 5, y}, cv::Scalar(0, 0, 0));
    cv::putText(image, fmt::format("{:.1f} {}", v * unit_per_si, unit), {bar_x + bar_w + 8, y + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  // Scale bar: 20 mm.
  const int bar_len = static_cast<int>(std::lround(0.02 * scale));
  cv::line(image, {margin, height - 20}, {margin + bar_len, height - 20}, cv::Scalar(0, 0, 0), 2);
  cv::putText(image, "20 mm", {margin + bar_len + 8, height - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  metrology::io::writePngAtomically(image, fs::path(stem) += ".png");
  std::string csv = fmt::format("x [mm],y [mm],{} [{}]\n", label, unit);
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const tp::DwellPoint& p = path.points[i];
    if (!p.in_aperture || p.pass != 0) continue;
    csv += fmt::format("{:.17g},{:.17g},{:.17g}\n", p.position_m.x() * 1e3, p.position_m.y() * 1e3,
                       value_m[i] * unit_per_si);
  }
  smoothsim::io::writeTextAtomically(fs::path(stem) += ".csv", csv);
}

// Fig 9: e_n and |e_t| maps of every group (the paper's), plus the tool-axis tilt |δθ| (it drives
// the pad's pressure gradient); one colour range per quantity shared by all groups (so the maps
// compare directly).
std::vector<std::string> writeFig9(const fs::path& dir, const tp::Path& path,
                                   const std::vector<GroupResult>& runs,
                                   const std::string& experiment) {
  enum class Quantity { kNormal, kInPlane, kTilt };
  struct Map {
    Quantity quantity;
    const char* key;
    const char* label;
    double unit_per_si;
    const char* unit;
  };
  std::vector<std::string> files;
  for (const Map& map : {Map{Quantity::kNormal, "en", "e_n", 1e6, "um"},
                         Map{Quantity::kInPlane, "et", "|e_t|", 1e6, "um"},
                         Map{Quantity::kTilt, "tilt", "tool-axis tilt", 1e3, "mrad"}}) {
    std::vector<std::vector<double>> values;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const GroupResult& run : runs) {
      std::vector<double> v;
      for (std::size_t i = 0; i < path.points.size(); ++i) {
        const tp::PathError& e = run.execution.points[i].error;
        switch (map.quantity) {
          case Quantity::kNormal: v.push_back(e.normal_m); break;
          case Quantity::kInPlane: v.push_back(std::hypot(e.along_m, e.across_m)); break;
          case Quantity::kTilt: v.push_back(std::hypot(e.tilt_along_rad, e.tilt_across_rad)); break;
        }
        if (path.points[i].in_aperture && path.points[i].pass == 0) {
          lo = std::min(lo, v.back());
          hi = std::max(hi, v.back());
        }
      }
      values.push_back(std::move(v));
    }
    for (std::size_t g = 0; g < runs.size(); ++g) {
      const std::string name = fmt::format("fig9_{}_{}", map.key, runs[g].config.name);
      const std::string title = fmt::format("Exp {} {}: {} at the dwell points", experiment,
                                            runs[g].config.name, map.label);
      writeErrorMap(dir / name, path, values[g], lo, hi, title, map.label, map.unit_per_si,
                    map.unit);
      files.push_back(name + ".png");
      files.push_back(name + ".csv");
    }
  }
  return files;
}

}  // namespace

std::vector<std::string> writeToolpathFigures(const fs::path& dir, const tp::Path& path,
                                              const std::vector<GroupResult>& runs,
                                              const kin::Pose& world_T_part, double exaggeration,
                                              const std::string& experiment) {
  writeFig7(dir, path, runs, world_T_part, exaggeration, experiment);
  writeFig8(dir, path, runs, world_T_part, experiment);
  std::vector<std::string> files;
  for (const char* stem : {"fig7_path_top", "fig7_path_profile", "fig8_dwell_points"}) {
    for (const char* extension : {".png", ".svg", ".csv"}) files.push_back(stem + std::string(extension));
  }
  for (const std::string& f : writeFig9(dir, path, runs, experiment)) files.push_back(f);
  return files;
}

}  // namespace smoothsim::experiments

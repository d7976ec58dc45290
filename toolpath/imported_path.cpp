#include "toolpath/imported_path.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "toolpath/path_patterns.hpp"

namespace smoothsim::toolpath {
namespace {

void checkOptions(const ImportedPathOptions& o, std::size_t n) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("imported path: " + m); };
  if (n == 0) fail("no dwell points");
  if (!(o.feed_m_per_s > 0.0 && std::isfinite(o.feed_m_per_s))) {
    fail(fmt::format("feed {} m/s outside (0, inf)", o.feed_m_per_s));
  }
  if (o.repeat < 1 || o.repeat > 1000) fail(fmt::format("repeat {} outside [1, 1000]", o.repeat));
  if (!(o.z_tolerance_m >= 0.0)) fail("z tolerance must be >= 0");
  if (!(o.line_length_m > 0.0 && std::isfinite(o.line_length_m))) {
    fail(fmt::format("line length {} m outside (0, inf)", o.line_length_m));
  }
}

/// The x–y direction of travel at sample k of the line [b, e) (unit; `last` if the neighbours
/// coincide).
Eigen::Vector2d travel(const std::vector<PathSample>& s, std::size_t b, std::size_t e,
                       std::size_t k, const Eigen::Vector2d& last) {
  const std::size_t prev = k > b ? k - 1 : k, next = k + 1 < e ? k + 1 : k;
  const Eigen::Vector2d d = s[next].xy_m - s[prev].xy_m;
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector2d(d / n) : last;
}

Path build(const detail::PartSurface& part, const std::vector<PathSample>& samples,
           const ImportedPathOptions& o) {
  checkOptions(o, samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const PathSample& s = samples[k];
    auto fail = [&](const std::string& m) { throw PathSampleError(k, m); };
    if (!s.xy_m.allFinite()) fail("x, y must be finite");
    if (s.pass < 0) fail(fmt::format("pass {} is negative", s.pass));
    if (k > 0 && s.pass < samples[k - 1].pass) {
      fail(fmt::format("pass {} after pass {}: passes must not decrease", s.pass, samples[k - 1].pass));
    }
    if (o.repeat > 1 && s.pass != 0) fail("a file repeated as passes must not number its passes");
    if (s.line && *s.line < 0) fail(fmt::format("line {} is negative", *s.line));
    if (s.dwell_s && !(*s.dwell_s >= 0.0 && std::isfinite(*s.dwell_s))) {
      fail(fmt::format("dwell {} s must be finite and >= 0", *s.dwell_s));
    }
    if (s.feed_m_per_s && !(*s.feed_m_per_s > 0.0 && std::isfinite(*s.feed_m_per_s))) {
      fail(fmt::format("feed {} mm/s must be finite and > 0", *s.feed_m_per_s * 1e3));
    }
  }
  // Surface points first (the z check names the sample).
  std::vector<Eigen::Vector3d> points(samples.size()), normals(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    part.at(samples[k].xy_m.x(), samples[k].xy_m.y(), &points[k], &normals[k]);
    if (samples[k].z_m && std::abs(*samples[k].z_m - points[k].z()) > o.z_tolerance_m) {
      throw PathSampleError(
          k, fmt::format("z = {:.6g} mm differs from the part's surface height {:.6g} mm at "
                         "(x, y) = ({:.3f}, {:.3f}) mm by more than {:g} mm",
                         *samples[k].z_m * 1e3, points[k].z() * 1e3, samples[k].xy_m.x() * 1e3,
                         samples[k].xy_m.y() * 1e3, o.z_tolerance_m * 1e3));
    }
  }
  Path one;
  for (std::size_t b = 0; b < samples.size();) {
    std::size_t e = b;
    while (e < samples.size() && samples[e].pass == samples[b].pass) ++e;
    // Lines of the pass [b, e): given, or counted by path length.
    std::vector<int> line(e - b);
    double length = 0.0;
    for (std::size_t k = b; k < e; ++k) {
      if (k > b) length += (points[k] - points[k - 1]).norm();
      line[k - b] = samples[k].line ? *samples[k].line
                                    : static_cast<int>(std::floor(length / o.line_length_m));
    }
    Eigen::Vector2d last = Eigen::Vector2d::UnitX();
    for (std::size_t lb = b; lb < e;) {
      std::size_t le = lb;
      while (le < e && line[le - b] == line[lb - b]) ++le;
      for (std::size_t k = lb; k < le; ++k) {
        last = travel(samples, lb, le, k, last);
        const PathSample& s = samples[k];
        double dwell = 0.0;
        if (s.dwell_s) {
          dwell = *s.dwell_s;
        } else {
          const double before = k > b ? (points[k] - points[k - 1]).norm() : 0.0;
          const double after = k + 1 < e ? (points[k + 1] - points[k]).norm() : 0.0;
          dwell = 0.5 * (before + after) / s.feed_m_per_s.value_or(o.feed_m_per_s);
        }
        DwellPoint p = detail::dwellPointAt(part, s.xy_m, last, dwell, line[k - b], s.pass);
        one.points.push_back(p);
      }
      lb = le;
    }
    b = e;
  }
  Path path;
  path.points.reserve(one.points.size() * static_cast<std::size_t>(o.repeat));
  for (int r = 0; r < o.repeat; ++r) {
    for (DwellPoint p : one.points) {
      p.pass += r;
      path.points.push_back(p);
    }
  }
  // Step: the median spacing of consecutive points (for reports); feed: the default.
  std::vector<double> gaps;
  for (std::size_t k = 1; k < one.points.size(); ++k) {
    gaps.push_back((one.points[k].position_m - one.points[k - 1].position_m).norm());
  }
  if (!gaps.empty()) {
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    path.step_m = gaps[gaps.size() / 2];
  }
  path.pitch_m = o.pitch_m;
  path.feed_m_per_s = o.feed_m_per_s;
  return path;
}

double reach(const std::vector<PathSample>& samples) {
  double r = 0.0;
  for (const PathSample& s : samples) {
    if (s.xy_m.allFinite()) r = std::max(r, s.xy_m.norm());
  }
  return r;
}

}  // namespace

Path importedPath(const Asphere& part, const std::vector<PathSample>& samples,
                  const ImportedPathOptions& options) {
  validateAsphere(part, reach(samples), "imported path");
  return build({0.5 * part.aperture_diameter_m,
                [&](double x, double y, Eigen::Vector3d* point, Eigen::Vector3d* normal) {
                  *point = surfacePoint(part, x, y);
                  *normal = surfaceNormal(part, x, y);
                }},
               samples, options);
}

Path importedPlanarPath(double part_diameter_m, const std::vector<PathSample>& samples,
                        const ImportedPathOptions& options) {
  if (!(std::isfinite(part_diameter_m) && part_diameter_m > 0.0)) {
    throw std::invalid_argument(
        fmt::format("imported path: part diameter {} m outside (0, inf)", part_diameter_m));
  }
  return build({0.5 * part_diameter_m,
                [](double x, double y, Eigen::Vector3d* point, Eigen::Vector3d* normal) {
                  *point = Eigen::Vector3d(x, y, 0.0);
                  *normal = Eigen::Vector3d::UnitZ();
                }},
               samples, options);
}

}  // namespace smoothsim::toolpath

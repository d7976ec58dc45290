#include "metrology/io/figure_style.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace smoothsim::metrology::io {
namespace {

// Guards against rounding at the range ends (a tick at 1e-3 on an axis starting at 1e-3·(1-ε)).
constexpr double kEdge = 1e-9;

bool inside(double v, double lo, double hi) {
  const double tol = kEdge * (hi - lo);
  return v >= lo - tol && v <= hi + tol;
}

/// "0.02", "500" (plain decimals) or "2×10⁻⁵" (`powers`).
std::string logLabel(int mantissa, int exponent, bool powers) {
  if (!powers) return fmt::format("{:g}", mantissa * std::pow(10.0, exponent));
  const std::string power = fmt::format("10#u{}#d", exponent);
  return mantissa == 1 ? power : fmt::format("{}×{}", mantissa, power);
}

AxisTicks logTicks(double lo, double hi) {
  AxisTicks t;
  t.log = true;
  const bool with_125 = std::log10(hi / lo) <= kMaxDecadesFor125;
  const int k0 = static_cast<int>(std::floor(std::log10(lo))) - 1;
  const int k1 = static_cast<int>(std::ceil(std::log10(hi))) + 1;
  // One notation per axis: plain decimals while every label lies in [10⁻³, 10³], else powers.
  const bool powers = lo < 1e-3 * (1.0 - kEdge) || hi >= 1e4;
  for (int k = k0; k <= k1; ++k) {
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, k);
      if (!inside(v, lo, hi)) continue;
      if (m == 1 || (with_125 && (m == 2 || m == 5))) {
        t.major.push_back(v);
        t.labels.push_back(logLabel(m, k, powers));
      } else {
        t.minor.push_back(v);
      }
    }
  }
  return t;
}

AxisTicks linearTicks(double lo, double hi) {
  AxisTicks t;
  const auto count = [&](double step) {
    return std::floor(hi / step + kEdge) - std::ceil(lo / step - kEdge) + 1.0;
  };
  // The 1/2/5 × 10^k step whose tick count is nearest 6 among those giving 4..8 ticks (one
  // always exists: neighbouring steps differ by at most 2.5×); the finest with ≤ 8 otherwise.
  const double decade = std::pow(10.0, std::floor(std::log10((hi - lo) / 6.0)));
  double step = 0.0;
  for (const double d : {decade / 10.0, decade, decade * 10.0}) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double n = count(m * d);
      const bool better = step == 0.0 || std::abs(n - 6.0) < std::abs(count(step) - 6.0);
      if (n >= 4.0 && n <= 8.0 && better) step = m * d;
    }
  }
  if (step == 0.0) {
    step = decade * 10.0;
    for (const double m : {5.0, 2.0, 1.0}) {
      if (count(m * decade) <= 8.0) step = m * decade;
    }
  }
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + kEdge)));
  const bool scientific = std::max(std::abs(lo), std::abs(hi)) >= 1e6 || step < 1e-4;
  for (double n = std::ceil(lo / step - kEdge); n * step <= hi + kEdge * (hi - lo); n += 1.0) {
    const double v = n == 0.0 ? 0.0 : n * step;  // no "-0"
    t.major.push_back(v);
    t.labels.push_back(scientific ? fmt::format("{:.3g}", v) : fmt::format("{:.{}f}", v, decimals));
  }
  return t;
}

/// Advance width of one code point in character heights (DejaVu Sans at the cairo devices'
/// size, rounded up).
double glyphWidth(unsigned char c) {
  if (c >= 0x80) return 0.80;  // the lead byte of a non-ASCII glyph (², ·, µ, Δ, ×, –)
  if (std::strchr("iljtfrI.,:;'!|()[] -", c) != nullptr) return 0.45;
  if (std::strchr("mwMW@%", c) != nullptr) return 1.05;
  if (c >= 'A' && c <= 'Z') return 0.85;
  return 0.68;
}

}  // namespace

bool drawnLog(double lo, double hi) { return std::log10(hi / lo) >= kMinLogDecades; }

AxisTicks axisTicks(double lo, double hi, bool log) {
  assert(lo < hi && (!log || lo > 0.0));
  return log && drawnLog(lo, hi) ? logTicks(lo, hi) : linearTicks(lo, hi);
}

double textWidthChars(const std::string& text) {
  double w = 0.0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '#' && i + 1 < text.size() && (text[i + 1] == 'u' || text[i + 1] == 'd')) {
      ++i;  // PLplot super-/subscript escape: not printed
      continue;
    }
    if ((c & 0xC0) == 0x80) continue;  // UTF-8 continuation byte: counted with its lead byte
    w += glyphWidth(c);
  }
  return w;
}

CategoryLayout categoryLayout(const std::vector<std::string>& labels, double slot_mm,
                              double char_mm) {
  assert(slot_mm > 0.0 && char_mm > 0.0);
  double widest = 0.0;
  for (const std::string& l : labels) widest = std::max(widest, textWidthChars(l));
  CategoryLayout layout;
  constexpr double kGapChars = 0.6;  // free space between neighbouring labels
  if ((widest + kGapChars) * char_mm <= slot_mm) {
    layout.depth_chars = 2.2;  // one line below the axis, with a gap above and below
    return layout;
  }
  layout.vertical = true;
  layout.scale = std::min(1.0, slot_mm / ((1.0 + kGapChars) * char_mm));
  layout.depth_chars = 0.8 + widest * layout.scale;
  return layout;
}

}  // namespace smoothsim::metrology::io

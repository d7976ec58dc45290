#pragma once
// The one figure style of every PLplot figure (plot.hpp): where the ticks go and what they say,
// how category labels are laid out so they never overlap, and how wide the margins must be for
// the labels. Pure layout arithmetic in the units PLplot uses (millimetres on the page, character
// heights), no PLplot calls, so it is tested on its own.
//
// Rules (issue 20):
//   - a log axis spanning fewer than kMinLogDecades decades is drawn linear (one decade or less
//     would show at most one "10^k" label);
//   - a log axis is labelled at every decade, and also at 2 and 5 × 10^k while it spans at most
//     kMaxDecadesFor125 decades; plain decimals while the axis stays within [10⁻³, 10⁴), else
//     powers of ten (one notation per axis);
//   - a linear axis is labelled at a 1/2/5 × 10^k step giving about 4–8 labels;
//   - category labels are written horizontally when the widest fits its slot, else turned 90°
//     (reading upwards) and, if even one character height does not fit a slot, shrunk.

#include <string>
#include <vector>

namespace smoothsim::metrology::io {

inline constexpr double kMinLogDecades = 1.0;     ///< below this a log axis is drawn linear
inline constexpr double kMaxDecadesFor125 = 2.5;  ///< up to this, 2 and 5 × 10^k are labelled too

/// Ticks of one axis, in data units (not log10).
struct AxisTicks {
  bool log = false;                 ///< drawn logarithmic (false: linear, also for a short log axis)
  std::vector<double> major;        ///< labelled ticks, ascending, inside [lo, hi]
  std::vector<std::string> labels;  ///< one per major tick (PLplot text: "10#u-3#d" = 10⁻³)
  std::vector<double> minor;        ///< unlabelled ticks (2..9 × 10^k on a log axis)
};

/// Ticks for the axis range [lo, hi] (data units, lo < hi; on a log axis lo > 0). `log` asks for
/// a log axis; the result says whether it is drawn as one (see the rules above).
AxisTicks axisTicks(double lo, double hi, bool log);

/// True when a log axis over [lo, hi] (lo > 0) is drawn logarithmic.
bool drawnLog(double lo, double hi);

/// Width of `text` (UTF-8, PLplot escapes "#u", "#d" not printed) in character heights, for the
/// sans-serif font of the cairo devices: an upper bound of its advance width (measured on the
/// PNG in the tests).
double textWidthChars(const std::string& text);

/// How the category labels under a bar chart are written.
struct CategoryLayout {
  bool vertical = false;     ///< turned 90° (reading upwards), right-aligned at the axis
  double scale = 1.0;        ///< character size relative to the chart's (≤ 1)
  double depth_chars = 0.0;  ///< room they need below the axis [chart character heights]
};

/// Layout of `labels` in slots of `slot_mm` each, text `char_mm` high (both > 0).
CategoryLayout categoryLayout(const std::vector<std::string>& labels, double slot_mm,
                              double char_mm);

}  // namespace smoothsim::metrology::io

#pragma once
// The data behind a figure (plot.hpp) as CSV, written beside it as <stem>.csv so the figure can
// be replotted in another tool. Comma-separated, one header line, fields quoted (RFC 4180) where
// they hold a comma or a quote, numbers with 17 significant digits (they read back exactly).
// Units: each column header is the axis label, which carries the unit ("PSD [nm²·mm]").
//   line plot:  series,<x label>,<y label>[,<y label> ±]   one row per point of every series
//               (all points given, also those a log axis cannot show);
//   bar chart:  <x label or "category">,<series>: <y label>[,<series>: <y label> ±]...
//               one row per category; an empty cell where a series has no value;
//   heat map:   "<y label> \ <x label>: <value label>",<x category>...   then one row per y
//               category (bottom to top): the category, then its values (empty: no value).

#include <string>

#include "metrology/io/plot.hpp"

namespace smoothsim::metrology::io {

/// The CSV text of a line plot's series.
std::string linePlotCsv(const LinePlot& plot);

/// The CSV text of a bar chart's values.
std::string barChartCsv(const BarChart& chart);

/// The CSV text of a heat map's grid.
std::string heatMapCsv(const HeatMap& map);

}  // namespace smoothsim::metrology::io

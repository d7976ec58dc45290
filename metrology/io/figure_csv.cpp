#include "metrology/io/figure_csv.hpp"

#include <fmt/format.h>

namespace smoothsim::metrology::io {
namespace {

std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q(1, '"');
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

std::string number(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

std::string linePlotCsv(const LinePlot& plot) {
  bool errors = false;
  for (const Series& s : plot.series) errors = errors || !s.y_error.empty();
  std::string out = fmt::format("series,{},{}", field(plot.x_label), field(plot.y_label));
  if (errors) out += fmt::format(",{}", field(plot.y_label + " ±"));
  out += "\n";
  for (const Series& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      out += fmt::format("{},{},{}", field(s.label), number(s.x[i]), number(s.y[i]));
      if (errors) out += fmt::format(",{}", s.y_error.empty() ? std::string() : number(s.y_error[i]));
      out += "\n";
    }
  }
  return out;
}

std::string barChartCsv(const BarChart& chart) {
  std::string out = field(chart.x_label.empty() ? "category" : chart.x_label);
  for (const BarSeries& s : chart.series) {
    out += fmt::format(",{}", field(fmt::format("{}: {}", s.label, chart.y_label)));
    if (!s.errors.empty()) out += fmt::format(",{}", field(fmt::format("{}: {} ±", s.label, chart.y_label)));
  }
  out += "\n";
  for (std::size_t c = 0; c < chart.categories.size(); ++c) {
    out += field(chart.categories[c]);
    for (const BarSeries& s : chart.series) {
      out += fmt::format(",{}", s.values[c] ? number(*s.values[c]) : std::string());
      if (!s.errors.empty()) out += fmt::format(",{}", s.values[c] ? number(s.errors[c]) : std::string());
    }
    out += "\n";
  }
  return out;
}

std::string heatMapCsv(const HeatMap& map) {
  std::string out = field(fmt::format("{} \\ {}: {}", map.y_label, map.x_label, map.value_label));
  for (const std::string& x : map.x_categories) {
    out += ',';
    out += field(x);
  }
  out += '\n';
  const std::size_t nx = map.x_categories.size();
  for (std::size_t iy = 0; iy < map.y_categories.size(); ++iy) {
    out += field(map.y_categories[iy]);
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const std::optional<double>& v = map.values.at(iy * nx + ix);
      out += ',';
      if (v) out += number(*v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace smoothsim::metrology::io

#include "experiments/io/realisation_report.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "experiments/io/summary.hpp"
#include "metrology/io/plot.hpp"

namespace smoothsim::experiments {
namespace {

using nlohmann::json;

/// The reductions vs BC a realisations block reports, with their labels.
const std::vector<std::pair<std::string, std::string>>& reductions() {
  static const std::vector<std::pair<std::string, std::string>> k{
      {"final_rms_reduction_vs_bc", "Δrms"}, {"final_pv_reduction_vs_bc", "ΔPV"}};
  return k;
}

std::string pct(double v) { return fmt::format("{:+.1f} %", 100.0 * v); }

/// "+26.2 % ± 3.1 % ci95 [+23.6, +28.8] pi95 [+18.0, +34.4]".
std::string interval(const json& g, const std::string& key) {
  return fmt::format("{} ± {:.1f} %  ci95 [{:+.1f}, {:+.1f}]  pi95 [{:+.1f}, {:+.1f}]",
                     pct(g[key + "_mean"].get<double>()), 100.0 * g[key + "_std"].get<double>(),
                     100.0 * g[key + "_ci95_low"].get<double>(),
                     100.0 * g[key + "_ci95_high"].get<double>(),
                     100.0 * g[key + "_pi95_low"].get<double>(),
                     100.0 * g[key + "_pi95_high"].get<double>());
}

std::string paperText(const json& g, const std::string& key) {
  const std::string p = "paper_" + key;
  if (!g.contains(p)) return "paper –";
  return fmt::format("paper {} (in ci95: {}, in pi95: {})", pct(g[p].get<double>()),
                     g[p + "_in_ci95"].get<bool>() ? "yes" : "no",
                     g[p + "_in_pi95"].get<bool>() ? "yes" : "no");
}

}  // namespace

std::string realisationTable(const json& summary) {
  std::string s;
  for (const json& e : summary["experiments"]) {
    if (!e.contains("realisations")) continue;
    const json& r = e["realisations"];
    s += fmt::format("Experiment {} ({}): {} realisations (base seed {}); mean ± std, 95 % "
                     "t-interval of the mean (ci95) and prediction interval (pi95)\n",
                     textOr(e, "id"), textOr(e, "height_reference"), r["n"].get<int>(),
                     r["base_seed"].dump());
    for (const json& g : r["groups"]) {
      s += fmt::format("  {:<5} final rms {:.2f} ± {:.2f} nm, final PV {:.1f} ± {:.1f} nm\n",
                       textOr(g, "name"), g["final_rms_nm_mean"].get<double>(),
                       g["final_rms_nm_std"].get<double>(), g["final_pv_nm_mean"].get<double>(),
                       g["final_pv_nm_std"].get<double>());
      for (const auto& [key, label] : reductions()) {
        if (!g.contains(key + "_mean")) continue;
        s += fmt::format("        {:<4} {}  {}\n", label, interval(g, key), paperText(g, key));
      }
    }
  }
  return s;
}

RealisationSection realisationSection(const json& e, const std::filesystem::path& img_dir) {
  RealisationSection out;
  if (!e.contains("realisations")) return out;
  const json& r = e["realisations"];
  // The experiment under its height reference ("I", "I_touch_off": experimentLabel).
  const std::string reference = textOr(e, "height_reference");
  const std::string id =
      textOr(e, "id") + (reference.empty() || reference == "nominal" ? "" : "_" + reference);
  out.html = fmt::format(
      "<h3>Realisations: {} robots and parts</h3>\n<p>Base seed {}; {}</p>\n"
      "<table><tr><th>group</th><th>reduction</th><th>mean</th><th>std</th><th>ci95 "
      "(t-interval)</th><th>pi95 (prediction)</th><th>paper</th><th>paper in ci95 / pi95</th>"
      "</tr>\n",
      r["n"].get<int>(), r["base_seed"].dump(), textOr(r, "interval"));
  for (const json& g : r["groups"]) {
    for (const auto& [key, label] : reductions()) {
      if (!g.contains(key + "_mean")) continue;
      const std::string p = "paper_" + key;
      out.html += fmt::format(
          "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{:.1f} %</td>"
          "<td>[{}, {}]</td><td>[{}, {}]</td><td>{}</td><td>{}</td></tr>\n",
          textOr(g, "name"), label, pct(g[key + "_mean"].get<double>()),
          100.0 * g[key + "_std"].get<double>(), pct(g[key + "_ci95_low"].get<double>()),
          pct(g[key + "_ci95_high"].get<double>()), pct(g[key + "_pi95_low"].get<double>()),
          pct(g[key + "_pi95_high"].get<double>()),
          g.contains(p) ? pct(g[p].get<double>()) : "–",
          g.contains(p) ? fmt::format("{} / {}", g[p + "_in_ci95"].get<bool>() ? "yes" : "no",
                                      g[p + "_in_pi95"].get<bool>() ? "yes" : "no")
                        : "–");
    }
  }
  out.html += "</table>\n";

  // Strip plot per reduction: one column per compensated group, a point per realisation
  // (spread sideways so equal values stay visible), the mean with its t-interval, the paper.
  for (const auto& [key, label] : reductions()) {
    namespace io = metrology::io;
    io::LinePlot plot;
    plot.title = fmt::format("Exp {} — {} vs BC over {} realisations", id, label,
                             r["n"].get<int>());
    std::string columns;
    io::Series points{"realisations", {}, {}, {}, io::SeriesStyle::kPoints};
    io::Series means{"mean ± ci95", {}, {}, {}, io::SeriesStyle::kPoints};
    io::Series paper{"paper", {}, {}, {}, io::SeriesStyle::kPoints};
    double column = 0.0;
    for (const json& g : r["groups"]) {
      if (!g.contains(key + "_mean")) continue;
      column += 1.0;
      columns += fmt::format("{}{:.0f} = {}", columns.empty() ? "" : ", ", column, textOr(g, "name"));
      const json& values = g[key + "_values"];
      for (std::size_t k = 0; k < values.size(); ++k) {
        const double spread = values.size() > 1 ? 0.3 * (double(k) / double(values.size() - 1) - 0.5) : 0.0;
        points.x.push_back(column - 0.1 + spread);
        points.y.push_back(100.0 * values[k].get<double>());
      }
      means.x.push_back(column + 0.25);
      means.y.push_back(100.0 * g[key + "_mean"].get<double>());
      means.y_error.push_back(
          50.0 * (g[key + "_ci95_high"].get<double>() - g[key + "_ci95_low"].get<double>()));
      if (g.contains("paper_" + key)) {
        paper.x.push_back(column + 0.15);
        paper.y.push_back(100.0 * g["paper_" + key].get<double>());
      }
    }
    if (points.x.empty()) continue;
    plot.series = {points, means};
    if (!paper.x.empty()) plot.series.push_back(paper);
    plot.x_label = "group (" + columns + ")";
    plot.y_label = label + " vs BC [%]";
    plot.x_range = std::make_pair(0.4, column + 0.6);
    double lo = 0.0, hi = 0.0;  // the data, 0 and room at the top for the legend
    for (const io::Series& series : plot.series) {
      for (std::size_t k = 0; k < series.y.size(); ++k) {
        const double bar = series.y_error.empty() ? 0.0 : series.y_error[k];
        lo = std::min(lo, series.y[k] - bar);
        hi = std::max(hi, series.y[k] + bar);
      }
    }
    const double span = std::max(hi - lo, 1.0);
    plot.y_range = std::make_pair(lo - 0.05 * span, hi + 0.4 * span);
    plot.width_px = 640;
    plot.height_px = 420;
    const std::filesystem::path stem =
        img_dir / fmt::format("exp{}_realisations_{}", id, key.substr(6, key.find('_', 6) - 6));
    out.figures.emplace_back(
        io::writeLinePlot(plot, stem), fmt::format("Experiment {}: {} (BC − group)/BC of the band-passed final surface, "
                         "each point one realisation (robot and parts); the mean with its 95 % "
                         "t-interval; the paper's value where it gives one.",
                         id, label == "Δrms" ? "rms reduction" : "PV reduction"));
  }
  return out;
}

}  // namespace smoothsim::experiments

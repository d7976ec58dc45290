#include "experiments/io/sweep_report.hpp"
#include "experiments/io/report_figure.hpp"

#include <algorithm>
#include <cstddef>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "metrology/io/plot.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

namespace fs = std::filesystem;
namespace mio = metrology::io;
using nlohmann::json;

/// At most this many lines (groups × values of the other keys) in one plot; beyond it each group
/// is one line through its best case at each value of the key.
constexpr std::size_t kMaxLines = 8;
/// The mark of a group's best case (lowest final rms), in the tables and the figures.
constexpr const char* kStar = "★";

struct GroupCell {
  std::optional<double> pv_nm, rms_nm;
};

struct CaseEntry {
  std::string id;
  std::size_t index = 0;
  std::vector<json> values;       ///< per swept key
  std::vector<GroupCell> groups;  ///< per SweepData::groups
};

/// The table regrouped: one entry per case (in table order = case index order), groups in the
/// order they first appear.
struct SweepData {
  std::vector<std::string> keys;
  std::vector<std::string> groups;
  std::vector<CaseEntry> cases;
  std::vector<std::optional<std::size_t>> best;  ///< per group: the case of lowest final rms
};

/// The distinct values of one key, in axis order (numbers ascending, else as they first appear).
struct KeyAxis {
  bool numeric = true;
  std::vector<json> values;
  [[nodiscard]] std::size_t position(const json& v) const {
    return static_cast<std::size_t>(std::find(values.begin(), values.end(), v) - values.begin());
  }
  [[nodiscard]] std::string label(std::size_t i) const {
    return values[i].is_null() ? std::string("(not set)") : sweepCell(values[i]);
  }
};

std::optional<double> number(const json& v) {
  if (!v.is_number()) return std::nullopt;
  return v.get<double>();
}

std::size_t column(const SweepTable& t, const std::string& name) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), name);
  if (it == t.columns.end()) {
    throw std::invalid_argument("sweep report: the table has no column '" + name + "'");
  }
  return static_cast<std::size_t>(it - t.columns.begin());
}

SweepData collect(const SweepSpec& spec, const SweepTable& t) {
  SweepData d;
  d.keys = spec.keys;
  const std::size_t c_id = column(t, "case_id"), c_index = column(t, "case_index"),
                    c_group = column(t, "group"), c_pv = column(t, "final_pv_nm"),
                    c_rms = column(t, "final_rms_nm");
  std::vector<std::size_t> c_keys;
  for (const std::string& k : spec.keys) c_keys.push_back(column(t, k));
  std::map<std::string, std::size_t> case_at, group_at;
  for (const auto& row : t.rows) {
    const std::string group = sweepCell(row.at(c_group));
    if (group_at.emplace(group, d.groups.size()).second) d.groups.push_back(group);
    const std::string id = sweepCell(row.at(c_id));
    if (case_at.emplace(id, d.cases.size()).second) {
      CaseEntry c;
      c.id = id;
      c.index = row.at(c_index).is_number_unsigned() ? row.at(c_index).get<std::size_t>()
                                                     : d.cases.size();
      for (const std::size_t k : c_keys) c.values.push_back(row.at(k));
      d.cases.push_back(std::move(c));
    }
  }
  for (CaseEntry& c : d.cases) c.groups.resize(d.groups.size());
  for (const auto& row : t.rows) {
    CaseEntry& c = d.cases[case_at.at(sweepCell(row.at(c_id)))];
    GroupCell& g = c.groups[group_at.at(sweepCell(row.at(c_group)))];
    g.pv_nm = number(row.at(c_pv));
    g.rms_nm = number(row.at(c_rms));
  }
  d.best.resize(d.groups.size());
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    for (std::size_t i = 0; i < d.cases.size(); ++i) {
      const std::optional<double>& r = d.cases[i].groups[g].rms_nm;
      if (r && (!d.best[g] || *r < *d.cases[*d.best[g]].groups[g].rms_nm)) d.best[g] = i;
    }
  }
  return d;
}

KeyAxis keyAxis(const SweepData& d, std::size_t k) {
  KeyAxis a;
  for (const CaseEntry& c : d.cases) {
    const json& v = c.values[k];
    if (std::find(a.values.begin(), a.values.end(), v) == a.values.end()) a.values.push_back(v);
    a.numeric = a.numeric && v.is_number();
  }
  if (a.numeric) {
    std::sort(a.values.begin(), a.values.end(),
              [](const json& x, const json& y) { return x.get<double>() < y.get<double>(); });
  }
  return a;
}

std::string axisLabel(const std::string& key) {
  const std::string unit = sweepKeyUnit(key);
  return unit.empty() ? key : key + " [" + unit + "]";
}

/// A file name part: letters, digits, '.', '-' kept, anything else '_'.
std::string fileSafe(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const bool keep = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                      (ch >= '0' && ch <= '9') || ch == '.' || ch == '-';
    out += keep ? ch : '_';
  }
  return out;
}

/// htmlEscaped and the double quote, for attribute values.
std::string attr(const std::string& s) {
  std::string out;
  for (const char ch : htmlEscaped(s))
    out += ch == '"' ? std::string("&quot;") : std::string(1, ch);
  return out;
}

std::string nm(const std::optional<double>& v) { return v ? fmt::format("{:.3f}", *v) : "–"; }

/// A figure whose PNG is a file beside the page (relative src), with links to its SVG and CSV.
std::string figure(const mio::FigureFiles& f, const std::string& caption_html) {
  const std::string png = fmt::format("img/{}", f.png.filename().string());
  return fmt::format(
      "<figure><img alt=\"{}\" src=\"{}\"><figcaption>{} <a class=\"fig-link\" href=\"img/{}\">"
      "SVG</a> · <a class=\"fig-link\" href=\"img/{}\">CSV</a></figcaption></figure>\n",
      attr(f.png.stem().string()), attr(png), caption_html, attr(f.svg.filename().string()),
      attr(f.csv.filename().string()));
}

/// "key = value" of a case for every key in `keys`.
std::string valuesText(const SweepData& d,
                       const CaseEntry& c,
                       const std::vector<std::size_t>& keys) {
  std::string out;
  for (const std::size_t k : keys) {
    out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", d.keys[k],
                       c.values[k].is_null() ? std::string("(not set)") : sweepCell(c.values[k]));
  }
  return out;
}

/// One line of a plot against key k: a group, and the cases on it at each position of the axis
/// (nullopt: none).
struct Line {
  std::size_t group = 0;
  std::string label;
  std::vector<std::optional<std::size_t>> at;
};

/// The lines of the plots against key `k`: per group and per combination of the other varying
/// keys' values, or (more than kMaxLines of those) per group the case of lowest final rms at
/// each value. Several cases on one point (a [[case]] list may repeat values): the lowest rms.
std::vector<Line> linesFor(const SweepData& d,
                           std::size_t k,
                           const KeyAxis& axis,
                           const std::vector<std::size_t>& varying,
                           bool* envelope) {
  std::vector<std::size_t> others;
  for (const std::size_t o : varying) {
    if (o != k) others.push_back(o);
  }
  std::vector<std::string> slices;
  std::vector<std::size_t> slice_of(d.cases.size());
  for (std::size_t i = 0; i < d.cases.size(); ++i) {
    const std::string s = valuesText(d, d.cases[i], others);
    const auto it = std::find(slices.begin(), slices.end(), s);
    slice_of[i] = static_cast<std::size_t>(it - slices.begin());
    if (it == slices.end()) slices.push_back(s);
  }
  *envelope = slices.size() * d.groups.size() > kMaxLines;
  const std::size_t n_slices = *envelope ? 1 : slices.size();
  std::vector<Line> lines;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    for (std::size_t s = 0; s < n_slices; ++s) {
      Line line;
      line.group = g;
      line.label = *envelope       ? d.groups[g] + " (its best case at each value)"
                   : n_slices == 1 ? d.groups[g]
                                   : d.groups[g] + ": " + slices[s];
      line.at.assign(axis.values.size(), std::nullopt);
      for (std::size_t i = 0; i < d.cases.size(); ++i) {
        if (!*envelope && slice_of[i] != s) continue;
        const std::optional<double>& r = d.cases[i].groups[g].rms_nm;
        if (!r) continue;
        std::optional<std::size_t>& slot = line.at[axis.position(d.cases[i].values[k])];
        if (!slot || *r < *d.cases[*slot].groups[g].rms_nm) slot = i;
      }
      lines.push_back(std::move(line));
    }
  }
  return lines;
}

std::optional<double> metric(const SweepData& d, std::size_t c, std::size_t g, bool rms) {
  return rms ? d.cases[c].groups[g].rms_nm : d.cases[c].groups[g].pv_nm;
}

/// The two figures (final rms, final PV) against key k.
std::string keySection(const SweepData& d,
                       std::size_t k,
                       const std::vector<std::size_t>& varying,
                       const fs::path& img) {
  const KeyAxis axis = keyAxis(d, k);
  bool envelope = false;
  const std::vector<Line> lines = linesFor(d, k, axis, varying, &envelope);
  std::string html = fmt::format("<h3>{}</h3>\n", htmlEscaped(d.keys[k]));
  for (const bool rms : {true, false}) {
    const std::string what = rms ? "rms" : "PV";
    const std::string y_label = fmt::format("final {} [nm]", what);
    const std::string title = fmt::format("Final {} vs {}", what, d.keys[k]);
    const fs::path stem =
        img / fmt::format("key{}_{}_final_{}", k + 1, fileSafe(d.keys[k]), rms ? "rms" : "pv");
    mio::FigureFiles files;
    if (axis.numeric) {
      mio::LinePlot plot;
      plot.title = title;
      plot.x_label = axisLabel(d.keys[k]);
      plot.y_label = y_label;
      plot.width_px = 640;
      plot.height_px = 440;
      for (const Line& line : lines) {
        mio::Series s;
        s.label = line.label;
        s.style = mio::SeriesStyle::kLinePoints;
        for (std::size_t p = 0; p < axis.values.size(); ++p) {
          if (!line.at[p]) continue;
          if (const auto v = metric(d, *line.at[p], line.group, rms)) {
            s.x.push_back(axis.values[p].get<double>());
            s.y.push_back(*v);
          }
        }
        if (!s.x.empty()) plot.series.push_back(std::move(s));
      }
      mio::Series best;
      best.label = fmt::format("{} best case of each group", kStar);
      best.style = mio::SeriesStyle::kPoints;
      best.symbol = kStar;
      best.symbol_scale = 2.0;
      for (std::size_t g = 0; g < d.groups.size(); ++g) {
        if (!d.best[g]) continue;
        if (const auto v = metric(d, *d.best[g], g, rms)) {
          best.x.push_back(d.cases[*d.best[g]].values[k].get<double>());
          best.y.push_back(*v);
        }
      }
      if (!best.x.empty()) plot.series.push_back(std::move(best));
      if (plot.series.empty()) continue;
      files = mio::writeLinePlot(plot, stem);
    } else {
      mio::BarChart chart;
      chart.title = title;
      chart.x_label = axisLabel(d.keys[k]);
      chart.y_label = y_label;
      chart.width_px = 640;
      // The legend sits inside the top of the box, above the bars (a fifth of the height).
      chart.height_px =
          static_cast<int>(std::clamp<std::size_t>(200 + 110 * lines.size(), 440, 1200));
      for (std::size_t p = 0; p < axis.values.size(); ++p)
        chart.categories.push_back(axis.label(p));
      bool any = false;
      for (const Line& line : lines) {
        mio::BarSeries s;
        s.label = line.label;
        for (std::size_t p = 0; p < axis.values.size(); ++p) {
          s.values.push_back(line.at[p] ? metric(d, *line.at[p], line.group, rms) : std::nullopt);
          any = any || s.values.back().has_value();
          if (line.at[p] && line.at[p] == d.best[line.group]) {
            s.label += fmt::format(" ({} best: {})", kStar, axis.label(p));
          }
        }
        chart.series.push_back(std::move(s));
      }
      if (!any) continue;
      files = mio::writeBarChart(chart, stem);
    }
    html += figure(
        files,
        fmt::format(
            "Final {} (band-passed, in the aperture) of each group against {}{}. {} = the group's "
            "best case (lowest final rms){}.",
            what, htmlEscaped(axisLabel(d.keys[k])),
            envelope ? "; one line per group through its case of lowest final rms at each value "
                       "(too many combinations of the other keys for one line each)"
            : lines.size() > d.groups.size() ? "; one line per group and values of the other keys"
                                             : "",
            kStar, axis.numeric ? "" : ", named in the legend"));
  }
  return html;
}

/// Heat maps of each group's final rms over the grid of the two varying keys a (rows) and b.
std::string heatMapSection(const SweepData& d, std::size_t a, std::size_t b, const fs::path& img) {
  const KeyAxis ya = keyAxis(d, a), xb = keyAxis(d, b);
  std::string html = fmt::format(
      "<h2>Final rms over {} × {}</h2>\n<p>One map per group of its <b>final rms</b> [nm] (not "
      "the reduction vs BC: that is in the table below and in results.csv) over the grid of the "
      "two swept keys; the outlined cell ({}) is the group's best case (lowest final rms); grey "
      "n/a = no case with these values. Colours are per map.</p>\n",
      htmlEscaped(d.keys[a]), htmlEscaped(d.keys[b]), kStar);
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    mio::HeatMap map;
    map.title = fmt::format("{}: final rms", d.groups[g]);
    map.x_label = axisLabel(d.keys[b]);
    map.y_label = axisLabel(d.keys[a]);
    map.value_label = "final rms [nm]";
    map.width_px = 640;
    map.height_px = 440;
    for (std::size_t i = 0; i < xb.values.size(); ++i) map.x_categories.push_back(xb.label(i));
    for (std::size_t i = 0; i < ya.values.size(); ++i) map.y_categories.push_back(ya.label(i));
    map.values.assign(xb.values.size() * ya.values.size(), std::nullopt);
    for (const CaseEntry& c : d.cases) {
      const std::optional<double>& r = c.groups[g].rms_nm;
      if (!r) continue;
      std::optional<double>& cell =
          map.values[ya.position(c.values[a]) * xb.values.size() + xb.position(c.values[b])];
      if (!cell || *r < *cell) cell = r;
    }
    if (!d.best[g]) continue;
    const CaseEntry& best = d.cases[*d.best[g]];
    map.marked.emplace_back(xb.position(best.values[b]), ya.position(best.values[a]));
    const mio::FigureFiles files = mio::writeHeatMap(
        map, img / fmt::format("heatmap{}_{}_final_rms", g + 1, fileSafe(d.groups[g])));
    html += figure(
        files,
        fmt::format(
            "Group {}: final rms [nm] per case over {} (rows) × {} (columns); outlined: its best "
            "case {} ({}). The CSV holds the grid.",
            htmlEscaped(d.groups[g]), htmlEscaped(axisLabel(d.keys[a])),
            htmlEscaped(axisLabel(d.keys[b])), htmlEscaped(best.id),
            htmlEscaped(valuesText(d, best, {a, b}))));
  }
  return html;
}

std::string bestTable(const SweepData& d) {
  std::string h = "<table class=\"best\"><tr><th>group</th><th>best case</th>";
  for (const std::string& k : d.keys) h += fmt::format("<th>{}</th>", htmlEscaped(axisLabel(k)));
  h += "<th>final PV nm</th><th>final rms nm</th></tr>\n";
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    h += fmt::format("<tr class=\"best-case\"><td class=l>{}</td>", htmlEscaped(d.groups[g]));
    if (!d.best[g]) {
      h += fmt::format("<td colspan={}>no case has a final rms</td></tr>\n", d.keys.size() + 3);
      continue;
    }
    const CaseEntry& c = d.cases[*d.best[g]];
    h += fmt::format("<td class=l><a href=\"#case-{}\">{}</a> {}</td>", attr(c.id),
                     htmlEscaped(c.id), kStar);
    for (const json& v : c.values) h += fmt::format("<td>{}</td>", htmlEscaped(sweepCell(v)));
    h +=
        fmt::format("<td>{}</td><td>{}</td></tr>\n", nm(c.groups[g].pv_nm), nm(c.groups[g].rms_nm));
  }
  return h + "</table>\n";
}

std::string casesTable(const SweepData& d) {
  std::string h = "<table class=\"cases\"><tr><th rowspan=2>case</th>";
  for (const std::string& k : d.keys)
    h += fmt::format("<th rowspan=2>{}</th>", htmlEscaped(axisLabel(k)));
  for (const std::string& g : d.groups) h += fmt::format("<th colspan=2>{}</th>", htmlEscaped(g));
  h += "</tr>\n<tr>";
  for (std::size_t g = 0; g < d.groups.size(); ++g)
    h += "<th>final PV nm</th><th>final rms nm</th>";
  h += "</tr>\n";
  for (std::size_t i = 0; i < d.cases.size(); ++i) {
    const CaseEntry& c = d.cases[i];
    h += fmt::format("<tr class=\"case\" id=\"case-{}\"><td class=\"l id\">{}</td>", attr(c.id),
                     htmlEscaped(c.id));
    for (const json& v : c.values) h += fmt::format("<td>{}</td>", htmlEscaped(sweepCell(v)));
    for (std::size_t g = 0; g < d.groups.size(); ++g) {
      const bool best = d.best[g] == i;
      const std::string cls =
          best ? fmt::format(" class=\"best\" title=\"best case of {} (lowest final rms)\"",
                             attr(d.groups[g]))
               : std::string();
      h += fmt::format("<td{}>{}</td><td{}>{}{}</td>", cls, nm(c.groups[g].pv_nm), cls,
                       nm(c.groups[g].rms_nm), best ? std::string(" ") + kStar : std::string());
    }
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::string inputsSection(const SweepSpec& spec, const SweepTable& table, const SweepData& d) {
  std::string revisions;
  for (const auto& [rev, n] : table.case_revisions) {
    revisions += fmt::format("{}{} ({} case{})", revisions.empty() ? "" : ", ",
                             htmlEscaped(rev.empty() ? std::string("not recorded") : rev), n,
                             n == 1 ? "" : "s");
  }
  std::string h = "<h2>Inputs</h2>\n<table class=\"inputs\">";
  const auto row = [&h](const std::string& name, const std::string& value_html) {
    h += fmt::format("<tr><th>{}</th><td class=l>{}</td></tr>\n", name, value_html);
  };
  row("sweep file", htmlEscaped(spec.path));
  row("base config", htmlEscaped(spec.base_path));
  row("fidelity", spec.quick ? "quick (--quick)" : "default");
  row("swept keys", htmlEscaped([&] {
        std::string k;
        for (const std::string& key : spec.keys) k += (k.empty() ? "" : ", ") + key;
        return k;
      }()));
  row("cases × groups", fmt::format("{} × {}", d.cases.size(), d.groups.size()));
  row("git revision of the cases", revisions.empty() ? std::string("–") : revisions);
  row("git revision of this page", htmlEscaped(std::string(kGitRevision)));
  h += "</table>\n";
  h += fmt::format("<details open><summary>sweep file {}</summary><pre>{}</pre></details>\n",
                   htmlEscaped(spec.path), htmlEscaped(spec.sweep_text));
  h += fmt::format("<details><summary>base config {}</summary><pre>{}</pre></details>\n",
                   htmlEscaped(spec.base_path), htmlEscaped(spec.base_text));
  return h;
}

}  // namespace

std::string sweepKeyUnit(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> k{
      {"_mm_per_s", "mm/s"}, {"_mm_per_min", "mm/min"},
      {"_m_per_s", "m/s"},   {"_mm", "mm"},
      {"_um", "µm"},         {"_nm", "nm"},
      {"_m", "m"},           {"_deg", "°"},
      {"_mrad", "mrad"},     {"_urad", "µrad"},
      {"_rad", "rad"},       {"_rpm", "rpm"},
      {"_s", "s"},           {"_min", "min"},
      {"_kpa", "kPa"},       {"_mpa", "MPa"},
      {"_pa", "Pa"},         {"_n", "N"},
      {"_hz", "Hz"},         {"_percent", "%"}};
  for (const auto& [suffix, unit] : k) {
    if (key.size() > suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return unit;
    }
  }
  return "";
}

fs::path writeSweepReport(const SweepSpec& spec, const SweepTable& table, const fs::path& dir) {
  const SweepData d = collect(spec, table);
  const fs::path report = dir / "report", img = report / "img";
  fs::create_directories(img);
  std::vector<std::size_t> varying, fixed;
  for (std::size_t k = 0; k < d.keys.size(); ++k) {
    (keyAxis(d, k).values.size() > 1 ? varying : fixed).push_back(k);
  }

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << fmt::format("<title>smoothsim sweep — {}</title>",
                   htmlEscaped(fs::path(spec.path).filename().string()))
    << "<style>body{font-family:sans-serif;margin:2em;max-width:1400px}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #999;padding:3px 8px;"
       "text-align:right}th{background:#eee}td.l,th.l{text-align:left}td.id{white-space:nowrap}"
       "td.best{font-weight:bold;background:#fff3c4}"
       "figure{display:inline-block;margin:0.5em;vertical-align:top;max-width:580px}"
       "figure img{max-width:100%}figcaption{font-size:0.85em}"
       "pre{background:#f6f6f6;padding:0.5em;overflow-x:auto}</style></head><body>\n";
  h << fmt::format("<h1>smoothsim sweep — {}</h1>\n", htmlEscaped(spec.path));
  h << fmt::format(
      "<p>{} cases of {} × {} groups ({}); fidelity <b>{}</b>. PV and rms [nm] as in "
      "summary.json: over the aperture after piston/tilt removal and the 1–10 mm FFT band-pass. "
      "Every value on this page comes from the stored case records (cases/*.json, as "
      "results.csv): a resumed, sharded or MPI run writes the same page.</p>\n",
      d.cases.size(), htmlEscaped(spec.base_path), d.groups.size(), htmlEscaped([&] {
        std::string g;
        for (const std::string& name : d.groups) g += (g.empty() ? "" : ", ") + name;
        return g;
      }()),
      spec.quick ? "quick" : "default");
  h << fmt::format(
      "<h2>Best case of each group</h2>\n<p><b>Criterion</b>: the best case of a group is the "
      "case with the lowest final rms of that group (ties: the lower case index); it is marked "
      "{} in the figures and the tables.</p>\n",
      kStar);
  h << bestTable(d);

  if (varying.size() == 2) {
    h << heatMapSection(d, varying[0], varying[1], img);
  } else if (varying.size() > 2) {
    h << fmt::format("<p>{} keys vary: no heat map (drawn for a sweep of two keys).</p>\n",
                     varying.size());
  }
  h << "<h2>Final rms and PV against each swept key</h2>\n";
  for (const std::size_t k : fixed) {
    h << fmt::format("<p>{} has one value in every case ({}): no plot.</p>\n",
                     htmlEscaped(d.keys[k]), htmlEscaped(keyAxis(d, k).label(0)));
  }
  for (const std::size_t k : varying) h << keySection(d, k, varying, img);

  h << "<h2>All cases</h2>\n<p>Final PV and rms [nm] per case and group; " << kStar
    << " (highlighted) = the group's best case. Every column of every case (initial PV/rms, "
       "reductions vs BC, e_n rms, calibration RMSE): ../results.csv and ../results.h5.</p>\n";
  h << casesTable(d);
  h << inputsSection(spec, table, d);
  h << renderCheckScript() << "</body></html>\n";

  const fs::path page = report / "index.html";
  smoothsim::io::writeTextAtomically(page, h.str());
  return page;
}

}  // namespace smoothsim::experiments

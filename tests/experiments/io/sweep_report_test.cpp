// The sweep's report page (experiments/io/sweep_report.hpp) from synthetic records of a 1-key
// and a 2-key sweep: the files, the table rows, the best-case mark, the heat map's grid, the
// escaping, and that every <img src> and figure link of index.html is a file beside it.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "experiments/io/sweep_report.hpp"
#include "experiments/io/sweep_store.hpp"
#include "experiments/lib/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using smoothsim::experiments::SweepSpec;
using smoothsim::experiments::SweepTable;

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) {
    dir = fs::temp_directory_path() / std::string("smoothsim_sweep_report_test_")
                                          .append(name)
                                          .append("_")
                                          .append(std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size()))
    ++n;
  return n;
}

/// The id of synthetic case i.
std::string fmt_id(std::size_t i) {
  const std::string n = std::to_string(i);
  return std::string("c000").append(n).append("-0000000").append(n);
}

/// A spec with the given keys (paths and texts as a sweep would hold them).
SweepSpec spec(const std::vector<std::string>& keys) {
  SweepSpec s;
  s.path = "sweeps/s&weep.toml";
  s.base_path = "sweeps/exp3.toml";
  s.sweep_text = "[sweep]\nbase = \"exp3.toml\"  # <script>alert(1)</script>\n";
  s.base_text = "[experiment]\nid = \"III\"\n";
  s.quick = true;
  s.keys = keys;
  return s;
}

/// One case of the table: its values and per group (name, final PV, final rms) [nm].
struct CaseRow {
  std::vector<json> values;
  std::vector<std::tuple<std::string, double, double>> groups;
};

SweepTable table(const SweepSpec& s, const std::vector<CaseRow>& cases) {
  SweepTable t;
  t.columns = {"case_id", "case_index"};
  t.columns.insert(t.columns.end(), s.keys.begin(), s.keys.end());
  const auto& g = smoothsim::experiments::sweepGroupColumns();
  t.columns.insert(t.columns.end(), g.begin(), g.end());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (const auto& [name, pv, rms] : cases[i].groups) {
      std::vector<json> row{json(fmt_id(i)), json(i)};
      row.insert(row.end(), cases[i].values.begin(), cases[i].values.end());
      for (const std::string& col : g) {
        if (col == "group")
          row.emplace_back(name);
        else if (col == "final_pv_nm")
          row.emplace_back(pv);
        else if (col == "final_rms_nm")
          row.emplace_back(rms);
        else if (col == "time_s")
          row.emplace_back(1.0 + static_cast<double>(i));
        else
          row.emplace_back(nullptr);
      }
      t.rows.push_back(std::move(row));
    }
  }
  t.case_revisions[""] = cases.size();
  return t;
}

/// What every page must satisfy: each <img src> and each figure link a non-empty file under
/// report/ (relative, no network), the render check present. Returns the number of images.
std::size_t checkLinks(const fs::path& report, const std::string& page) {
  std::size_t images = 0;
  const std::regex src(R"re(<img [^>]*src="([^"]+)")re"),
      href(R"re(class="fig-link" href="([^"]+)")re");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), src); it != std::sregex_iterator();
       ++it) {
    const std::string s = (*it)[1];
    INFO(s);
    CHECK(s.rfind("img/", 0) == 0);
    CHECK(fs::exists(report / s));
    CHECK((fs::exists(report / s) && fs::file_size(report / s) > 100));
    ++images;
  }
  for (auto it = std::sregex_iterator(page.begin(), page.end(), href); it != std::sregex_iterator();
       ++it) {
    const std::string s = (*it)[1];
    INFO(s);
    CHECK((fs::exists(report / s) && fs::file_size(report / s) > 0));
  }
  CHECK(page.find("http://") == std::string::npos);
  CHECK(page.find("https://") == std::string::npos);
  CHECK(page.find("data-render") != std::string::npos);
  return images;
}

/// The <table class="cases"> of the page.
std::string casesTable(const std::string& page) {
  const std::size_t start = page.find("<table class=\"cases\">");
  REQUIRE(start != std::string::npos);
  return page.substr(start, page.find("</table>", start) - start);
}

/// The row of case `id` in the cases table.
std::string caseRow(const std::string& cases, const std::string& id) {
  const std::size_t start = cases.find("id=\"case-" + id + "\"");
  REQUIRE(start != std::string::npos);
  return cases.substr(start, cases.find("</tr>", start) - start);
}

}  // namespace

TEST_CASE("Sweep report of a 1-key sweep: line plots, the table, the best case marked",
          "[sweep][report]") {
  Scratch s("one_key");
  const SweepSpec sp = spec({"tool.pad_diameter_mm"});
  // BC is best at 24 mm (case 1), CILM at 30 mm (case 2).
  const SweepTable t = table(sp, {{{json(20)}, {{"BC", 300.0, 30.0}, {"CILM", 200.0, 20.0}}},
                                  {{json(24)}, {{"BC", 250.0, 25.0}, {"CILM", 190.0, 19.0}}},
                                  {{json(30)}, {{"BC", 260.0, 26.5}, {"CILM", 150.0, 15.0}}}});
  const fs::path page_path = smoothsim::experiments::writeSweepReport(sp, t, s.dir);
  const fs::path report = s.dir / "report";
  REQUIRE(page_path == report / "index.html");
  const std::string page = readText(page_path);

  // Figures: rms and PV against the key, each PNG + SVG + CSV, no heat map for one key.
  for (const char* stat : {"rms", "pv"}) {
    for (const char* ext : {".png", ".svg", ".csv"}) {
      const fs::path f =
          report / "img" / (std::string("key1_tool.pad_diameter_mm_final_") + stat + ext);
      INFO(f);
      CHECK(fs::exists(f));
    }
  }
  CHECK(checkLinks(report, page) == 2);
  CHECK(page.find("heatmap") == std::string::npos);
  // The axis carries the key's unit; the plotted values (one line per group + the best marks).
  const std::string csv = readText(report / "img" / "key1_tool.pad_diameter_mm_final_rms.csv");
  CHECK(csv.rfind("series,tool.pad_diameter_mm [mm],final rms [nm]\n", 0) == 0);
  CHECK(csv.find("BC,24,25\n") != std::string::npos);
  CHECK(csv.find("CILM,30,15\n") != std::string::npos);
  CHECK(csv.find("★ best case of each group,24,25\n") != std::string::npos);
  CHECK(csv.find("★ best case of each group,30,15\n") != std::string::npos);

  // The table: one row per case, the key's value, PV/rms per group; the best cells marked.
  const std::string cases = casesTable(page);
  CHECK(count(cases, "<tr class=\"case\"") == 3);
  CHECK(count(cases, "★") == 2);
  const std::string row1 = caseRow(cases, fmt_id(1));
  CHECK(row1.find("<td>24</td>") != std::string::npos);
  CHECK(row1.find("250.000</td><td class=\"best\"") != std::string::npos);
  CHECK(row1.find("25.000 ★</td>") != std::string::npos);
  CHECK(row1.find("190.000") != std::string::npos);
  const std::string row2 = caseRow(cases, fmt_id(2));
  CHECK(row2.find("15.000 ★</td>") != std::string::npos);
  CHECK(caseRow(cases, fmt_id(0)).find("★") == std::string::npos);
  // The criterion is stated; the best-case table names both.
  CHECK(page.find("lowest final rms") != std::string::npos);
  CHECK(count(page, "<tr class=\"best-case\">") == 2);
  // Inputs, escaped.
  CHECK(page.find("sweeps/s&amp;weep.toml") != std::string::npos);
  CHECK(page.find("&lt;script&gt;alert(1)&lt;/script&gt;") != std::string::npos);
  CHECK(page.find("<script>alert") == std::string::npos);
  CHECK(page.find("sweeps/exp3.toml") != std::string::npos);
  CHECK(page.find("git revision") != std::string::npos);
  // No timing on the page (a resumed run has other times): the same table gives the same page.
  SweepTable later = t;
  for (auto& row : later.rows) row.back() = json(99.0);  // time_s
  smoothsim::experiments::writeSweepReport(sp, later, s.dir);
  CHECK(readText(page_path) == page);
}

TEST_CASE("Sweep report of a 2-key sweep: a heat map per group, bars for a text key",
          "[sweep][report]") {
  Scratch s("two_keys");
  const SweepSpec sp = spec({"tool.pad_diameter_mm", "group.CILM.method", "calibration.poses"});
  const SweepTable t =
      table(sp, {{{json(24), json("CILM"), json(40)}, {{"BC", 300.0, 30.0}, {"CILM", 200.0, 20.0}}},
                 {{json(24), json("LM"), json(40)}, {{"BC", 301.0, 30.5}, {"CILM", 210.0, 21.0}}},
                 {{json(30), json("CILM"), json(40)}, {{"BC", 280.0, 28.0}, {"CILM", 180.0, 18.0}}},
                 {{json(30), json("LM"), json(40)}, {{"BC", 290.0, 29.0}, {"CILM", 185.0, 18.5}}}});
  const fs::path page_path = smoothsim::experiments::writeSweepReport(sp, t, s.dir);
  const fs::path report = s.dir / "report";
  const std::string page = readText(page_path);

  // 2 varying keys x (rms, PV) + one heat map per group; the fixed key has no plot.
  CHECK(checkLinks(report, page) == 2 * 2 + 2);
  CHECK(page.find("calibration.poses has one value in every case (40): no plot") !=
        std::string::npos);
  for (const char* f :
       {"key1_tool.pad_diameter_mm_final_rms.png", "key2_group.CILM.method_final_pv.svg",
        "key2_group.CILM.method_final_rms.csv", "heatmap1_BC_final_rms.png",
        "heatmap1_BC_final_rms.svg", "heatmap2_CILM_final_rms.csv"}) {
    INFO(f);
    CHECK(fs::exists(report / "img" / f));
  }
  // The heat map's grid: rows = the first key (24, 30), columns = the second (CILM, LM).
  CHECK(readText(report / "img" / "heatmap2_CILM_final_rms.csv") ==
        "tool.pad_diameter_mm [mm] \\ group.CILM.method: final rms [nm],CILM,LM\n"
        "24,20,21\n"
        "30,18,18.5\n");
  // Plots against the pad diameter: one line per group and method; the text key as bars.
  const std::string rms = readText(report / "img" / "key1_tool.pad_diameter_mm_final_rms.csv");
  CHECK(rms.find("CILM: group.CILM.method = LM,30,18.5\n") != std::string::npos);
  CHECK(rms.find("★ best case of each group,30,18\n") != std::string::npos);
  const std::string bars = readText(report / "img" / "key2_group.CILM.method_final_rms.csv");
  CHECK(bars.rfind("group.CILM.method,", 0) == 0);
  CHECK(bars.find("(★ best: CILM)") != std::string::npos);

  const std::string cases = casesTable(page);
  CHECK(count(cases, "<tr class=\"case\"") == 4);
  CHECK(count(cases, "★") == 2);
  const std::string best = caseRow(cases, fmt_id(2));  // both groups' best: 30 mm, CILM
  CHECK(best.find("<td>30</td><td>CILM</td><td>40</td>") != std::string::npos);
  CHECK(count(best, "class=\"best\"") == 4);
}

TEST_CASE("Sweep key units come from the key's name", "[sweep][report]") {
  using smoothsim::experiments::sweepKeyUnit;
  CHECK(sweepKeyUnit("tool.pad_diameter_mm") == "mm");
  CHECK(sweepKeyUnit("process.feed_mm_per_s") == "mm/s");
  CHECK(sweepKeyUnit("tool.tilt_urad") == "µrad");
  CHECK(sweepKeyUnit("calibration.seed").empty());
  CHECK(sweepKeyUnit("group.CILM.method").empty());
  CHECK(sweepKeyUnit("process.passes").empty());
}

TEST_CASE("Sweep report: many combinations give one line per group, one case gives no figure",
          "[sweep][report]") {
  Scratch s("envelope");
  // 3 pitches x 5 pad diameters x 2 groups: 10 lines against the pitch, beyond the 8 of a plot.
  SweepSpec sp = spec({"process.pitch_mm", "tool.pad_diameter_mm"});
  std::vector<CaseRow> rows;
  for (const double pitch : {4.0, 5.0, 6.0}) {
    for (const double pad : {20.0, 22.0, 24.0, 26.0, 28.0}) {
      rows.push_back(
          {{json(pitch), json(pad)},
           {{"BC", 200.0 + pad, 40.0 - pad / 2 + pitch}, {"CILM", 150.0, 30.0 - pad / 4 + pitch}}});
    }
  }
  const fs::path page_path = smoothsim::experiments::writeSweepReport(sp, table(sp, rows), s.dir);
  const std::string page = readText(page_path);
  CHECK(checkLinks(s.dir / "report", page) == 2 * 2 + 2);
  CHECK(count(casesTable(page), "<tr class=\"case\"") == 15);
  // Against the pitch: per group its lowest rms at each pitch (pad 28), 3 points per group.
  const std::string csv =
      readText(s.dir / "report" / "img" / "key1_process.pitch_mm_final_rms.csv");
  CHECK(count(csv, "BC (its best case at each value),") == 3);
  CHECK(csv.find("BC (its best case at each value),4,30\n") != std::string::npos);
  CHECK(csv.find("★ best case of each group,4,30\n") != std::string::npos);
  CHECK(page.find("its case of lowest final rms at each value") != std::string::npos);
  // Against the pad diameter: 3 pitches x 2 groups = 6 lines, one per group and pitch.
  const std::string pad =
      readText(s.dir / "report" / "img" / "key2_tool.pad_diameter_mm_final_rms.csv");
  CHECK(count(pad, "CILM: process.pitch_mm = 5,") == 5);

  Scratch one("one_case");
  const SweepSpec single = spec({"tool.pad_diameter_mm"});
  const std::string page1 = readText(smoothsim::experiments::writeSweepReport(
      single, table(single, {{{json(24)}, {{"BC", 250.0, 25.0}}}}), one.dir));
  CHECK(checkLinks(one.dir / "report", page1) == 0);
  CHECK(page1.find("tool.pad_diameter_mm has one value in every case (24): no plot") !=
        std::string::npos);
  CHECK(count(casesTable(page1), "★") == 1);
}

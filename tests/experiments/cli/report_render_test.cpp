// The experiment report renders in headless Chromium (issue 8): Experiment III at --quick through
// the real `smoothsim` binary, then Chromium (Debian's `chromium`) loads report/index.html from
// disk with the network off.
//   1. --dump-dom after load: the page's own render check (data-render on <body>) must say that
//      every image decoded (at least 8) and that the tables are there (at least 3);
//   2. the figure files (issue 20): the page's own link check (data-links on <body>) says every
//      SVG link loaded as an image in Chromium (at least 5); every figure link (SVG, CSV, HDF5)
//      resolves to a non-empty file; every SVG parses as XML (python3) and names its title and
//      axis labels; the PV/rms bar CSVs hold summary.json's values and the PSD CSVs the PSDs of
//      experiments.h5, to 1e-12 relative (an empty cell exactly where the paper gives none);
//   3. --screenshot: the PNG has the window size, is not blank (≥ 5 % non-white pixels) and shows
//      the colour maps (≥ 0.5 % saturated pixels).
// Exit code 77 (ctest SKIP_RETURN_CODE) when chromium is not installed; run.sh installs it.
//   report_render_test SMOOTHSIM_BINARY CONFIG_DIR

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

namespace fs = std::filesystem;

int fail(const std::string& why) {
  std::fprintf(stderr, "report_render_test: FAILED: %s\n", why.c_str());
  return 1;
}

int run(const std::string& command) {
  std::fprintf(stderr, "+ %s\n", command.c_str());
  return std::system(command.c_str());
}

std::string shellQuoted(const fs::path& p) {
  std::string q(1, '\'');  // appended, not "'" + …: GCC 12 -Wrestrict misfires on that
  q += p.string();
  q += '\'';
  return q;
}
std::string shellQuoted(const std::string& s) { return shellQuoted(fs::path(s)); }

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Rows of a CSV without quoted fields (the report's group names have no comma), header first.
std::vector<std::vector<std::string>> csvRows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(readText(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
      row.push_back(line.substr(start, comma - start));
    }
    row.push_back(line.substr(start));
    rows.push_back(row);
  }
  return rows;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

/// A 1-D dataset of doubles from the HDF5 file (empty if missing).
std::vector<double> readH5(const fs::path& file, const std::string& name) {
  std::vector<double> v;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return v;
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t space = H5Dget_space(d);
    v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) v.clear();
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);
  return v;
}

/// Issue 20's checks of the files behind the figures ("" = passed, else why not).
std::string checkFigureFiles(const fs::path& out, const std::string& dom_text) {
  std::smatch m;
  if (!std::regex_search(dom_text, m, std::regex(R"re(data-links="svg=(\d+)/(\d+) links=(\d+)")re"))) {
    return "the page's link check did not run (no data-links on <body>)";
  }
  const int svg_ok = std::stoi(m[1]), svgs = std::stoi(m[2]);
  std::fprintf(stderr, "report_render_test: %d/%d SVG links loaded, %s links\n", svg_ok, svgs,
               m[3].str().c_str());
  if (svgs < 5 || svg_ok != svgs) return "not every SVG link loaded in Chromium, or fewer than 5";

  const fs::path report = out / "report";
  const std::string page = readText(report / "index.html");
  const std::regex link(R"re(class="fig-link" href="([^"]+)")re");
  std::set<std::string> hrefs;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator(); ++it) {
    hrefs.insert((*it)[1]);
  }
  int csvs = 0;
  for (const std::string& href : hrefs) {
    const fs::path file = report / href;
    if (!fs::exists(file) || fs::file_size(file) == 0) return "link " + href + " does not resolve";
    if (file.extension() == ".csv") ++csvs;
    if (file.extension() != ".svg") continue;
    if (run("python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' " +
            shellQuoted(file)) != 0) {
      return file.string() + " does not parse as XML";
    }
    if (!std::regex_search(readText(file), std::regex(R"(<title>[^<]+</title>\s*<desc>x: .*; y: .+</desc>)"))) {
      return file.string() + " names no title and axis labels";
    }
  }
  if (csvs != svgs) return "not every figure links a CSV beside its SVG";

  // The bar charts against summary.json, the PSD curves against experiments.h5.
  const nlohmann::json summary = nlohmann::json::parse(readText(out / "summary.json"));
  for (const nlohmann::json& e : summary["experiments"]) {
    const std::string id = e["id"];
    for (const char* key : {"final_pv_nm", "final_rms_nm"}) {
      const fs::path csv = report / "img" /
          ("exp" + id + (std::string(key) == "final_pv_nm" ? "_bars_pv.csv" : "_bars_rms.csv"));
      const auto rows = csvRows(csv);
      if (rows.size() != e["groups"].size() + 1) return csv.string() + ": not one row per group";
      for (std::size_t g = 0; g < e["groups"].size(); ++g) {
        const nlohmann::json& group = e["groups"][g];
        const std::vector<std::string>& row = rows[g + 1];
        const nlohmann::json& paper = group["paper"][key];
        if (row.size() != 3 || row[0] != group["name"].get<std::string>() ||
            !close(std::stod(row[1]), group[key].get<double>()) ||
            (paper.is_number() ? row[2].empty() || !close(std::stod(row[2]), paper.get<double>())
                               : !row[2].empty())) {
          return csv.string() + ": row of group " + group["name"].get<std::string>() +
                 " differs from summary.json";
        }
      }
    }
    for (const char* stage : {"initial", "final"}) {
      const fs::path csv = report / "img" / ("exp" + id + "_psd_" + stage + ".csv");
      const auto rows = csvRows(csv);
      std::size_t row = 1;
      for (const nlohmann::json& group : e["groups"]) {
        const std::string g = "/exp_" + id + "/" + group["name"].get<std::string>() + "/psd_" + stage;
        const std::vector<double> f = readH5(out / "experiments.h5", g + "/frequency_cpm");
        const std::vector<double> p = readH5(out / "experiments.h5", g + "/psd_m2m");
        if (f.empty() || f.size() != p.size()) return "experiments.h5 has no " + g;
        for (std::size_t i = 1; i < f.size(); ++i) {  // f = 0 is not on a log axis
          if (!(p[i] * 1e21 > 1e-12)) continue;      // outside the pass band: not plotted
          if (row >= rows.size() || rows[row][0] != group["name"].get<std::string>() ||
              !close(std::stod(rows[row][1]), f[i] * 1e-3) ||
              !close(std::stod(rows[row][2]), p[i] * 1e21)) {
            return csv.string() + ": row " + std::to_string(row) + " differs from " + g;
          }
          ++row;
        }
      }
      if (row != rows.size()) return csv.string() + ": more rows than experiments.h5 has";
    }
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return fail("usage: report_render_test SMOOTHSIM_BINARY CONFIG_DIR");
  if (run("command -v chromium >/dev/null 2>&1") != 0) {
    std::fprintf(stderr, "report_render_test: SKIPPED: chromium is not installed "
                         "(apt-get install chromium; ./run.sh test installs it)\n");
    return 77;
  }
  const fs::path out = fs::temp_directory_path() / "smoothsim_report_render_test";
  fs::remove_all(out);
  fs::create_directories(out);
  if (run(shellQuoted(std::string(argv[1])) + " experiment run III --quick --quiet --configs " + shellQuoted(std::string(argv[2])) +
          " --force --out " + shellQuoted(out) + " > " + shellQuoted(out / "run.log")) != 0) {
    return fail("smoothsim experiment run III --quick failed (see " + (out / "run.log").string() + ")");
  }
  const fs::path page = out / "report" / "index.html";
  if (!fs::exists(page)) return fail("no " + page.string());

  // A private profile directory: no state from earlier runs, nothing written to $HOME.
  const std::string chromium =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--no-first-run --user-data-dir=" + shellQuoted(out / "profile") +
      " --virtual-time-budget=10000 --window-size=1280,2400 ";
  const fs::path dom = out / "dom.html";
  if (run(chromium + "--dump-dom " + shellQuoted("file://" + page.string()) + " > " + shellQuoted(dom) +
          " 2> " + shellQuoted(out / "chromium_dom.log")) != 0) {
    return fail("chromium --dump-dom failed (see " + (out / "chromium_dom.log").string() + ")");
  }
  std::ifstream in(dom);
  std::stringstream text;
  text << in.rdbuf();
  std::smatch m;
  const std::string dom_text = text.str();
  if (!std::regex_search(dom_text, m, std::regex(R"(data-render="images=(\d+)/(\d+) tables=(\d+)\")"))) {
    return fail("the page's render check did not run (no data-render on <body> in " + dom.string() + ")");
  }
  const int decoded = std::stoi(m[1]), images = std::stoi(m[2]), tables = std::stoi(m[3]);
  std::fprintf(stderr, "report_render_test: %d/%d images decoded, %d tables\n", decoded, images, tables);
  if (images < 8 || decoded != images) return fail("not every image decoded, or fewer than 8");
  if (tables < 3) return fail("fewer than 3 tables in the page");
  if (const std::string why = checkFigureFiles(out, dom_text); !why.empty()) return fail(why);

  const fs::path shot = out / "screenshot.png";
  if (run(chromium + "--screenshot=" + shellQuoted(shot) + " " + shellQuoted("file://" + page.string()) +
          " 2> " + shellQuoted(out / "chromium_shot.log")) != 0 || !fs::exists(shot)) {
    return fail("chromium --screenshot failed (see " + (out / "chromium_shot.log").string() + ")");
  }
  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_COLOR);
  if (img.empty()) return fail("cannot read " + shot.string());
  if (img.cols != 1280 || img.rows != 2400) {
    return fail("screenshot is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                ", expected 1280x2400");
  }
  cv::Mat gray, hsv;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
  const double pixels = static_cast<double>(img.total());
  const double ink = cv::countNonZero(gray < 240) / pixels;
  cv::Mat saturation;
  cv::extractChannel(hsv, saturation, 1);
  const double colour = cv::countNonZero(saturation > 80) / pixels;
  std::fprintf(stderr, "report_render_test: screenshot %s: %.1f %% non-white, %.2f %% saturated\n",
               shot.string().c_str(), 100 * ink, 100 * colour);
  if (ink < 0.05) return fail("the screenshot is nearly blank");
  if (colour < 0.005) return fail("no colour maps visible in the screenshot");
  std::fprintf(stderr, "report_render_test: passed\n");
  return 0;
}

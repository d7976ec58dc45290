// The sweep report page (experiments/io/sweep_report.hpp) renders in headless Chromium: a tiny
// real sweep through the `smoothsim` binary (Exp III --quick, 3 [[case]]s over pad diameter ×
// pitch, one of the 2 × 2 grid missing so a heat map cell is n/a; 40 calibration poses), then
//   1. every <img src> of report/index.html is a relative path to a PNG beside the page that
//      OpenCV decodes, and every figure link (SVG, CSV) is a non-empty file;
//   2. Chromium (network off) loads the page from disk: the page's render check (data-render on
//      <body>) says every image decoded (rms + PV for 2 keys, a heat map per group: 6) and the
//      tables are there (best cases, all cases, inputs), its link check (data-links) that every
//      SVG loaded as an image;
//   3. --screenshot: not blank, the heat maps' colours visible;
//   4. resume: one case file removed, the rerun computes that case again and writes the same
//      page and the same figure CSVs and PNGs, byte for byte (the report is built from the stored
//      records only; no timing on it);
//   5. a job array: `--shard 0/2` and `1/2` write no report, `--assemble` then writes the same.
// Exit code 77 (ctest SKIP_RETURN_CODE) when chromium is not installed; run.sh installs it.
//   sweep_report_render_test SMOOTHSIM_BINARY CONFIG_DIR

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

namespace fs = std::filesystem;

int fail(const std::string& why) {
  std::fprintf(stderr, "sweep_report_render_test: FAILED: %s\n", why.c_str());
  return 1;
}

int run(const std::string& command) {
  std::fprintf(stderr, "+ %s\n", command.c_str());
  return std::system(command.c_str());
}

std::string shellQuoted(const fs::path& p) {
  std::string q(1, '\'');
  q += p.string();
  q += '\'';
  return q;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

/// Every file of report/ (name → content).
std::map<std::string, std::string> reportFiles(const fs::path& report) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(report)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), report).string()] = readText(e.path());
  }
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return fail("usage: sweep_report_render_test SMOOTHSIM_BINARY CONFIG_DIR");
  if (run("command -v chromium >/dev/null 2>&1") != 0) {
    std::fprintf(stderr,
                 "sweep_report_render_test: SKIPPED: chromium is not installed "
                 "(apt-get install chromium; ./run.sh test installs it)\n");
    return 77;
  }
  const fs::path work =
      fs::temp_directory_path() /
      std::string("smoothsim_sweep_report_render_").append(std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path sweep = work / "sweep.toml", out = work / "out";
  std::ofstream(sweep) << "[sweep]\nbase = \"" << argv[2] << "/exp3.toml\"\n"
                       << "groups = [\"BC\", \"CILM\"]\n"
                       << "[[case]]\n\"tool.pad_diameter_mm\" = 24\n\"process.pitch_mm\" = 6\n"
                       << "\"calibration.poses\" = 40\n"
                       << "[[case]]\n\"tool.pad_diameter_mm\" = 30\n\"process.pitch_mm\" = 6\n"
                       << "\"calibration.poses\" = 40\n"
                       << "[[case]]\n\"tool.pad_diameter_mm\" = 30\n\"process.pitch_mm\" = 7.5\n"
                       << "\"calibration.poses\" = 40\n";
  const std::string sweep_cmd = shellQuoted(fs::path(argv[1])) +
                                " sweep --quick --quiet --config " + shellQuoted(sweep) +
                                " --out " + shellQuoted(out);
  if (run(sweep_cmd + " > " + shellQuoted(work / "run.log") + " 2>&1") != 0) {
    return fail("smoothsim sweep failed (see " + (work / "run.log").string() + ")");
  }
  const fs::path report = out / "report", page = report / "index.html";
  if (!fs::exists(page)) return fail("no " + page.string());
  const std::string html = readText(page);

  // 1. The files behind the page.
  const std::vector<std::string> srcs = matches(html, R"re(<img [^>]*src="([^"]+)")re");
  for (const std::string& src : srcs) {
    if (src.rfind("img/", 0) != 0 || src.find("..") != std::string::npos) {
      return fail("image source " + src + " is not a relative path into img/");
    }
    const cv::Mat png = cv::imread((report / src).string(), cv::IMREAD_COLOR);
    if (png.empty() || png.cols < 200 || png.rows < 150) return fail(src + " does not decode");
  }
  for (const std::string& href : matches(html, R"re(class="fig-link" href="([^"]+)")re")) {
    if (!fs::exists(report / href) || fs::file_size(report / href) == 0)
      return fail("link " + href + " does not resolve");
  }
  if (srcs.size() != 6) {
    return fail(std::string("expected 6 images (2 keys x rms/PV, 2 heat maps), found ")
                    .append(std::to_string(srcs.size())));
  }
  // The grid: rows pad 24, 30; columns pitch 6, 7.5; (24, 7.5) is not a case: an empty cell.
  for (const char* csv : {"heatmap1_BC_final_rms.csv", "heatmap2_CILM_final_rms.csv"}) {
    const std::string grid = readText(report / "img" / csv);
    if (!std::regex_search(grid,
                           std::regex("^tool.pad_diameter_mm \\[mm\\] "
                                      ".*,6,7.5\n24,[0-9.e+-]+,\n30,[0-9.e+-]+,[0-9.e+-]+\n$"))) {
      return fail(std::string(csv) + " is not the 2 x 2 grid with one empty cell:\n" + grid);
    }
  }

  // 2. Chromium's render and link checks.
  const std::string chromium =
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--no-first-run --user-data-dir=" +
      shellQuoted(work / "profile") + " --virtual-time-budget=10000 --window-size=1280,2400 ";
  const fs::path dom = work / "dom.html";
  if (run(chromium + "--dump-dom " + shellQuoted(fs::path("file://" + page.string())) + " > " +
          shellQuoted(dom) + " 2> " + shellQuoted(work / "chromium_dom.log")) != 0) {
    return fail("chromium --dump-dom failed (see " + (work / "chromium_dom.log").string() + ")");
  }
  const std::string dom_text = readText(dom);
  std::smatch m;
  if (!std::regex_search(dom_text, m,
                         std::regex(R"(data-render="images=(\d+)/(\d+) tables=(\d+)\")"))) {
    return fail("the page's render check did not run (no data-render on <body> in " + dom.string() +
                ")");
  }
  const int decoded = std::stoi(m[1]), images = std::stoi(m[2]), tables = std::stoi(m[3]);
  std::fprintf(stderr, "sweep_report_render_test: %d/%d images decoded, %d tables\n", decoded,
               images, tables);
  if (images != 6 || decoded != images) return fail("not every image decoded in Chromium");
  if (tables < 3) return fail("fewer than 3 tables in the page");
  if (!std::regex_search(dom_text, m,
                         std::regex(R"re(data-links="svg=(\d+)/(\d+) links=(\d+)")re"))) {
    return fail("the page's link check did not run (no data-links on <body>)");
  }
  std::fprintf(stderr, "sweep_report_render_test: %s/%s SVG links loaded, %s links\n",
               m[1].str().c_str(), m[2].str().c_str(), m[3].str().c_str());
  if (m[1] != m[2] || std::stoi(m[2]) != 6) return fail("not every SVG link loaded as an image");

  // 3. The screenshot.
  const fs::path shot = work / "screenshot.png";
  if (run(chromium + "--screenshot=" + shellQuoted(shot) + " " +
          shellQuoted(fs::path("file://" + page.string())) + " 2> " +
          shellQuoted(work / "chromium_shot.log")) != 0 ||
      !fs::exists(shot)) {
    return fail("chromium --screenshot failed (see " + (work / "chromium_shot.log").string() + ")");
  }
  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_COLOR);
  if (img.empty()) return fail("cannot read " + shot.string());
  cv::Mat gray, hsv, saturation;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
  cv::extractChannel(hsv, saturation, 1);
  const double pixels = static_cast<double>(img.total());
  const double ink = cv::countNonZero(gray < 240) / pixels,
               colour = cv::countNonZero(saturation > 80) / pixels;
  std::fprintf(stderr,
               "sweep_report_render_test: screenshot %.1f %% non-white, %.2f %% saturated\n",
               100 * ink, 100 * colour);
  if (ink < 0.03) return fail("the screenshot is nearly blank");
  if (colour < 0.005) return fail("no colours (heat maps, lines) visible in the screenshot");

  // 4. Resume: the same page and figures from a rerun that recomputes one case.
  const std::map<std::string, std::string> before = reportFiles(report);
  fs::path removed;
  for (const auto& e : fs::directory_iterator(out / "cases")) {
    if (e.path().extension() == ".json") removed = e.path();
  }
  fs::remove(removed);
  fs::remove_all(report);
  if (run(sweep_cmd + " > " + shellQuoted(work / "resume.log") + " 2>&1") != 0) {
    return fail("the resumed sweep failed (see " + (work / "resume.log").string() + ")");
  }
  const std::map<std::string, std::string> after = reportFiles(report);
  if (after.size() != before.size())
    return fail("the resumed run wrote another set of report files");
  for (const auto& [name, content] : before) {
    if (!after.count(name) || after.at(name) != content) {
      return fail("report/" + name + " differs after the resumed run (case " +
                  removed.filename().string() + " recomputed)");
    }
  }
  std::fprintf(stderr,
               "sweep_report_render_test: resumed run (case %s recomputed): %zu report files "
               "identical\n",
               removed.filename().string().c_str(), after.size());

  // 5. A job array: two shards write no report, --assemble writes the same one.
  const fs::path sharded = work / "sharded";
  const std::string shard_cmd = shellQuoted(fs::path(argv[1])) +
                                " sweep --quick --quiet --config " + shellQuoted(sweep) +
                                " --out " + shellQuoted(sharded);
  for (const char* shard : {"0/2", "1/2"}) {
    if (run(shard_cmd + " --shard " + shard + " > " + shellQuoted(work / "shard.log") + " 2>&1") !=
        0) {
      return fail(std::string("--shard ")
                      .append(shard)
                      .append(" failed (see ")
                      .append((work / "shard.log").string()) +
                  ")");
    }
  }
  if (fs::exists(sharded / "report")) return fail("a --shard run wrote report/");
  if (run(shard_cmd + " --assemble > " + shellQuoted(work / "assemble.log") + " 2>&1") != 0) {
    return fail("--assemble failed (see " + (work / "assemble.log").string() + ")");
  }
  if (reportFiles(sharded / "report") != before)
    return fail("--assemble after two shards wrote another report/");
  std::fprintf(stderr,
               "sweep_report_render_test: 2 shards + --assemble: the same report/\n"
               "sweep_report_render_test: passed\n");
  fs::remove_all(work);
  return 0;
}

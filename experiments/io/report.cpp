#include "experiments/io/report.hpp"
#include "experiments/io/budget_report.hpp"
#include "experiments/io/h5_writer.hpp"
#include "experiments/io/realisation_report.hpp"
#include "experiments/io/report_figure.hpp"
#include "experiments/io/summary.hpp"
#include "experiments/lib/paper.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/io/atomic_file.hpp"
#include "metrology/io/map_png.hpp"
#include "metrology/io/plot.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- HDF5 -----------------------------------------------------------------------------------------

void writeSurface(H5Writer& h5, const std::string& g, const metrology::Surface& s) {
  const auto ny = static_cast<std::size_t>(s.ny()), nx = static_cast<std::size_t>(s.nx());
  h5.doubles(g, "height_m", s.height_m.data(), ny, nx);
  std::vector<std::uint8_t> valid(ny * nx);
  for (Eigen::Index i = 0; i < s.valid.size(); ++i) valid[i] = s.valid.data()[i] ? 1 : 0;
  h5.bytes(g, "valid", valid.data(), ny, nx);
  h5.attr(g, "dx_m", s.dx_m);
  h5.attr(g, "dy_m", s.dy_m);
  h5.attr(g, "x0_m", s.x0_m);
  h5.attr(g, "y0_m", s.y0_m);
}

void writePsd(H5Writer& h5, const std::string& g, const metrology::Evaluation& e) {
  if (!e.psd) return;
  const auto n = static_cast<std::size_t>(e.psd->frequency_cpm.size());
  h5.doubles(g, "frequency_cpm", e.psd->frequency_cpm.data(), n);
  h5.doubles(g, "psd_m2m", e.psd->psd_m2m.data(), n);
  h5.attr(g, "conventions", e.conventions.psd);
}

/// The group's height reference (+ the touch-off as performed) and its error budget, if run.
void writeReferenceAndBudget(H5Writer& h5, const std::string& gg, const GroupResult& g) {
  h5.attr(gg, "height_reference", std::string(toolpath::heightReferenceName(g.height_reference)));
  if (g.touch_off) {
    h5.attr(gg, "touch_off_x_m", g.touch_off->xy_m.x());
    h5.attr(gg, "touch_off_y_m", g.touch_off->xy_m.y());
    h5.attr(gg, "touch_off_normal_error_m", g.touch_off->normal_error_m);
  }
  if (g.budget.empty()) return;
  std::vector<std::string> names;
  std::vector<double> values;
  for (const BudgetOutcome& o : g.budget) {
    names.push_back(o.variant);
    values.insert(values.end(), {o.final_pv_m, o.final_rms_m});
  }
  h5.strings(gg + "/budget", "variant", names);
  h5.doubles(gg + "/budget", "final_pv_rms_m", values, names.size(), 2);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// --- HTML -----------------------------------------------------------------------------------------

std::string cell(const json& v, const char* fmt_spec = "{:.3f}") {
  return v.is_number() ? fmt::format(fmt::runtime(fmt_spec), v.get<double>()) : "–";
}
/// The group's method, or for a model-file group the file and its term set (escaped).
std::string methodCell(const json& g) {
  if (!g.contains("model_file")) return g["method"].get<std::string>();
  return "model " + htmlEscaped(g["model_file"].get<std::string>()) + " (" +
         htmlEscaped(g["model_terms"].get<std::string>()) + ")";
}
std::string pct(const json& v) {
  return v.is_number() ? fmt::format("{:+.1f} %", 100 * v.get<double>()) : "–";
}

/// The band-passed surface restricted to the statistics aperture (what the paper's maps show).
metrology::Surface inAperture(const metrology::Evaluation& e) {
  return metrology::restrictToMask(e.evaluated, e.aperture.mask);
}

std::vector<double> toVector(const Eigen::VectorXd& v, double scale, bool skip_first = true) {
  std::vector<double> out;
  for (Eigen::Index i = skip_first ? 1 : 0; i < v.size(); ++i) out.push_back(scale * v[i]);
  return out;
}

}  // namespace

void writeExperimentsH5(const std::vector<ExperimentResult>& results, const json& summary,
                        const fs::path& path) {
  H5Writer h5(path);
  h5.attr("/", "git_revision", std::string(kGitRevision));
  h5.attr("/", "fidelity", textOr(summary, "fidelity"));
  h5.attr("/", "summary_json", summary.dump());
  h5.attr("/", "units", std::string("SI: heights m, lengths m, PSD m²·m, frequency cycles/m"));
  for (std::size_t e = 0; e < results.size(); ++e) {
    const ExperimentResult& r = results[e];
    const std::string eg = "/exp_" + experimentLabel(r.config);
    h5.attr(eg, "height_reference", std::string(toolpath::heightReferenceName(r.config.height_reference)));
    h5.attr(eg, "config_path", r.config.path);
    h5.attr(eg, "config_toml", readText(r.config.path));
    h5.attr(eg, "settings_used_json", summary["experiments"][e]["settings_used"].dump());
    h5.attr(eg, "scenario_seed", r.scenario_seed);
    for (const GroupResult& g : r.groups) {
      const std::string gg = eg + "/" + g.config.name;
      h5.attr(gg, "method", g.config.method);
      h5.attr(gg, "surface_seed", g.config.surface_seed);
      writeReferenceAndBudget(h5, gg, g);
      writeSurface(h5, gg + "/initial", g.initial);
      writeSurface(h5, gg + "/final", g.final_surface);
      writePsd(h5, gg + "/psd_initial", g.initial_eval);
      writePsd(h5, gg + "/psd_final", g.final_eval);
      const std::size_t n = g.path.points.size();
      std::vector<double> pos(3 * n), dwell(n), pass(n), err(5 * n);
      std::vector<std::uint8_t> in_ap(n);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = g.path.points[i];
        for (int k = 0; k < 3; ++k) pos[3 * i + k] = p.position_m[k];
        dwell[i] = p.dwell_s;
        pass[i] = p.pass;
        in_ap[i] = p.in_aperture ? 1 : 0;
        const auto& x = g.errors[i];
        const double v[5] = {x.normal_m, x.along_m, x.across_m, x.tilt_along_rad, x.tilt_across_rad};
        std::copy(v, v + 5, err.begin() + static_cast<std::ptrdiff_t>(5 * i));
      }
      const std::string pg = gg + "/path";
      h5.doubles(pg, "position_m", pos.data(), n, 3);
      h5.doubles(pg, "dwell_s", dwell.data(), n);
      h5.doubles(pg, "pass", pass.data(), n);
      h5.bytes(pg, "in_aperture", in_ap.data(), n);
      h5.doubles(pg, "error", err.data(), n, 5);
      h5.attr(pg, "error_columns",
              std::string("normal_m, along_m, across_m, tilt_along_rad, tilt_across_rad "
                          "(toolpath/path.hpp PathError; zero where the IK failed)"));
    }
  }
  h5.commit();
}

fs::path writeReport(const std::vector<ExperimentResult>& results, const json& summary,
                     const fs::path& dir) {
  namespace io = metrology::io;
  const fs::path report = dir / "report";
  const fs::path img = report / "img";
  fs::create_directories(img);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<title>smoothsim — Experiments I–III</title><style>"
       "body{font-family:sans-serif;margin:2em;max-width:1400px}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #999;padding:3px 8px;"
       "text-align:right}th{background:#eee}td.l{text-align:left}"
       "figure{display:inline-block;margin:0.5em;vertical-align:top;max-width:460px}"
       "figure img{max-width:100%}figcaption{font-size:0.85em}"
       ".paper{color:#555}</style></head><body>\n";
  h << "<h1>smoothsim — the paper's smoothing Experiments I–III</h1>\n";
  h << fmt::format("<p>git {}; fidelity <b>{}</b>. {}</p>\n", kGitRevision,
                   textOr(summary, "fidelity"),
                   htmlEscaped(summary["conventions"]["statistics"].get<std::string>()));
  h << "<p>Each value is ours; the paper's (Opt. Express 31(19) 30359) is in grey where it "
       "gives it. BC is the baseline; the compensated groups are predictions of the model. "
       "Reductions are (BC − group)/BC.</p>\n";

  for (std::size_t ei = 0; ei < results.size(); ++ei) {
    const ExperimentResult& r = results[ei];
    const json& e = summary["experiments"][ei];
    const std::string id = experimentLabel(r.config);
    h << fmt::format("<h2>{} — height reference {}</h2>\n<p>config {}; {:.1f} s.</p>\n",
                     htmlEscaped(r.config.title), textOr(e, "height_reference"),
                     htmlEscaped(r.config.path), r.time_s);
    // Table: ours beside the paper.
    h << "<table><tr><th>group</th><th>method</th><th>calib. test RMSE mm</th>"
         "<th>e_n rms mm</th><th>initial PV nm</th><th>initial rms nm</th><th>final PV nm</th>"
         "<th>final rms nm</th><th>cross PV nm</th><th>cross rms nm</th><th>ΔPV vs BC</th>"
         "<th>Δrms vs BC</th></tr>\n";
    for (const json& g : e["groups"]) {
      const json& p = g["paper"];
      const json& d = g["reduction_vs_bc"];
      auto both = [&](const char* key) {
        return fmt::format("{}<br><span class=paper>{}</span>", cell(g[key]), cell(p[key]));
      };
      h << fmt::format(
          "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}<br><span class=paper>{}</span></td>"
          "<td>{}<br><span class=paper>{}</span></td></tr>\n",
          g["name"].get<std::string>(), methodCell(g),
          cell(g["calibration_test_rmse_mm"], "{:.4f}"), cell(g["path_en_rms_mm"], "{:.4f}"),
          both("initial_pv_nm"), both("initial_rms_nm"), both("final_pv_nm"),
          both("final_rms_nm"), both("cross_pv_nm"), both("cross_rms_nm"), pct(d["final_pv"]),
          pct(d["paper_final_pv"]), pct(d["final_rms"]), pct(d["paper_final_rms"]));
    }
    h << "</table>\n" << budgetTableHtml(e);
    const RealisationSection realisations = realisationSection(e, img);
    h << realisations.html;
    for (const auto& [files, caption] : realisations.figures) h << figureHtml(files, caption);

    // Maps (Figs 11, 14, 15, 17, 18): band-passed, in the aperture.
    h << "<h3>Surface maps</h3>\n";
    for (const GroupResult& g : r.groups) {
      for (int stage = 0; stage < 2; ++stage) {
        const metrology::Evaluation& ev = stage == 0 ? g.initial_eval : g.final_eval;
        const std::string what = stage == 0 ? "initial" : "after smoothing";
        const fs::path png = img / fmt::format("exp{}_{}_{}.png", id, g.config.name,
                                               stage == 0 ? "initial" : "final");
        io::MapPngOptions mo;
        mo.title = fmt::format("Exp {} {} - {}", id, g.config.name, what);
        mo.min_map_px = 360;
        mo.pv_m = ev.statistics.pv_m;
        mo.rms_m = ev.statistics.rms_m;
        mo.annotation_note = fmt::format("in D{:.0f} mm", ev.aperture.outer_diameter_m * 1e3);
        io::writeMapPng(inAperture(ev), png, mo);
        const std::string dataset = fmt::format("/exp_{}/{}/{}", id, g.config.name,
                                                stage == 0 ? "initial" : "final");
        h << figureHtml(png,
                    fmt::format("Experiment {} group {}, {} surface: piston/tilt removed, "
                                "1–10 mm FFT band-pass, {:.0f} % aperture (Φ{:.0f} of "
                                "Φ{:.0f} mm); colour in nm, grey = outside. Heights before "
                                "filtering: {} in",
                                id, g.config.name, what, 100 * r.config.aperture_fraction,
                                ev.aperture.outer_diameter_m * 1e3,
                                ev.aperture.full_diameter_m * 1e3, dataset),
                    {{"HDF5", "../experiments.h5"}});
      }
    }

    // Bars (Fig 12): final PV and rms per group, ours and the paper's.
    h << "<h3>PV and rms after smoothing</h3>\n";
    for (int k = 0; k < 2; ++k) {
      const char* key = k == 0 ? "final_pv_nm" : "final_rms_nm";
      io::BarChart bars;
      bars.title = fmt::format("Exp {} — {} after smoothing", id, k == 0 ? "PV" : "rms");
      bars.y_label = k == 0 ? "PV [nm]" : "rms [nm]";
      io::BarSeries ours{"smoothsim", {}, {}}, paper{"paper", {}, {}};
      for (const json& g : e["groups"]) {
        bars.categories.push_back(g["name"].get<std::string>());
        ours.values.push_back(g[key].get<double>());
        if (g["paper"][key].is_number()) {
          paper.values.push_back(g["paper"][key].get<double>());
        } else {
          paper.values.push_back(std::nullopt);
        }
      }
      bars.series = {ours, paper};
      bars.width_px = 640;
      bars.height_px = 420;
      const auto files =
          io::writeBarChart(bars, img / fmt::format("exp{}_bars_{}", id, k == 0 ? "pv" : "rms"));
      h << figureHtml(files, fmt::format("Experiment {}: {} of the band-passed surface in the "
                                     "aperture after smoothing, per group (paper Fig 12 style); "
                                     "n/a = the paper gives no value.",
                                     id, k == 0 ? "PV" : "rms"));
    }

    // PSD curves (Figs 13, 16, 19).
    h << "<h3>PSD</h3>\n";
    for (int stage = 0; stage < 2; ++stage) {
      io::LinePlot plot;
      plot.title = fmt::format("Exp {} — PSD, {}", id, stage == 0 ? "initial" : "after smoothing");
      plot.x_label = "spatial frequency [1/mm]";
      plot.y_label = "PSD [nm²·mm]";
      plot.log_x = plot.log_y = true;
      for (const GroupResult& g : r.groups) {
        const metrology::Evaluation& ev = stage == 0 ? g.initial_eval : g.final_eval;
        if (!ev.psd) continue;
        io::Series s;
        s.label = g.config.name;
        s.x = toVector(ev.psd->frequency_cpm, 1e-3);
        s.y = toVector(ev.psd->psd_m2m, 1e18 * 1e3);
        // Only the pass band carries power after the filter; drop the zeros outside it.
        std::vector<double> x, y;
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (s.y[i] > 1e-12) {
            x.push_back(s.x[i]);
            y.push_back(s.y[i]);
          }
        }
        s.x = x;
        s.y = y;
        if (!s.x.empty()) plot.series.push_back(s);
      }
      if (plot.series.empty()) continue;
      plot.width_px = 640;
      plot.height_px = 420;
      const auto files =
          io::writeLinePlot(plot, img / fmt::format("exp{}_psd_{}", id, stage == 0 ? "initial" : "final"));
      h << figureHtml(files, "1-D PSD, one-sided, averaged over rows of the band-passed surface inside "
                       "the aperture (" + htmlEscaped(r.groups.front().final_eval.conventions.psd) +
                       "); nm²·mm against cycles/mm.");
    }

    // Path errors (Figs 7-9): e_n along the first pass, over the part.
    h << "<h3>Path errors over the part</h3>\n";
    io::LinePlot en;
    en.title = fmt::format("Exp {} — normal path error e_n, first pass", id);
    en.x_label = "dwell point (first pass, in the aperture)";
    en.y_label = "e_n [mm]";
    for (const GroupResult& g : r.groups) {
      io::Series s;
      s.label = g.config.name;
      for (std::size_t i = 0; i < g.path.points.size(); ++i) {
        const auto& p = g.path.points[i];
        if (p.pass != 0 || !p.in_aperture) continue;
        s.x.push_back(static_cast<double>(s.x.size()));
        s.y.push_back(g.errors[i].normal_m * 1e3);
      }
      if (!s.x.empty()) en.series.push_back(s);
    }
    if (!en.series.empty()) {
      en.width_px = 900;
      en.height_px = 420;
      const auto files = io::writeLinePlot(en, img / fmt::format("exp{}_path_en", id));
      h << figureHtml(files, "Normal component e_n of the actual minus the planned tool position at "
                       "each dwell point (+ = away from the material), raster order of the first "
                       "pass inside the clear aperture; BC = nominal-model controller, the others "
                       "compensated with the identified model (paper §4.1).");
    }
    h << "<table><tr><th>group</th><th>e_n mean mm</th><th>e_n std mm</th><th>e_t rms mm</th>"
         "<th>tilt rms µrad</th><th>|Δp| rms mm</th><th>lift-off points</th>"
         "<th>partial contact points</th><th>overhang points</th><th>lifted share of the "
         "contact</th><th>mean p on the part kPa</th></tr>\n";
    for (const json& g : e["groups"]) {
      h << fmt::format("<tr><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                       "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       g["name"].get<std::string>(), cell(g["path_en_mean_mm"], "{:.4f}"),
                       cell(g["path_en_std_mm"], "{:.4f}"), cell(g["path_et_rms_mm"], "{:.4f}"),
                       cell(g["path_tilt_rms_urad"], "{:.1f}"),
                       cell(g["path_position_rms_mm"], "{:.4f}"), g["lift_off_points"].dump(),
                       g["partial_contact_points"].dump(), g["overhang_points"].dump(),
                       cell(g["mean_lifted_fraction"], "{:.4f}"),
                       cell(g["mean_on_part_pressure_kPa"], "{:.3f}"));
    }
    h << "</table><p>Contact: a point is in partial contact where p ≥ 0 clamps part of the pad "
         "(tilt k_t·δθ, ripple or low force); it overhangs where less than 99 % of the pad is on "
         "the part (then F/A_contact grows); the lifted share is the dwell-weighted mean share of "
         "the contact area with p = 0.</p>\n";
  }

  // Calibration comparison: the identified models the groups used.
  h << "<h2>Calibration of the models used</h2>\n<table><tr><th>experiment</th><th>group</th>"
       "<th>method</th><th>test RMSE mm (ours)</th><th>paper §3.2.2</th></tr>\n";
  for (const json& e : summary["experiments"]) {
    for (const json& g : e["groups"]) {
      const auto paper = paperCalibration(g["method"].get<std::string>());
      h << fmt::format("<tr><td class=l>{}</td><td class=l>{}</td><td class=l>{}</td><td>{}</td>"
                       "<td>{}</td></tr>\n",
                       e["id"].get<std::string>(), g["name"].get<std::string>(),
                       methodCell(g), cell(g["calibration_test_rmse_mm"], "{:.4f}"),
                       paper ? fmt::format("{:.4f}", paper->test_rmse_mm) : "–");
    }
  }
  h << "</table><p>One protocol case per experiment (150 poses, 80/20) of the paper_tx200 "
       "scenario; the paper's values are means over 10 cases.</p>\n";
  h << renderCheckScript() << "</body></html>\n";  // read by the headless-browser test

  const fs::path page = report / "index.html";
  smoothsim::io::writeTextAtomically(page, h.str());
  return page;
}

}  // namespace smoothsim::experiments

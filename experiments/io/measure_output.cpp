#include "experiments/io/measure_output.hpp"

#include <fmt/format.h>

#include "experiments/lib/utc_now.hpp"
#include "metrology/io/map_png.hpp"
#include "metrology/io/plot.hpp"
#include "metrology/io/psd_csv.hpp"
#include "metrology/io/surface_io.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::experiments {
namespace {

namespace fs = std::filesystem;
namespace mt = smoothsim::metrology;
namespace mio = smoothsim::metrology::io;
using nlohmann::json;

json conventionsJson(const mt::Conventions& c) {
  return {{"removed", c.removed}, {"filter", c.filter},   {"aperture", c.aperture},
          {"pv", c.pv},           {"rms", c.rms},         {"pvr", c.pvr},
          {"psd", c.psd},         {"units", c.units}};
}

}  // namespace

std::vector<fs::path> measureOutputFiles(const std::string& file, const fs::path& dir) {
  const std::string stem = fs::path(file).stem().string();
  std::vector<fs::path> files;
  for (const char* suffix : {"_map.png", "_psd.csv", "_psd.png", "_psd.svg", "_surface.h5"}) {
    files.push_back(dir / (stem + suffix));
  }
  return files;
}

json writeMeasureOutputs(const std::string& file, const std::string& psd_label,
                         const mt::EvaluateOptions& options, const mt::Surface& input,
                         const mt::Evaluation& e, const fs::path& dir) {
  const std::string stem = fs::path(file).stem().string();
  json outputs;

  const fs::path map_png = dir / (stem + "_map.png");
  mio::MapPngOptions map;
  map.title = fmt::format("{}: {} removed, {}", fs::path(file).filename().string(),
                          mt::fringeTermNames(options.remove_terms),
                          options.bandpass ? fmt::format("band-pass {:g}-{:g} mm",
                                                         options.bandpass->low_wavelength_m * 1e3,
                                                         options.bandpass->high_wavelength_m * 1e3)
                                           : std::string("no filter"));
  map.pv_m = e.statistics.pv_m;
  map.rms_m = e.statistics.rms_m;
  map.annotation_note = fmt::format("(aperture {:.2f} mm, rms = std about mean)",
                                    e.aperture.outer_diameter_m * 1e3);
  mio::writeMapPng(mt::restrictToMask(e.evaluated, e.aperture.mask), map_png, map);
  outputs["map_png"] = map_png.string();

  if (e.psd) {
    const mt::Psd1d& psd = *e.psd;
    const fs::path psd_csv = dir / (stem + "_psd.csv");
    mio::writePsdCsv(psd, psd_csv,
                     {fmt::format("smoothsim measure {} (git {})", file, kGitRevision),
                      e.conventions.psd, e.conventions.removed, e.conventions.filter,
                      e.conventions.aperture});
    outputs["psd_csv"] = psd_csv.string();

    mio::Series series;
    series.label = fmt::format("{} ({} lines)", psd_label, psd.n_lines);
    for (Eigen::Index k = 0; k < psd.frequency_cpm.size(); ++k) {
      series.x.push_back(psd.frequency_cpm[k] * 1e-3);  // cycles/m → cycles/mm
      series.y.push_back(psd.psd_m2m[k] * 1e21);        // m²·m → nm²·mm
    }
    mio::LinePlot plot;
    plot.title = fmt::format("1-D PSD of {}, window {}", fs::path(file).filename().string(),
                             mt::windowName(psd.options.window));
    plot.x_label = "spatial frequency [cycles/mm]";
    plot.y_label = "PSD [nm²·mm]";
    plot.log_x = true;
    plot.log_y = true;
    plot.series = {series};
    const fs::path psd_png = dir / (stem + "_psd.png");
    mio::writeLinePlotPng(plot, psd_png);
    outputs["psd_png"] = psd_png.string();
    const fs::path psd_svg = dir / (stem + "_psd.svg");
    mio::writeLinePlotSvg(plot, psd_svg);
    outputs["psd_svg"] = psd_svg.string();
  }

  const fs::path h5 = dir / (stem + "_surface.h5");
  mio::writeSurfaceH5(input, h5, {file, kGitRevision, utcNow()});
  outputs["surface_h5"] = h5.string();
  return outputs;
}

json measureJson(const std::string& file, const std::string& format_name,
                 const mt::EvaluateOptions& options, const mt::Surface& input,
                 const mt::Evaluation& e, const json& outputs) {
  const mt::Statistics& st = e.statistics;
  json j;
  j["file"] = file;
  j["format"] = format_name;
  j["git_revision"] = kGitRevision;
  j["nx"] = input.nx();
  j["ny"] = input.ny();
  j["dx_m"] = input.dx_m;
  j["dy_m"] = input.dy_m;
  j["n_invalid_file"] = input.nx() * input.ny() - input.validCount();
  j["n_valid"] = st.n_valid;
  j["pv_m"] = st.pv_m;
  j["rms_m"] = st.rms_m;
  j["mean_m"] = st.mean_m;
  j["min_m"] = st.min_m;
  j["max_m"] = st.max_m;
  j["pvr_m"] = e.pvr ? json(e.pvr->pvr_m) : json(nullptr);
  j["removed"] = mt::fringeTermNames(options.remove_terms);
  j["removed_fringe_terms"] = options.remove_terms;
  j["band_m"] = options.bandpass ? json::array({options.bandpass->low_wavelength_m,
                                                options.bandpass->high_wavelength_m})
                                 : json(nullptr);
  j["aperture"] = {{"spec", options.aperture.describe()},
                   {"centre_m", {e.aperture.centre_m.x(), e.aperture.centre_m.y()}},
                   {"outer_diameter_m", e.aperture.outer_diameter_m},
                   {"inner_diameter_m", e.aperture.inner_diameter_m},
                   {"full_diameter_m", e.aperture.full_diameter_m}};
  j["conventions"] = conventionsJson(e.conventions);
  j["outputs"] = outputs;
  return j;
}

}  // namespace smoothsim::experiments

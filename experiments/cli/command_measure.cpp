// `smoothsim measure FILE`: the paper's surface evaluation (DESIGN.md §4.5) on one measured or
// simulated surface. Thin: read (format by extension) → metrology::evaluate → table or --json;
// --out DIR adds the map PNG, the PSD PNG and CSV, and an HDF5 copy of the surface.

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/cli/cli_util.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/options.hpp"
#include "experiments/io/measure_output.hpp"
#include "experiments/lib/paper_metrology.hpp"
#include "metrology/evaluate.hpp"
#include "metrology/io/surface_io.hpp"
#include "smoothsim/git_revision.hpp"

namespace smoothsim::cli {
using namespace smoothsim::experiments;  // the library this command drives
namespace {

namespace fs = std::filesystem;
namespace mt = smoothsim::metrology;
namespace mio = smoothsim::metrology::io;
using nlohmann::json;

struct MeasureSettings {
  std::string file;
  std::string remove = "piston,tilt";
  std::optional<double> aperture_diameter_mm;
  std::optional<double> aperture_fraction;
  std::string band_mm = "1,10";
  bool no_filter = false;
  std::string psd_window = "hann";
  std::string psd_source = "detrended";
  bool no_pvr = false;
  std::string csv_xy_unit;  // "" = the CSV header's unit (x_mm, ...) or m
  std::string csv_z_unit;   // "" = the CSV header's unit (z_nm, ...) or m
  std::uint64_t max_pixels = mio::kMaxGridPixels;
  bool json = false;
  bool force = false;
  std::string out;
};

/// The paper's metrology (paper_metrology.hpp) with the flags' changes: terms, band, aperture,
/// PVr, and the PSD (source and window) when files are written.
mt::EvaluateOptions evaluateOptions(const MeasureSettings& s, bool want_psd) {
  std::optional<std::array<double, 2>> band;
  if (!s.no_filter) {
    const std::vector<double> b = parseDoubleList(s.band_mm, "--band-mm", 2);
    if (!(b[0] > 0.0 && b[1] > b[0])) {
      throw std::invalid_argument(fmt::format(
          "--band-mm {}: expected LO,HI wavelengths in mm with 0 < LO < HI", s.band_mm));
    }
    band = {b[0], b[1]};
  }
  mt::ApertureSpec aperture = mt::EvaluateOptions{}.aperture;
  if (s.aperture_diameter_mm) {
    if (!(*s.aperture_diameter_mm > 0.0)) {
      throw std::invalid_argument(fmt::format("--aperture-diameter-mm {}: must be > 0",
                                              *s.aperture_diameter_mm));
    }
    aperture = mt::ApertureSpec::diameter(*s.aperture_diameter_mm * 1e-3);
  } else if (s.aperture_fraction) {
    if (!(*s.aperture_fraction > 0.0 && *s.aperture_fraction <= 1.0)) {
      throw std::invalid_argument(fmt::format("--aperture-fraction {}: must be in (0, 1]",
                                              *s.aperture_fraction));
    }
    aperture = mt::ApertureSpec::fraction(*s.aperture_fraction);
  }
  mt::PsdOptions psd;
  if (want_psd) psd.window = mt::windowFromName(s.psd_window);
  const mt::PsdSource source = !want_psd ? mt::PsdSource::kNone
                               : s.psd_source == "evaluated" ? mt::PsdSource::kEvaluated
                                                             : mt::PsdSource::kDetrendedInAperture;
  mt::EvaluateOptions o = paperMetrology(band, aperture, source, psd);
  o.remove_terms = mt::fringeTermsByName(s.remove);
  o.compute_pvr = !s.no_pvr;
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("smoothsim measure: " + error);
  return o;
}

void printTable(const MeasureSettings& s, const mio::SurfaceFormat format, const mt::Surface& in,
                const mt::Evaluation& e, const json& outputs) {
  const mt::Statistics& st = e.statistics;
  const auto row = [](const char* name, const std::string& value) {
    std::printf("  %-14s %s\n", name, value.c_str());
  };
  std::printf("smoothsim measure: %s (%s)\n", s.file.c_str(), mio::formatName(format).c_str());
  row("grid", fmt::format("nx {} × ny {} px, dx {:.9g} mm, dy {:.9g} mm, {} invalid px", in.nx(),
                          in.ny(), in.dx_m * 1e3, in.dy_m * 1e3, in.nx() * in.ny() - in.validCount()));
  row("removed", e.conventions.removed);
  row("filter", e.conventions.filter);
  row("aperture", e.conventions.aperture);
  row("pixels used", fmt::format("{}", st.n_valid));
  row("PV", fmt::format("{:.3f} nm   ({})", st.pv_m * 1e9, e.conventions.pv));
  row("rms", fmt::format("{:.3f} nm   ({})", st.rms_m * 1e9, e.conventions.rms));
  row("mean", fmt::format("{:.3f} nm", st.mean_m * 1e9));
  row("PVr", e.pvr ? fmt::format("{:.3f} nm   ({})", e.pvr->pvr_m * 1e9, e.conventions.pvr)
                   : std::string("not computed (--no-pvr)"));
  if (e.psd) {
    row("PSD", e.conventions.psd);
  }
  for (const auto& [key, value] : outputs.items()) row("wrote", value.get<std::string>());
}

/// metrology::evaluate, its errors (a band the grid cannot resolve, ...) naming the file.
mt::Evaluation evaluateFile(const std::string& file, const mt::Surface& input,
                            const mt::EvaluateOptions& options) {
  try {
    return mt::evaluate(input, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
}

void runMeasure(const MeasureSettings& s) {
  // --out DIR collects the files of several measured surfaces: only this file's own outputs
  // must be new (or --force).
  std::optional<OutputDirectory> output;  // shared by several surfaces: locked, not emptied
  if (!s.out.empty()) {
    for (const fs::path& f : measureOutputFiles(s.file, s.out)) checkOutputFile(f.string(), s.force);
    output.emplace(s.out, s.force, /*must_be_empty=*/false);
  }
  const mio::SurfaceFormat format = mio::formatFromExtension(s.file);
  mio::ReadOptions read;
  if (!s.csv_xy_unit.empty()) read.lateral_unit = mio::parseLengthUnit(s.csv_xy_unit, "--csv-xy-unit");
  if (!s.csv_z_unit.empty()) read.height_unit = mio::parseLengthUnit(s.csv_z_unit, "--csv-z-unit");
  read.max_pixels = s.max_pixels;
  const mt::Surface input = mio::readSurface(s.file, read);
  const mt::EvaluateOptions options = evaluateOptions(s, !s.out.empty());
  const mt::Evaluation e = evaluateFile(s.file, input, options);
  const json outputs = s.out.empty() ? json::object() : writeMeasureOutputs(s.file, s.psd_source, options, input, e, s.out);

  if (!s.json) {
    printTable(s, format, input, e, outputs);
    return;
  }
  printJson(measureJson(s.file, mio::formatName(format), options, input, e, outputs));
}

}  // namespace

void addMeasureCommand(CLI::App& app) {
  const auto [cmd, settings] = addCommand<MeasureSettings>(
      app, "measure",
      "Evaluate one surface file as in the paper (DESIGN.md 4.5): remove terms by least squares "
      "over the valid pixels -> brick-wall FFT band-pass -> PV, rms (standard deviation about the "
      "mean), mean and PVr inside the aperture. Formats by extension: .dat (MetroPro), .datx "
      "(Zygo), .gsf (Gwyddion), .csv/.xyz/.txt (x y z on a regular grid), .h5 (smoothsim).",
      runMeasure);
  addRequiredOption(cmd, "FILE", settings->file, "Surface file to evaluate");
  addDefaultedOption(cmd, "--remove", settings->remove,
                     "Fringe Zernike terms removed before filtering: names (piston, tilt, power, "
                     "astigmatism, coma, spherical), z<j> or 'none'");
  auto* diameter = cmd->add_option("--aperture-diameter-mm", settings->aperture_diameter_mm,
                                   "Statistics inside a circle of this diameter [mm], centred on "
                                   "the centroid of the valid pixels");
  auto* fraction = cmd->add_option("--aperture-fraction", settings->aperture_fraction,
                                   "Statistics inside this diameter fraction (0, 1] of the full "
                                   "aperture (default 1 = all valid pixels)");
  diameter->excludes(fraction);
  auto* band = addDefaultedOption(cmd, "--band-mm", settings->band_mm,
                                  "Band-pass LO,HI: wavelengths kept [mm] (paper: 1,10)");
  auto* no_filter = cmd->add_flag("--no-filter", settings->no_filter, "Do not band-pass");
  band->excludes(no_filter);
  addChoiceOption(cmd, "--psd-window", settings->psd_window, "PSD window: none, hann, welch",
                  {"none", "hann", "welch"});
  addChoiceOption(cmd, "--psd-source", settings->psd_source,
                  "PSD of the 'detrended' surface in the aperture or of the band-passed "
                  "'evaluated' one (with --out)",
                  {"detrended", "evaluated"});
  cmd->add_flag("--no-pvr", settings->no_pvr, "Skip PVr (the 37-term Zernike fit)");
  cmd->add_option("--csv-xy-unit", settings->csv_xy_unit,
                  "Unit of x, y in CSV/xyz: m, mm, um, nm (default: the header's, x_mm ..., "
                  "else m)");
  cmd->add_option("--csv-z-unit", settings->csv_z_unit,
                  "Unit of z in CSV/xyz: m, mm, um, nm (default: the header's, z_nm ..., else m)");
  cmd->add_option("--max-pixels", settings->max_pixels,
                  fmt::format("Largest grid read [pixels], 1..2^40 (default {} = 2^26, 576 MiB "
                              "in memory)",
                              mio::kMaxGridPixels))
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  addJsonFlag(cmd, settings->json);
  CLI::Option* out = cmd->add_option("--out", settings->out,
                  "Directory for <stem>_map.png, <stem>_psd.png, <stem>_psd.svg, <stem>_psd.csv "
                  "(cycles/mm, nm²·mm) and <stem>_surface.h5 (created if missing; the five files "
                  "must be new, or --force)");
  addForceFlag(cmd, settings->force);
  cmd->callback([settings, out] {
    if (out->count() > 0 && settings->out.empty()) throw UsageError("--out: empty directory name");
    runMeasure(*settings);
  });
}

}  // namespace smoothsim::cli

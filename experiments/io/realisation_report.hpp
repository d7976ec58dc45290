#pragma once
// What `experiment run --realisations N` shows of its realisations block (summary.json
// "experiments"[e]["realisations"], experiments/lib/realisations.hpp): a text table for stdout
// and, for the report page, a table and a strip plot of each reduction vs BC with the paper's
// value marked (PLplot, metrology/io/plot.hpp, as the rest of the report).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrology/io/plot.hpp"

namespace smoothsim::experiments {

/// Per experiment with a realisations block, one line per compensated group and reduction:
/// mean ± std, the t-interval and the prediction interval, the paper's value and whether each
/// interval holds it. Empty when the summary has no realisations.
std::string realisationTable(const nlohmann::json& summary);

/// The report's realisations part of one experiment (summary.json experiment object): an HTML
/// table and the strip plots it wrote to `img_dir` (PNG, SVG and CSV; caption). Empty without a
/// realisations block.
struct RealisationSection {
  std::string html;
  std::vector<std::pair<metrology::io::FigureFiles, std::string>> figures;
};
RealisationSection realisationSection(const nlohmann::json& experiment,
                                      const std::filesystem::path& img_dir);

}  // namespace smoothsim::experiments

#pragma once
// One figure of the experiment report page (report.hpp) as HTML: the PNG base64-embedded (the
// page stays self-contained), its caption, and links to the figure's other files (SVG, the CSV
// of the plotted values, HDF5), each `<a class="fig-link">`: the page's load check and the
// headless-browser report test follow every such link. For report sections in their own files.

#include <filesystem>
#include <string>
#include <vector>

#include "metrology/io/plot.hpp"

namespace smoothsim::experiments {

/// A link under a figure to a file beside the report page (`href` relative to report/).
struct FigureLink {
  std::string label;
  std::string href;
};

/// `s` with <, > and & escaped for HTML text and attribute values in double quotes.
std::string htmlEscaped(const std::string& s);

/// <figure> with the PNG at `png` embedded, the caption (HTML, not escaped) and the links.
/// Throws std::runtime_error naming the path when the PNG is missing or empty.
std::string figureHtml(const std::filesystem::path& png, const std::string& caption,
                       const std::vector<FigureLink>& links);

/// A plot's figure (writeLinePlot/writeBarChart into report/img/): the PNG, with links to its
/// SVG and CSV.
std::string figureHtml(const metrology::io::FigureFiles& files, const std::string& caption);

/// The pages' render check (the headless-browser tests read it), a <script> for the end of
/// <body>: after load, the body carries data-render="images=<decoded>/<all> tables=<n>", and
/// once every SVG link (a.fig-link) has been loaded as an image,
/// data-links="svg=<decoded>/<all> links=<all fig-link>". No network, no effect on the page.
std::string renderCheckScript();

}  // namespace smoothsim::experiments

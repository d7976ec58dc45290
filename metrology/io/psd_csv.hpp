#pragma once
// The 1-D PSD as CSV for users' own plotting: frequency in cycles/mm, PSD in nm²·mm, with the
// conventions stated in '#' header lines.

#include <filesystem>
#include <string>
#include <vector>

#include "metrology/psd.hpp"

namespace smoothsim::metrology::io {

/// Writes "# <comment>" lines, then "frequency_cycles_per_mm,psd_nm2_mm" and one row per bin
/// (f [cycles/m] × 1e-3, S [m²·m] × 1e21), 17 significant digits. Throws std::runtime_error
/// naming the path if it cannot be written.
void writePsdCsv(const Psd1d& psd, const std::filesystem::path& csv_path,
                 const std::vector<std::string>& comments);

}  // namespace smoothsim::metrology::io

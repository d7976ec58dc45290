#pragma once
// The report page of `smoothsim sweep` (issue 17 item 6): DIR/report/index.html and its figures
// in DIR/report/img/, built from the assembled table (sweep_store.hpp), i.e. from the stored case
// records only, so a resumed, sharded (--assemble) or MPI sweep writes the same page:
//   - the best case of each group: the lowest final rms (ties: the lower case index), marked ★
//     in the figures and the tables;
//   - when exactly two keys vary: a heat map of each group's final rms over their grid, with a
//     colour bar (PNG + SVG, the grid as CSV);
//   - per swept key with more than one value: final rms and final PV per group against the
//     key's value (line plots for numeric keys, grouped bars for text keys; PNG + SVG + CSV);
//   - the table of all cases: case id, each swept key's value, per group final PV and rms [nm];
//   - the inputs: sweep file (and its text), base config (and its text), git revisions, fidelity.
// The images are files beside the page (relative src="img/..."), nothing from the network; the
// page is written atomically (temporary name, fsync, rename), as every figure.

#include <filesystem>
#include <string>

#include "experiments/io/sweep_store.hpp"
#include "experiments/lib/sweep.hpp"

namespace smoothsim::experiments {

/// Writes DIR/report/index.html and DIR/report/img/ from the table (assembleSweepTable) of the
/// sweep `spec`; returns the page's path. Uses of `spec`: path, base_path, sweep_text,
/// base_text, quick, keys. The table needs the columns case_id, case_index, the swept keys,
/// group, final_pv_nm and final_rms_nm (std::invalid_argument otherwise). Not thread-safe
/// (PLplot).
std::filesystem::path writeSweepReport(const SweepSpec& spec,
                                       const SweepTable& table,
                                       const std::filesystem::path& dir);

/// The unit of a key from its name's suffix ("tool.pad_diameter_mm" → "mm", "feed_mm_per_s" →
/// "mm/s"); "" when the name carries none (counts, seeds, ratios, text keys).
std::string sweepKeyUnit(const std::string& key);

}  // namespace smoothsim::experiments

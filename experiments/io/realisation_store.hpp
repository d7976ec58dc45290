#pragma once
// Where `experiment run --realisations N` keeps each realisation's record
// (experiments/lib/realisations.hpp): DIR/realisations/<case id>.json, written atomically
// (temporary name, fsync, rename), so a killed run leaves each record complete or absent and a
// rerun with --force into the same DIR skips the stored realisations of the same inputs.

#include <filesystem>

#include "experiments/lib/realisations.hpp"

namespace smoothsim::experiments {

/// The store in `dir` (DIR/realisations/, created on the first write). load() returns a stored
/// record whose inputs_hash matches (another hash: nullopt, the realisation is recomputed and
/// its file replaced); it throws std::runtime_error naming the file when the file is not a
/// record of that case (unreadable, not JSON, another case id).
RealisationStore realisationStore(const RealisationPlan& plan, const std::filesystem::path& dir);

}  // namespace smoothsim::experiments

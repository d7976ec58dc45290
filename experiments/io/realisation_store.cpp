#include "experiments/io/realisation_store.hpp"

#include <fstream>
#include <stdexcept>

#include "common/io/atomic_file.hpp"
#include "experiments/io/summary.hpp"

namespace smoothsim::experiments {

RealisationStore realisationStore(const RealisationPlan& plan, const std::filesystem::path& dir) {
  const auto file = [&plan, dir](std::size_t index) {
    return dir / "realisations" / (realisationCaseId(plan, index) + ".json");
  };
  RealisationStore store;
  store.load = [&plan, file](std::size_t index,
                             const std::string& inputs_hash) -> std::optional<nlohmann::json> {
    const std::filesystem::path path = file(index);
    if (!std::filesystem::exists(path)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    nlohmann::json record;
    try {
      record = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path.string() + ": not a realisation record (" + e.what() + ")");
    }
    if (!record.is_object() || textOr(record, "case_id") != realisationCaseId(plan, index)) {
      throw std::runtime_error(path.string() + ": not the record of realisation " +
                               realisationCaseId(plan, index));
    }
    if (textOr(record, "inputs_hash") != inputs_hash) return std::nullopt;
    return record;
  };
  store.write = [file](std::size_t index, const nlohmann::json& record) {
    std::filesystem::create_directories(file(index).parent_path());
    smoothsim::io::writeTextAtomically(file(index), record.dump(2) + "\n");
  };
  return store;
}

}  // namespace smoothsim::experiments

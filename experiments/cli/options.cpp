#include "experiments/cli/options.hpp"

#include <fmt/format.h>

#include "common/parallel_for.hpp"
#include "experiments/cli/cli_util.hpp"
#include "removal/initial_surface.hpp"

namespace smoothsim::cli {

CLI::Option* addChoiceOption(CLI::App* cmd, const std::string& name, std::string& value,
                             const std::string& help, const std::vector<std::string>& choices) {
  return addDefaultedOption(cmd, name, value, help)->check(CLI::IsMember(choices));
}

void addRobotOption(CLI::App* cmd, std::string& robot, const std::string& help) {
  addChoiceOption(cmd, "--robot", robot, help, {"tx200", "irb120"});
}

void addOutOption(CLI::App* cmd, std::string& out, const std::string& help) {
  cmd->add_option("--out", out, help);
}

void addJsonFlag(CLI::App* cmd, bool& json) {
  cmd->add_flag("--json", json, "Print one JSON object (units in the key names) instead of text");
}

void addQuietFlag(CLI::App* cmd, bool& quiet) {
  cmd->add_flag("--quiet", quiet, "No progress display on stderr");
}

void addMaxGridPixelsOption(CLI::App* cmd, std::uint64_t& max_grid_pixels) {
  cmd->add_option("--max-grid-pixels", max_grid_pixels,
                  fmt::format("Largest simulated grid [pixels], 1..2^40 (default {} = 2^24, "
                              "128 MiB per grid; the engines hold a few grids)",
                              removal::kDefaultMaxGridPixels))
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
}

void addThreadsOption(CLI::App* cmd, int& threads, const std::string& help) {
  cmd->add_option("--threads", threads,
                  fmt::format("{}, 1..1024 (default: every core, {} here); the results do not "
                              "depend on it",
                              help, hardwareThreads()))
      ->check(CLI::Range(1, 1024));
}

int threadCount(int threads) { return threads > 0 ? threads : hardwareThreads(); }

void addSeedOption(CLI::App* cmd, std::uint64_t& seed, const std::string& help) {
  cmd->add_option("--seed", seed, help)->capture_default_str()->check(nonNegativeInteger());
}

void addSeedOption(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& help) {
  cmd->add_option("--seed", seed, help)->check(nonNegativeInteger());
}

void addExperimentConfigOptions(CLI::App* cmd, std::string& config_dir,
                                std::vector<std::string>& configs, bool& quick) {
  cmd->add_option("--configs", config_dir,
                  "Directory with exp1.toml, exp2.toml, exp3.toml (default experiments/configs)");
  cmd->add_option("--config", configs,
                  "Use these config files instead (repeatable; overrides the experiment name)");
  cmd->add_flag("--quick",
                quick, "Coarser grid and dwell step ([quick] of each config); the same passes and calibration poses");
}

}  // namespace smoothsim::cli

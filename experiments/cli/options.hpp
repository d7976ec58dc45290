#pragma once
// The option boilerplate every subcommand shares, written once: a subcommand with its arguments
// struct (kept alive by the callback), and the options of the same meaning in every command
// (--out, --json, --seed, --quiet, --robot, --configs/--config, --quick) and the shapes every
// command uses (an option with its default shown, a required one, a choice). --force is
// addForceFlag (cli_util.hpp).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace smoothsim::cli {

/// A subcommand and the arguments its options fill.
template <class Args>
struct Command {
  CLI::App* app;
  std::shared_ptr<Args> args;
};

/// Adds subcommand `name` to `parent`; its callback runs `run(args)` after parsing.
template <class Args>
Command<Args> addCommand(CLI::App& parent, const std::string& name,
                         const std::string& description, void (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  CLI::App* app = parent.add_subcommand(name, description);
  app->callback([args, run] { run(*args); });
  return {app, args};
}

/// An option whose default --help shows.
template <class T>
CLI::Option* addDefaultedOption(CLI::App* cmd, const std::string& name, T& value,
                                const std::string& help) {
  return cmd->add_option(name, value, help)->capture_default_str();
}
/// An option that must be given.
template <class T>
CLI::Option* addRequiredOption(CLI::App* cmd, const std::string& name, T& value,
                               const std::string& help) {
  return cmd->add_option(name, value, help)->required();
}
/// A string option with a fixed set of values, its default shown ("--psd-window: hamming not in
/// {none,hann,welch}").
CLI::Option* addChoiceOption(CLI::App* cmd, const std::string& name, std::string& value,
                             const std::string& help, const std::vector<std::string>& choices);
/// `--robot`: a robot preset (tx200, irb120).
void addRobotOption(CLI::App* cmd, std::string& robot, const std::string& help = "Robot preset");

/// `--out` (an output directory or file, as `help` says).
void addOutOption(CLI::App* cmd, std::string& out, const std::string& help);
/// `--json`: print one JSON object (units in the key names) instead of text.
void addJsonFlag(CLI::App* cmd, bool& json);
/// `--quiet`: no progress display on stderr.
void addQuietFlag(CLI::App* cmd, bool& quiet);
/// `--max-grid-pixels`: the simulated surface's grid limit, 1..2^40 (removal::
/// InitialSurfaceSpec::max_grid_pixels, checked with the config before anything is allocated).
void addMaxGridPixelsOption(CLI::App* cmd, std::uint64_t& max_grid_pixels);
/// `--threads N`, 1..1024 (`help` says what runs on them; the default, every core, is added);
/// not given: `threads` stays 0, which threadCount() turns into every core.
void addThreadsOption(CLI::App* cmd, int& threads, const std::string& help);
/// `threads` if given (> 0), else the machine's hardware threads (common/parallel_for.hpp).
int threadCount(int threads);
/// `--seed` (an integer >= 0; `help` says what it seeds), with or without a default.
void addSeedOption(CLI::App* cmd, std::uint64_t& seed, const std::string& help);
void addSeedOption(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& help);
/// `--configs DIR` (exp1.toml, exp2.toml, exp3.toml) and `--config FILE` (repeatable, instead),
/// and `--quick` ([quick] of each config), as `experiment run` reads them.
void addExperimentConfigOptions(CLI::App* cmd, std::string& config_dir,
                                std::vector<std::string>& configs, bool& quick);

}  // namespace smoothsim::cli

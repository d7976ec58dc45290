#pragma once
// Small helpers shared by the subcommands: parsing comma lists, printing JSON and tables.
// Only the CLI uses these; the core never prints.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace smoothsim::cli {

/// Parses "v1,v2,...,vn" into doubles. Throws std::invalid_argument naming `option` when a cell is
/// not a finite number or when the count differs from `expected_count` (if >= 0).
std::vector<double> parseDoubleList(std::string_view text,
                                    std::string_view option,
                                    int expected_count = -1);

/// Prints `j` to stdout, pretty (2 spaces), followed by a newline.
void printJson(const nlohmann::json& j);

/// The current UTC time formatted by strftime (default ISO 8601, "2026-12-14T05:00:00Z").
std::string utcNow(const char* format = "%Y-%m-%dT%H:%M:%SZ");

/// A one-line progress display on stderr (each report overwrites the line), or an empty
/// function when `quiet` or stderr is not a terminal. clearProgress() erases the line.
std::function<void(const std::string&)> stderrProgress(bool quiet);
void clearProgress(const std::function<void(const std::string&)>& progress);

/// The config files of "I", "II", "III" or "all" in `dir` (exp1.toml, exp2.toml, exp3.toml).
/// Throws std::invalid_argument on another name.
std::vector<std::string> experimentConfigFiles(const std::string& which, const std::string& dir);

}  // namespace smoothsim::cli

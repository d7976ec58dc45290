#pragma once
// Small helpers shared by the subcommands: parsing comma lists, printing JSON and tables.
// Only the CLI uses these; the core never prints.

#include <nlohmann/json.hpp>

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

}  // namespace smoothsim::cli

#include "metrology/detrend.hpp"

#include "metrology/aperture.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace smoothsim::metrology {
namespace {

struct NamedTerms {
  std::string_view name;
  std::vector<int> terms;
};

std::vector<NamedTerms> namedTerms() {
  return {{"piston", {1}},     {"tilt", {2, 3}},        {"power", {4}}, {"defocus", {4}},
          {"astigmatism", {5, 6}}, {"coma", {7, 8}}, {"spherical", {9}}};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::vector<int> fringeTermsByName(std::string_view comma_separated_names) {
  std::array<bool, kFringeTermCount + 1> chosen{};
  const std::vector<NamedTerms> names = namedTerms();
  std::string_view rest = comma_separated_names;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string entry = lower(trim(rest.substr(0, comma)));
    if (!entry.empty() && entry != "none") {
      const auto named = std::find_if(names.begin(), names.end(),
                                      [&](const NamedTerms& n) { return n.name == entry; });
      if (named != names.end()) {
        for (int j : named->terms) chosen[static_cast<std::size_t>(j)] = true;
      } else {
        std::string digits = entry;
        if (!digits.empty() && digits.front() == 'z') digits.erase(0, 1);
        const bool numeric = !digits.empty() && digits.size() <= 2 &&
                             std::all_of(digits.begin(), digits.end(), [](char c) {
                               return std::isdigit(static_cast<unsigned char>(c));
                             });
        const int j = numeric ? std::stoi(digits) : 0;
        if (j < 1 || j > kFringeTermCount) {
          throw std::invalid_argument(
              "unknown term '" + entry + "' in '" + std::string(comma_separated_names) +
              "': expected piston, tilt, power (defocus), astigmatism, coma, spherical, none, "
              "or a Fringe Zernike index z1..z37");
        }
        chosen[static_cast<std::size_t>(j)] = true;
      }
    }
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  std::vector<int> out;
  for (int j = 1; j <= kFringeTermCount; ++j) {
    if (chosen[static_cast<std::size_t>(j)]) out.push_back(j);
  }
  return out;
}

std::string fringeTermNames(std::span<const int> terms) {
  std::vector<int> left(terms.begin(), terms.end());
  std::sort(left.begin(), left.end());
  std::string out;
  auto append = [&out](std::string_view s) {
    if (!out.empty()) out += ',';
    out += s;
  };
  for (const NamedTerms& named : namedTerms()) {
    if (named.name == "defocus") continue;
    const bool all = std::all_of(named.terms.begin(), named.terms.end(), [&](int j) {
      return std::binary_search(left.begin(), left.end(), j);
    });
    if (!all) continue;
    append(named.name);
    for (int j : named.terms) left.erase(std::find(left.begin(), left.end(), j));
  }
  for (int j : left) {
    std::string name = std::to_string(j);  // not "z" + ...: GCC 12 -Wrestrict false positive
    name.insert(name.begin(), 'z');
    append(name);
  }
  return out.empty() ? "none" : out;
}

UnitDisk validPixelDisk(const Surface& surface) {
  UnitDisk disk;
  disk.centre_m = validCentroid(surface);  // throws if no pixel is valid
  double r2 = 0.0;
  for (Eigen::Index iy = 0; iy < surface.ny(); ++iy) {
    for (Eigen::Index ix = 0; ix < surface.nx(); ++ix) {
      if (!surface.valid(iy, ix)) continue;
      r2 = std::max(r2, (Eigen::Vector2d(surface.x(ix), surface.y(iy)) - disk.centre_m).squaredNorm());
    }
  }
  // A single valid pixel has radius 0: fall back to one pixel pitch so the disk is well defined.
  disk.radius_m = r2 > 0.0 ? std::sqrt(r2) : 0.5 * (surface.dx_m + surface.dy_m);
  return disk;
}

DetrendResult detrend(const Surface& surface, std::span<const int> terms,
                      const std::optional<UnitDisk>& disk) {
  DetrendResult result;
  result.surface = surface;
  if (terms.empty()) {
    result.surface.height_m = surface.valid.select(surface.height_m, 0.0);
    return result;
  }
  const UnitDisk d = disk ? *disk : validPixelDisk(surface);
  result.fit = fitZernike(surface, surface.valid, d, terms);
  const Grid fitted = evaluateZernike(surface, result.fit);
  result.surface.height_m = surface.valid.select(surface.height_m - fitted, 0.0);
  return result;
}

}  // namespace smoothsim::metrology

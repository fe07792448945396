#include "maps/shape_generators.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <charconv>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

constexpr int kMaxPyramidBase = 2001;
constexpr int kMaxSpongeLevel = 5;

}  // namespace

ShapeMap steppedPyramid(int base) {
  SWARMBUILD_DEMAND(base >= 1 && base % 2 == 1 && base <= kMaxPyramidBase, "pyramid base");
  std::vector<Cell> cells;
  for (int z = 0; 2 * z < base; ++z) {
    for (int x = z; x < base - z; ++x) {
      for (int y = z; y < base - z; ++y) cells.push_back({x, y, z});
    }
  }
  return ShapeMap(std::move(cells), fmt::format("pyramid:{}", base));
}

ShapeMap mengerSponge(int level) {
  SWARMBUILD_DEMAND(level >= 0 && level <= kMaxSpongeLevel, "sponge level");
  int side = 1;
  for (int l = 0; l < level; ++l) side *= 3;
  // A cell is removed when, at some scale, at least two of its base-3 digits are 1 (it lies on
  // a tunnel through the middle of a sub-cube).
  auto kept = [](int x, int y, int z) {
    for (; x > 0 || y > 0 || z > 0; x /= 3, y /= 3, z /= 3) {
      if ((x % 3 == 1) + (y % 3 == 1) + (z % 3 == 1) >= 2) return false;
    }
    return true;
  };
  std::vector<Cell> cells;
  for (int x = 0; x < side; ++x) {
    for (int y = 0; y < side; ++y) {
      for (int z = 0; z < side; ++z) {
        if (kept(x, y, z)) cells.push_back({x, y, z});
      }
    }
  }
  return ShapeMap(std::move(cells), fmt::format("sponge:{}", level));
}

std::optional<ShapeMap> generateShape(std::string_view spec) {
  const std::size_t colon = spec.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const std::string_view name = spec.substr(0, colon), arg = spec.substr(colon + 1);
  if (name != "pyramid" && name != "sponge") return std::nullopt;
  int value = 0;
  const auto [end, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), value);
  const bool number = ec == std::errc() && end == arg.data() + arg.size() && !arg.empty();
  if (name == "pyramid") {
    if (!number || value < 1 || value % 2 == 0 || value > kMaxPyramidBase) {
      throw Error(fmt::format("{}: expected pyramid:BASE with BASE an odd number from 1 to {}",
                              spec, kMaxPyramidBase));
    }
    return steppedPyramid(value);
  }
  if (!number || value < 0 || value > kMaxSpongeLevel) {
    throw Error(
        fmt::format("{}: expected sponge:LEVEL with LEVEL from 0 to {}", spec, kMaxSpongeLevel));
  }
  return mengerSponge(value);
}

}  // namespace swarmbuild

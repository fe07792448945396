#include "maps/shape_map.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <unordered_map>
#include <utility>

namespace swarmbuild {

std::string toString(Cell c) { return fmt::format("({},{},{})", c.x, c.y, c.z); }

ShapeMap::ShapeMap(std::vector<Cell> cells, std::string source)
    : cells_(std::move(cells)), source_(std::move(source)) {
  std::sort(cells_.begin(), cells_.end());
  auto dup = std::adjacent_find(cells_.begin(), cells_.end());
  if (dup != cells_.end()) {
    throw Error(fmt::format("{}: cube {} is listed twice", source_, toString(*dup)));
  }
  for (const Cell& c : cells_) bounds_.extend(toVector(c));
}

bool ShapeMap::contains(Cell c) const {
  return std::binary_search(cells_.begin(), cells_.end(), c);
}

void validateAdmissible(const ShapeMap& map) {
  if (map.empty()) throw Error(fmt::format("{}: the shape map has no cubes", map.source()));
  for (const Cell& c : map.cells()) {
    if (c.z < 0) {
      throw Error(fmt::format("{}: cube {} is below the ground plane (z must be >= 0)",
                              map.source(), toString(c)));
    }
  }
  const Eigen::Vector3i lo = map.bounds().min();
  const Eigen::Vector3i hi = map.bounds().max();
  int64_t box = 1;
  for (int a = 0; a < 3; ++a) {
    const int64_t extent = int64_t{hi[a]} - int64_t{lo[a]} + 1;
    if (extent > kMaxExtent) {
      throw Error(
          fmt::format("{}: the map spans {} cells along {} (from {} to {}); at most {} "
                      "are supported",
                      map.source(), extent, "xyz"[a], lo[a], hi[a], kMaxExtent));
    }
    box *= extent;
  }
  if (box > kMaxBoxCells) {
    throw Error(fmt::format("{}: the map's bounding box holds {} cells; at most {} are supported",
                            map.source(), box, kMaxBoxCells));
  }
  if (lo.z() != 0) {
    throw Error(
        fmt::format("{}: no cube touches the ground (the lowest layer is z = {}, "
                    "expected z = 0)",
                    map.source(), lo.z()));
  }

  // Union-find over face adjacency; cubes at z == 0 join the ground (index n).
  const auto& cells = map.cells();
  const std::size_t n = cells.size();
  std::vector<std::size_t> parent(n + 1);
  for (std::size_t i = 0; i <= n; ++i) parent[i] = i;
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto unite = [&](std::size_t a, std::size_t b) { parent[find(a)] = find(b); };
  auto indexOf = [&](Cell c) -> std::size_t {
    auto it = std::lower_bound(cells.begin(), cells.end(), c);
    return (it != cells.end() && *it == c) ? static_cast<std::size_t>(it - cells.begin()) : n + 1;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (cells[i].z == 0) unite(i, n);
    // Only the positive directions: each adjacent pair is seen once.
    for (int d = 0; d < 6; d += 2) {
      const std::size_t j = indexOf(cells[i] + kFaceOffsets[d]);
      if (j <= n) unite(i, j);
    }
  }
  std::unordered_map<std::size_t, std::pair<Cell, std::size_t>> floating;  // root -> (cube, size)
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = find(i);
    if (r == find(n)) continue;
    auto [it, inserted] = floating.try_emplace(r, cells[i], 0);
    if (inserted) order.push_back(r);
    ++it->second.second;
  }
  if (!floating.empty()) {
    std::string parts;
    for (std::size_t r : order) {
      if (!parts.empty()) parts += "; ";
      parts += fmt::format("the part holding {} ({} cubes)", toString(floating[r].first),
                           floating[r].second);
    }
    throw Error(fmt::format("{}: {} part{} not connected to the ground: {}", map.source(),
                            order.size(), order.size() == 1 ? " is" : "s are", parts));
  }
}

}  // namespace swarmbuild

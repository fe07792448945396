#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>

namespace swarmbuild {

/// One lattice cell, integer coordinates in cells; z is up and the ground plane is z == -1.
struct Cell {
  int32_t x = 0;
  int32_t y = 0;
  int32_t z = 0;

  friend constexpr bool operator==(const Cell&, const Cell&) = default;
  /// Lexicographic on (x, y, z): the canonical order of cells in files and outputs.
  friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
  friend constexpr Cell operator+(Cell a, Cell b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Cell operator-(Cell a, Cell b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
};

/// The six face directions, in opposite pairs: index 2a and 2a+1 are the two ends of axis a.
inline constexpr std::array<Cell, 6> kFaceOffsets = {
    {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};

/// Lattice distances, in cells: Manhattan (face steps) and Chebyshev (king steps).
inline int manhattan(Cell a, Cell b) {
  return std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z);
}
inline int chebyshev(Cell a, Cell b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

/// "(x,y,z)", the form every message and file uses for a cell.
std::string toString(Cell c);

inline Eigen::Vector3i toVector(Cell c) { return {c.x, c.y, c.z}; }
inline Cell toCell(const Eigen::Vector3i& v) { return {v.x(), v.y(), v.z()}; }

/// Hash for unordered containers of cells.
struct CellHash {
  std::size_t operator()(const Cell& c) const noexcept {
    uint64_t h = static_cast<uint32_t>(c.x);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<uint32_t>(c.y);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<uint32_t>(c.z);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

}  // namespace swarmbuild

#pragma once

#include "maps/cell.hpp"

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swarmbuild {

/// Largest extent a shape map may have along any axis, in cells. Bigger maps are refused
/// before any grid is allocated.
inline constexpr int64_t kMaxExtent = 1 << 16;
/// Largest number of cells in a shape map's bounding box (the planner's compact grid).
inline constexpr int64_t kMaxBoxCells = int64_t{1} << 28;

/// A target structure: a set of distinct lattice cells, each holding one cube in the finished
/// structure. Immutable once built; cheap to copy for the sizes we plan (a vector of cells).
class ShapeMap {
 public:
  ShapeMap() = default;

  /// Takes the cells (any order; sorted here) and a name for messages (a file path or a
  /// built-in name). Throws Error if a cell appears twice.
  ShapeMap(std::vector<Cell> cells, std::string source);

  /// The cells in canonical (x, y, z) order.
  const std::vector<Cell>& cells() const { return cells_; }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  /// O(log n).
  bool contains(Cell c) const;
  /// Where the map came from: a file path or a built-in shape's name.
  const std::string& source() const { return source_; }
  /// Smallest box holding every cell (empty box for an empty map).
  const Eigen::AlignedBox3i& bounds() const { return bounds_; }

 private:
  std::vector<Cell> cells_;
  std::string source_;
  Eigen::AlignedBox3i bounds_;
};

/// Checks that a map is an admissible target on the ground plane: not empty, every z >= 0,
/// extent and bounding box within kMaxExtent / kMaxBoxCells, and every cube connected to the
/// ground through face-adjacent cubes. Throws one Error naming the map and what is wrong (for
/// floating parts: one cube and the size of each part). Runs in O(n log n) without a grid.
void validateAdmissible(const ShapeMap& map);

}  // namespace swarmbuild

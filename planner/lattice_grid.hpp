#pragma once

#include "maps/cell.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace swarmbuild {

/// What a grid cell holds.
enum class CellState : uint8_t {
  kEmpty,      ///< No cube (free space).
  kGround,     ///< The ground plane, z == -1: occupied, never removed.
  kFixed,      ///< An assembled cube: fixed during sampling.
  kRemaining,  ///< A target cube not yet assembled (present while disassembling).
};

/// True for the states that count as occupied for insertability and connectivity.
constexpr bool isOccupied(CellState s) { return s != CellState::kEmpty; }
/// True for cubes (fixed or remaining), not the ground.
constexpr bool isCube(CellState s) { return s == CellState::kFixed || s == CellState::kRemaining; }

/// A compact dense grid over a target's bounding box plus a one-cell margin on every side but
/// the bottom, where the ground layer z == -1 lies. The margin cells are the exterior: they are
/// always empty, and every face and 26-neighbour of a cell inside the box is inside the grid.
/// Cells are addressed by a flat int32 index; the six face neighbours of index i are
/// i + faceStride(d). Holds no state of its own besides the layout.
class GridLayout {
 public:
  GridLayout() = default;
  /// `box` must be non-empty and within the limits of shape_map.hpp.
  explicit GridLayout(const Eigen::AlignedBox3i& box);

  int32_t size() const { return size_; }
  /// True if c lies in the grid (box, margin or ground layer).
  bool inGrid(Cell c) const;
  /// True if c lies inside the target's box (where cubes can be).
  bool inBox(Cell c) const;
  int32_t index(Cell c) const {
    return (c.x - origin_.x) + nx_ * ((c.y - origin_.y) + ny_ * (c.z - origin_.z));
  }
  Cell cell(int32_t i) const {
    return {origin_.x + i % nx_, origin_.y + (i / nx_) % ny_, origin_.z + i / (nx_ * ny_)};
  }
  /// Offset of the face neighbour in direction d (kFaceOffsets order).
  int32_t faceStride(int d) const { return faceStride_[d]; }
  const std::array<int32_t, 6>& faceStrides() const { return faceStride_; }
  /// Offset of neighbour (dx, dy, dz), each in {-1, 0, 1}.
  int32_t stride(int dx, int dy, int dz) const { return dx + nx_ * (dy + ny_ * dz); }
  /// Offsets of the 3x3x3 neighbourhood, position p = (dx+1) + 3 (dy+1) + 9 (dz+1); p = 13 is
  /// the cell itself.
  const std::array<int32_t, 27>& neighbourhood() const { return neighbourhood_; }
  /// True for a margin cell (exterior; z >= 0 outside the box).
  bool isExterior(int32_t i) const { return exterior_[i] != 0; }
  const Eigen::AlignedBox3i& box() const { return box_; }

 private:
  Eigen::AlignedBox3i box_;
  Cell origin_;
  int32_t nx_ = 0, ny_ = 0, nz_ = 0, size_ = 0;
  std::array<int32_t, 6> faceStride_{};
  std::array<int32_t, 27> neighbourhood_{};
  std::vector<uint8_t> exterior_;
};

}  // namespace swarmbuild

#pragma once

#include "maps/cell.hpp"
#include "maps/shape_map.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace swarmbuild {

/// How far the robots' work area reaches beyond the target.
struct WorkAreaConfig {
  int margin = 3;    ///< Cells added around the target's footprint on each side in x and y, >= 0.
  int headroom = 2;  ///< Cells above the target's top layer, >= 1 (robots climb on top).

  /// Throws Error naming the field and value when out of range.
  void validate() const;
};

/// The integer box of cells the robots may stand in: x in [min.x, max.x], y in [min.y, max.y],
/// z in [0, max.z]. The ground (z == -1) lies under all of it. A value type; cheap to copy.
class WorkArea {
 public:
  WorkArea() = default;
  /// The box [min, max] (inclusive, in cells). Throws Error unless min <= max on every axis,
  /// min.z == 0 and every extent is at most kMaxExtent.
  WorkArea(Cell min, Cell max);

  /// The target's footprint plus `config.margin` around it, from the ground to the target's top
  /// plus `config.headroom`. Throws Error for an empty target or a bad config.
  static WorkArea around(const ShapeMap& target, const WorkAreaConfig& config = {});

  Cell min() const { return min_; }
  Cell max() const { return max_; }
  /// True if c lies in the box.
  bool contains(Cell c) const {
    return c.x >= min_.x && c.x <= max_.x && c.y >= min_.y && c.y <= max_.y && c.z >= min_.z &&
           c.z <= max_.z;
  }
  /// Number of cells in the box.
  int64_t cellCount() const;
  /// The ground-level cells (z == 0) on the box's outer rim, in canonical cell order: where
  /// robots enter from depots outside the work area.
  std::vector<Cell> rimGroundCells() const;

 private:
  Cell min_{0, 0, 0};
  Cell max_{0, 0, 0};
};

}  // namespace swarmbuild

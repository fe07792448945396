#pragma once

#include "agents/cell_traversal.hpp"
#include "agents/work_area.hpp"
#include "maps/cell.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace swarmbuild {

/// What the robots plan against: the cubes and robots in a work area, and from them where a
/// robot may stand. A cell is *climbable* when it is inside the work area, holds no cube and has
/// a cube or the ground among its 26 neighbours (faces, edges and corners: with face contact
/// only, robots are stranded at convex edges). It is *free* when it is climbable and no robot
/// stands in it. Two robots never share a cell.
///
/// A dense byte grid over the work area plus a one-cell border (the ground layer z == -1 below
/// it), with the number of occupied 26-neighbours of every cell kept up to date by setCube:
/// every query is O(1), setCube touches 27 cells. Not thread safe for writes; concurrent
/// reads are safe.
class ClimbableSpace {
 public:
  /// An empty work area (only the ground). Throws Error if it exceeds kMaxBoxCells cells.
  explicit ClimbableSpace(const WorkArea& area);
  /// The same with `cubes` present (each inside the area, z >= 0, listed once).
  ClimbableSpace(const WorkArea& area, std::span<const Cell> cubes);

  const WorkArea& area() const { return area_; }

  /// Puts a cube in (present) or takes it out of cell c, which must be inside the work area and
  /// hold no robot (an always-on check). Counts as a structure change (structureVersion) when
  /// it changes anything.
  void setCube(Cell c, bool present = true);
  /// Puts a robot in or takes it out of cell c. Placing needs c inside the work area, without a
  /// cube and without a robot; removing needs a robot there (always-on checks).
  void setRobot(Cell c, bool present);

  /// True if a cube is at c (false outside the work area).
  bool hasCube(Cell c) const { return inGrid(c) && (state_[index(c)] & kCube) != 0; }
  /// True if a robot stands at c.
  bool hasRobot(Cell c) const { return inGrid(c) && (state_[index(c)] & kRobot) != 0; }
  /// Number of cubes and ground cells among c's 26 neighbours (0 outside the grid).
  int support(Cell c) const { return inGrid(c) ? support_[index(c)] : 0; }
  /// Inside the work area, no cube, a cube or the ground among the 26 neighbours.
  bool isClimbable(Cell c) const {
    if (!inGrid(c)) return false;
    const int32_t i = index(c);
    return (state_[i] & (kInside | kCube)) == kInside && support_[i] != 0;
  }
  /// Climbable and no robot there, except that the robot at `self` (the one that moves) does
  /// not block its own cell.
  bool isFree(Cell c, std::optional<Cell> self = std::nullopt) const {
    if (!inGrid(c)) return false;
    const int32_t i = index(c);
    if ((state_[i] & (kInside | kCube)) != kInside || support_[i] == 0) return false;
    return (state_[i] & kRobot) == 0 || (self && *self == c);
  }

  /// Incremented at every cube change: a robot whose route was planned at another version
  /// checks its route again (routeStillFree) before it moves on.
  uint64_t structureVersion() const { return structureVersion_; }
  /// Number of robots standing in the work area.
  int robotCount() const { return robotCount_; }
  /// Every free cell (for `self` as in isFree), in canonical cell order. O(climbable cells):
  /// the climbable cells are listed again only after a cube changed (O(work area)). Not thread
  /// safe (it keeps that list).
  std::vector<Cell> freeCells(std::optional<Cell> self = std::nullopt) const;

 private:
  static constexpr uint8_t kCube = 1, kRobot = 2, kInside = 4;
  bool inGrid(Cell c) const {
    return c.x >= origin_.x && c.x < origin_.x + nx_ && c.y >= origin_.y && c.y < origin_.y + ny_ &&
           c.z >= origin_.z && c.z < origin_.z + nz_;
  }
  int32_t index(Cell c) const {
    return (c.x - origin_.x) + nx_ * ((c.y - origin_.y) + ny_ * (c.z - origin_.z));
  }

  WorkArea area_;
  Cell origin_;
  int32_t nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint8_t> state_;    // kCube | kRobot | kInside bits per cell
  std::vector<uint8_t> support_;  // occupied 26-neighbours (cubes and ground), 0..26
  uint64_t structureVersion_ = 0;
  // The climbable cells (robots or not), in canonical order, as of climbableVersion_.
  mutable std::vector<Cell> climbable_;
  mutable uint64_t climbableVersion_ = ~uint64_t{0};
  int robotCount_ = 0;
};

/// True if every cell the closed segment from a to b touches (forEachCellTouched: edges and
/// corners included) is free for `self`. Points in cells (cell centres at integers). This is
/// the motion check the robots' planner uses; false for non-finite points.
bool isSegmentFree(const ClimbableSpace& space, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   std::optional<Cell> self = std::nullopt);

/// True if consecutive cells of `route` differ by 1 along exactly one axis.
bool isFaceConnected(std::span<const Cell> route);

/// A shortest route of face moves through free cells from `start` (the moving robot's own cell:
/// its robot does not block) to `goal`, both included; empty when there is none or start or
/// goal is not free. Breadth-first search, neighbours in kFaceOffsets order: deterministic.
/// O(work area). The oracle for "a route exists", and a quick way to skip a hopeless plan.
std::vector<Cell> shortestClimbableRoute(const ClimbableSpace& space, Cell start, Cell goal);
/// shortestClimbableRoute(...) is not empty.
bool routeExists(const ClimbableSpace& space, Cell start, Cell goal);

/// True if the rest of a route, route[from..], is still face-connected and every cell in it is
/// free for the robot at `self` (normally route[from], where it stands): a robot calls it
/// after a structure change (or before every step) and re-plans when it is false.
bool routeStillFree(const ClimbableSpace& space, std::span<const Cell> route, std::size_t from,
                    Cell self);

}  // namespace swarmbuild

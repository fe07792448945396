#pragma once

#include "planner/lattice_grid.hpp"
#include "planner/lattice_world.hpp"
#include "planner/sample_cell.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace swarmbuild {

/// The lattice rules of DESIGN.md section 1 over a grid of cell states. All functions take the
/// cell by flat index `i` of a cell inside the layout's box; they read `s` (size layout.size()).
/// Allocation-free and thread compatible (no shared state).

/// Bit d set when face neighbour d (kFaceOffsets order) is occupied (cube or ground). Such a
/// mask is the low bits of a packed sample cell: sample_cell::isInsertable and
/// sample_cell::kFaceCount read it.
uint8_t occupiedFaceMask(const GridLayout& layout, const CellState* s, int32_t i);

/// Number of occupied face neighbours (cubes or ground): a site's configuration k.
int occupiedFaces(const GridLayout& layout, const CellState* s, int32_t i);

/// Insertable: for no axis are both opposite face neighbours occupied (a cube cannot be pushed
/// between two others, nor between a cube and the ground).
bool isInsertable(const GridLayout& layout, const CellState* s, int32_t i);

/// Local sufficient test that removing the cube at i cannot disconnect anything: its occupied
/// face neighbours are connected to each other through occupied cells of its 3x3x3
/// neighbourhood, without i. False means "unknown", not "disconnects". It tries the cheapest
/// case first: neighbours on distinct axes (always so for an insertable cube) of which m - 1
/// pairs are joined through the cell diagonal to both.
bool removalIsLocallySafe(const GridLayout& layout, const CellState* s, int32_t i);
/// The same with i's face mask (occupiedFaceMask) already known.
bool removalIsLocallySafe(const GridLayout& layout, const CellState* s, int32_t i,
                          uint8_t faceMask);

/// Exact test whether removing the cube at i keeps every other cube connected to the ground.
/// Tries removalIsLocallySafe first, then searches from all occupied neighbours at once, in
/// lock step, depth first and downwards first, stopping as soon as they are known connected or
/// one part is exhausted. Owns its scratch buffers: one checker per thread.
class ConnectivityChecker {
 public:
  explicit ConnectivityChecker(const GridLayout& layout);

  /// True if the cube at i can be removed without disconnecting any cube from the ground.
  /// Precondition: every cube in `s` is connected to the ground. When false and `cutRemaining`
  /// is set, it receives the number of cubes in a part that removing i would cut off (INT32_MAX
  /// if that part holds a fixed cube). That part stays hanging on i alone until all its cubes
  /// are gone (removals never add connections), so i cannot become removable sooner.
  bool removalKeepsConnected(const CellState* s, int32_t i, int32_t* cutRemaining = nullptr);
  /// The same over the sampler's packed cells (planner/sample_cell.hpp) on top of the stage's
  /// states: a cell is occupied by its kOccupied bit, and then is what `base` says. Skips the
  /// local test: the caller has tried the cheap case. When false, `cutFaces` (if given)
  /// receives the faces of i that touch the part cut off (bit d: the cube at
  /// i + faceStride(d)), and if that part holds no fixed cube its cubes are appended to
  /// `cutCells` (if given).
  bool removalKeepsConnected(const SampleCells& cells, int32_t i, unsigned* cutFaces,
                             std::vector<int32_t>* cutCells = nullptr);

  /// Cells expanded by global searches so far (a cost counter for benchmarks).
  uint64_t searchedCells() const { return searched_; }

 private:
  template <class View>
  bool keepsConnected(const View& view, int32_t i, int32_t* cutRemaining, unsigned* cutFaces,
                      std::vector<int32_t>* cutCells);

  const GridLayout* layout_;
  std::vector<uint16_t> mark_;  // epoch_ * 8 + the source that reached the cell first
  std::array<std::vector<int32_t>, 6> stack_;  // one search per cube neighbour: to expand
  std::array<std::vector<int32_t>, 6> done_;   // and expanded
  uint32_t epoch_ = 0;
  uint64_t searched_ = 0;
};

/// Marks, in `reachable` (size layout.size()), every empty cell connected to the exterior
/// through empty cells of z >= 0 (face moves): where a module from the outside can get to.
/// Under LatticeWorld::kPlanar, only cells of the plane z == 0 connected to the exterior of
/// that plane through empty cells of it (the four in-plane moves); every other cell is marked
/// unreachable (the lid above, the ground below). Under LatticeWorld::k3dOpen every empty cell
/// is marked (the paper's rules ask for no free path).
void computeReachable(const GridLayout& layout, const CellState* s, std::vector<uint8_t>& reachable,
                      LatticeWorld world = LatticeWorld::k3d);

/// True if cell i is reachable from the exterior through empty cells (face moves), found by a
/// breadth-first search from i that stops at the first exterior cell; O(cells visited). With
/// `remainingIsEmpty`, kRemaining cells count as empty: the physical view, where only the
/// assembled cubes and the ground are there. Under kPlanar, i must lie in the plane z == 0 and
/// the search moves in that plane only. Always true under k3dOpen.
bool isReachableFromOutside(const GridLayout& layout, const CellState* s, int32_t i,
                            bool remainingIsEmpty = false, LatticeWorld world = LatticeWorld::k3d);

}  // namespace swarmbuild

#pragma once

#include "maps/shape_map.hpp"
#include "planner/lattice_grid.hpp"
#include "planner/lattice_world.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// Why a placement is or is not legal (DESIGN.md section 1).
enum class PlacementVerdict {
  kLegal,
  kOutsideTarget,  ///< The cell is not part of the target.
  kOccupied,       ///< A cube is already there.
  kNotInsertable,  ///< Both neighbours along some axis are occupied.
  kUnsupported,    ///< Touches neither the ground nor a cube.
  kUnreachable,    ///< No free path from outside the structure to the cell.
};

/// A short phrase for a verdict ("legal", "not insertable: ...").
std::string_view describe(PlacementVerdict verdict);

/// What is built so far of a target: the planner's input at every stage. Holds the target, the
/// assembled cubes in placement order, and the grid of cell states (kFixed for assembled,
/// kRemaining for the rest of the target), in its world (the rules of DESIGN.md section 1, or
/// 1b for the planar world). Not thread safe; copyable.
class AssemblyState {
 public:
  /// Nothing assembled yet. `target` must be admissible (validateAdmissible). Throws Error if
  /// `target` cannot be a target of `world` (validateForWorld).
  explicit AssemblyState(ShapeMap target, LatticeWorld world = LatticeWorld::k3d);

  /// With `assembled` already built (any order). Throws Error if a cube is outside the target,
  /// listed twice, or not connected to the ground through assembled cubes, or if `target`
  /// cannot be a target of `world`.
  AssemblyState(ShapeMap target, const std::vector<Cell>& assembled,
                LatticeWorld world = LatticeWorld::k3d);

  /// The world the rules are decided in; it never changes (setTarget keeps it).
  LatticeWorld world() const { return world_; }
  const ShapeMap& target() const { return target_; }
  const GridLayout& layout() const { return layout_; }
  /// Cell states over layout(); size layout().size().
  const std::vector<CellState>& states() const { return states_; }
  /// The assembled cubes in the order they were placed.
  const std::vector<Cell>& assembled() const { return assembled_; }
  std::size_t remainingCount() const { return target_.size() - assembled_.size(); }
  bool complete() const { return remainingCount() == 0; }
  bool isAssembled(Cell c) const;

  /// Whether placing a cube at c now is legal, and if not, why.
  PlacementVerdict checkPlacement(Cell c) const;
  /// The configuration k (occupied face neighbours, ground included) c would have now.
  int configuration(Cell c) const;
  /// Places a cube at c. Aborts (an invariant) unless checkPlacement(c) is kLegal: callers
  /// check first.
  void place(Cell c);

  /// Target cells (flat indices, in target order) that could be placed last onto the whole
  /// target: insertable and next to a reachable cell. Placing cubes does not change it.
  const std::vector<int32_t>& targetAccessible() const { return targetAccessible_; }

  /// Every grid cell seen as the start of a disassembly (planner/sample_cell.hpp): the whole
  /// target standing, every target cell a dormant remaining cube, every empty cell flagged
  /// unless a module from outside can reach it, every face mask. Placing cubes only turns
  /// remaining cells into fixed ones, both occupied, so this is the same at every stage; the
  /// sampler clears the flags of the fixed cubes.
  const std::vector<uint8_t>& targetCells() const { return targetCells_; }
  /// True if targetCells() has a sealed cell: an empty cell no module from outside can reach.
  bool targetSealed() const { return targetSealed_; }

  /// A copy with `cells` built too, in that order, each an empty target cell touching the
  /// ground, a built cube or an earlier cell of `cells` (aborts otherwise: the caller's
  /// invariant). The rules are not checked: this is a hypothetical state (the worst case of
  /// joint site safety), O(grid cells) to copy, with the target's caches kept.
  AssemblyState withFilled(const std::vector<Cell>& cells) const;

  /// Replaces the target, keeping what is built and the world. Throws Error naming a built
  /// cube that is not in `target`, or a cube of `target` the world cannot hold. Whether the new
  /// target can still be completed is the planner's question (findCompletion).
  void setTarget(ShapeMap target);

 private:
  void rebuildGrid();

  ShapeMap target_;
  LatticeWorld world_ = LatticeWorld::k3d;
  GridLayout layout_;
  std::vector<CellState> states_;
  std::vector<Cell> assembled_;
  std::vector<int32_t> targetAccessible_;
  std::vector<uint8_t> targetCells_;
  bool targetSealed_ = false;
};

}  // namespace swarmbuild

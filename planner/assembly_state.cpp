#include "planner/assembly_state.hpp"

#include "maps/error.hpp"
#include "planner/rules.hpp"
#include "planner/sample_cell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

namespace swarmbuild {
namespace {

// Occupied in the physical world: an assembled cube or the ground.
constexpr bool isPhysicallyOccupied(CellState s) {
  return s == CellState::kFixed || s == CellState::kGround;
}

}  // namespace

std::string_view describe(PlacementVerdict verdict) {
  switch (verdict) {
    case PlacementVerdict::kLegal:
      return "legal";
    case PlacementVerdict::kOutsideTarget:
      return "not a cell of the target";
    case PlacementVerdict::kOccupied:
      return "already holds a cube";
    case PlacementVerdict::kNotInsertable:
      return "not insertable: both neighbours along an axis are occupied";
    case PlacementVerdict::kUnsupported:
      return "touches neither the ground nor a cube";
    case PlacementVerdict::kUnreachable:
      return "unreachable: no free path from outside the structure";
  }
  return "unknown verdict";
}

AssemblyState::AssemblyState(ShapeMap target, LatticeWorld world)
    : target_(std::move(target)), world_(world) {
  validateForWorld(target_, world_);
  rebuildGrid();
}

AssemblyState::AssemblyState(ShapeMap target, const std::vector<Cell>& assembled,
                             LatticeWorld world)
    : target_(std::move(target)), world_(world) {
  validateForWorld(target_, world_);
  rebuildGrid();
  for (const Cell& c : assembled) {
    if (!target_.contains(c)) {
      throw Error(fmt::format("assembled cube {} is not part of the target {}", toString(c),
                              target_.source()));
    }
    CellState& s = states_[layout_.index(c)];
    if (s == CellState::kFixed) {
      throw Error(fmt::format("assembled cube {} is listed twice", toString(c)));
    }
    s = CellState::kFixed;
    assembled_.push_back(c);
  }
  // Every assembled cube must hang on the ground through assembled cubes.
  std::vector<uint8_t> grounded(layout_.size(), 0);
  std::vector<int32_t> queue;
  for (const Cell& c : assembled_) {
    if (c.z == 0) {
      grounded[layout_.index(c)] = 1;
      queue.push_back(layout_.index(c));
    }
  }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    for (int32_t d : layout_.faceStrides()) {
      const int32_t n = queue[h] + d;
      if (!grounded[n] && states_[n] == CellState::kFixed) {
        grounded[n] = 1;
        queue.push_back(n);
      }
    }
  }
  for (const Cell& c : assembled_) {
    if (!grounded[layout_.index(c)]) {
      throw Error(
          fmt::format("assembled cube {} is not connected to the ground through "
                      "assembled cubes",
                      toString(c)));
    }
  }
}

void AssemblyState::rebuildGrid() {
  layout_ = GridLayout(target_.bounds());
  states_.assign(layout_.size(), CellState::kEmpty);
  for (int32_t i = 0; i < layout_.size(); ++i) {
    if (layout_.cell(i).z < 0) states_[i] = CellState::kGround;
  }
  for (const Cell& c : target_.cells()) states_[layout_.index(c)] = CellState::kRemaining;
  for (const Cell& c : assembled_) states_[layout_.index(c)] = CellState::kFixed;
  // Seen as a structure to take apart, every target cell is occupied at every stage, so the
  // reachable space and the accessible cells are the same for all stages of this target.
  std::vector<uint8_t> reachable;
  computeReachable(layout_, states_.data(), reachable, world_);
  // Every cell's mask, the margin and ground included (their neighbours may leave the grid:
  // those count as empty), so that the sampler's updates around a removed cube stay exact.
  targetCells_.assign(layout_.size(), 0);
  targetSealed_ = false;
  for (int32_t i = 0; i < layout_.size(); ++i) {
    const Cell c = layout_.cell(i);
    unsigned cell = 0;
    for (int d = 0; d < 6; ++d) {
      const Cell n = c + kFaceOffsets[d];
      if (layout_.inGrid(n) && isOccupied(states_[layout_.index(n)])) cell |= 1u << d;
    }
    if (isOccupied(states_[i])) {
      cell |= sample_cell::kOccupied;
      if (isCube(states_[i])) cell |= sample_cell::kFlag;  // dormant
    } else if (!reachable[i]) {
      cell |= sample_cell::kFlag;  // sealed
      targetSealed_ = true;
    }
    targetCells_[i] = static_cast<uint8_t>(cell);
  }
  if (world_ == LatticeWorld::kPlanar) {
    // The lid: the layer above the plane (z == 1, the grid's third) reads as occupied and
    // never flagged, so that no removal frees it and no flood opens through it, while the
    // plane's face masks keep it empty (it blocks no insertion, and k counts the substrate
    // and the in-plane neighbours alone). Every removable planar cube stands on the
    // substrate, so the diagonals settle every draw and no connectivity test reads it.
    const int32_t layer = layout_.faceStride(4);
    std::fill(targetCells_.begin() + 2 * layer, targetCells_.begin() + 3 * layer,
              sample_cell::kOccupied);
  }
  targetAccessible_.clear();
  for (const Cell& c : target_.cells()) {
    const int32_t i = layout_.index(c);
    if (!isInsertable(layout_, states_.data(), i)) continue;
    for (int32_t d : layout_.faceStrides()) {
      if (reachable[i + d]) {
        targetAccessible_.push_back(i);
        break;
      }
    }
  }
}

bool AssemblyState::isAssembled(Cell c) const {
  return layout_.inBox(c) && states_[layout_.index(c)] == CellState::kFixed;
}

PlacementVerdict AssemblyState::checkPlacement(Cell c) const {
  if (!layout_.inBox(c) || !target_.contains(c)) return PlacementVerdict::kOutsideTarget;
  const int32_t i = layout_.index(c);
  if (states_[i] == CellState::kFixed) return PlacementVerdict::kOccupied;
  // Physically only the assembled cubes and the ground are there; the rest of the target is
  // free space.
  int support = 0;
  for (int32_t d : layout_.faceStrides()) support += isPhysicallyOccupied(states_[i + d]) ? 1 : 0;
  if (support == 0) return PlacementVerdict::kUnsupported;
  for (int a = 0; a < 3; ++a) {
    if (isPhysicallyOccupied(states_[i + layout_.faceStride(2 * a)]) &&
        isPhysicallyOccupied(states_[i + layout_.faceStride(2 * a + 1)])) {
      return PlacementVerdict::kNotInsertable;
    }
  }
  if (!isReachableFromOutside(layout_, states_.data(), i, /*remainingIsEmpty=*/true, world_)) {
    return PlacementVerdict::kUnreachable;
  }
  return PlacementVerdict::kLegal;
}

int AssemblyState::configuration(Cell c) const {
  SWARMBUILD_DEMAND(layout_.inBox(c), "configuration of a cell outside the target's box");
  const int32_t i = layout_.index(c);
  int k = 0;
  for (int32_t d : layout_.faceStrides()) k += isPhysicallyOccupied(states_[i + d]) ? 1 : 0;
  return k;
}

void AssemblyState::place(Cell c) {
  const PlacementVerdict verdict = checkPlacement(c);
  SWARMBUILD_DEMAND(verdict == PlacementVerdict::kLegal,
                    fmt::format("placement at {}: {}", toString(c), describe(verdict)));
  states_[layout_.index(c)] = CellState::kFixed;
  assembled_.push_back(c);
}

AssemblyState AssemblyState::withFilled(const std::vector<Cell>& cells) const {
  AssemblyState out = *this;
  for (const Cell& c : cells) {
    const int32_t i = layout_.index(c);
    SWARMBUILD_DEMAND(
        layout_.inBox(c) && out.states_[i] == CellState::kRemaining &&
            occupiedFaces(layout_, out.states_.data(), i) > 0,
        fmt::format("withFilled: {} is not an empty target cell touching a cube", toString(c)));
    out.states_[i] = CellState::kFixed;
    out.assembled_.push_back(c);
  }
  return out;
}

void AssemblyState::setTarget(ShapeMap target) {
  for (const Cell& c : assembled_) {
    if (!target.contains(c)) {
      throw Error(fmt::format("new target {}: the built cube {} is not part of it", target.source(),
                              toString(c)));
    }
  }
  validateForWorld(target, world_);
  target_ = std::move(target);
  rebuildGrid();
}

}  // namespace swarmbuild
